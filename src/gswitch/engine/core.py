"""Batch event-driven engine for the full switch model (unitless core, SI floats only).

.. math::

    m \\ddot u = \\gamma m a(t) - F_0 - c \\dot u - k u + N_{stop} - P(\\delta, \\dot\\delta)

Each case is, at any time, in one of four modes:

``STUCK``
    on the back stop (``u = 0``, ``N_stop >= 0``) while ``gamma m a(t) <= F0``; the release is
    the root of ``gamma a(t) - F0/m`` (closed-form forcing, root-found).
``FREE``
    linear motion with the piecewise forcing, advanced in closed form (:mod:`.linear`).
``KV``
    pressed on a Kelvin-Voigt electrode: also linear (stiffness ``k + K``, damping ``c + C``),
    closed form, until the contact force ``K delta + C delta'`` falls to zero.
``NL``
    in contact with a nonlinear law (Impact, Hunt-Crossley, ...): integrated with an adaptive,
    error-controlled Dormand-Prince 5(4) step, vectorised over the cases in contact.

In the closed-form modes events are found on a grid of 16 samples per period of the fastest
component and refined by safeguarded Newton on the exact solution. An up-crossing hidden
between two samples (a crest that pokes above the level and comes back) is found through the
crest (root of the velocity) -- so grazing closures are never missed. The back stop is rigid and
perfectly plastic (the mass lands and stays).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .forcing import Forcing
from .linear import Phase, make_phase, safe_newton

__all__ = ["EngineInput", "run", "STATUS", "FREE", "STUCK", "KV", "NL"]

FREE, STUCK, KV, NL = 0, 1, 2, 3
STATUS = {0: "ok", 1: "max_events", 2: "step_underflow", 3: "max_steps"}

_SUB = 16  # samples per window; a window spans one period of the fastest component


@dataclass
class EngineInput:
    """One batch of ``n`` cases (arrays of shape (n,), SI units).

    Parameters
    ----------
    mass, stiffness, damping, gap, preload, gain : ndarray
        ``m`` [kg], ``k`` [N/m], ``c`` [N s/m], ``d`` [m], ``F0`` [N], ``gamma`` [-].
    back_stop : ndarray of bool
        Rigid plastic stop at ``u = 0``.
    forcing : Forcing
        Housing acceleration per case.
    horizon : ndarray
        End of the observation [s]; ``inf`` allowed with ``early_stop``.
    early_stop : bool
        Stop each case at its first free-flight crest after the pulse (the response can no
        longer rise), or when it rests on the stop after the pulse.
    contact_kind : type or None
        Contact-law class (``KelvinVoigt`` is solved in closed form) or None.
    contact : dict
        Contact-law fields as arrays of shape (n,).
    t_eval : ndarray, optional
        Shape (n, m): times at which to record the history.
    rtol : float
        Relative tolerance of the contact integrator.
    max_events : int
        Per-case cap on windows/events (status 1 when reached).
    max_steps : int
        Per-case cap on integrator steps (status 3 when reached).
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gap: np.ndarray
    preload: np.ndarray
    gain: np.ndarray
    back_stop: np.ndarray
    forcing: Forcing
    horizon: np.ndarray
    early_stop: bool = False
    contact_kind: type | None = None
    contact: dict = field(default_factory=dict)
    t_eval: np.ndarray | None = None
    rtol: float = 1e-10
    max_events: int = 20000
    max_steps: int = 200000
    u0: np.ndarray | None = None
    v0: np.ndarray | None = None


# ----------------------------------------------------------------------------- helpers
def _first_true(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index of the first True along axis 1 and whether there is one."""
    any_ = mask.any(axis=1)
    return np.where(any_, mask.argmax(axis=1), -1), any_


def _rows(a: np.ndarray, k: np.ndarray) -> np.ndarray:
    return a[np.arange(a.shape[0]), k]


# ----------------------------------------------------------------------------- engine
class _Engine:
    def __init__(self, inp: EngineInput):
        self.inp = inp
        n = inp.mass.shape[0]
        self.n = n
        f = inp.forcing
        self.edges = f.edges
        self.p = f.n_pieces
        self.pulse_end = f.end
        self.m = inp.mass
        self.kind = inp.contact_kind
        self.is_kv = self.kind is not None and getattr(self.kind, "linear", False)
        self.is_nl = self.kind is not None and not self.is_kv
        self.cp = {k: np.broadcast_to(np.asarray(v, float), (n,)) for k, v in inp.contact.items()}
        self.horizon = inp.horizon.astype(float).copy()
        if inp.early_stop:
            tn = 2 * np.pi / np.sqrt(inp.stiffness / inp.mass)
            cap = self.pulse_end + 2.0 * tn
            self.horizon = np.minimum(self.horizon, cap)
        # state
        self.t = np.zeros(n)
        self.u = np.zeros(n)
        self.v = np.zeros(n)
        if inp.u0 is not None:
            self.u[:] = inp.u0
        if inp.v0 is not None:
            self.v[:] = inp.v0
        self.mode = np.full(n, FREE)
        self.mode[inp.back_stop & (self.u <= 0) & (self.v <= 0)] = STUCK
        self.done = np.zeros(n, bool)
        self.need = np.ones(n, bool)
        self.t0 = np.zeros(n)  # phase origin
        self.tau = np.zeros(n)  # time since origin
        self.tau_end = np.zeros(n)
        self.ph: Phase | None = None
        # records
        self.closure = np.full(n, np.nan)
        self.umax = self.u.copy()
        self.tmax = np.zeros(n)
        self.pmax = np.zeros(n)
        self.vminus = np.zeros(n)
        self.on = np.full(n, np.nan)  # start of the current contact interval
        self.cmax = 4
        self.c_on = np.full((n, self.cmax), np.nan)
        self.c_off = np.full((n, self.cmax), np.nan)
        self.nc = np.zeros(n, int)
        self.cdur = np.zeros(n)
        self.status = np.zeros(n, int)
        self.events = np.zeros(n, int)
        self.steps = np.zeros(n, int)
        self.h_nl = np.full(n, np.nan)
        # history
        self.t_eval = inp.t_eval
        if self.t_eval is not None:
            shp = self.t_eval.shape
            self.hu = np.full(shp, np.nan)
            self.hv = np.full(shp, np.nan)
            self.hp = np.zeros(shp)

    # ------------------------------------------------------------------ phases
    def _init_phases(self, idx: np.ndarray) -> None:
        if idx.size == 0:
            return
        inp = self.inp
        t = self.t[idx]
        e = self.edges[idx]
        j = (e <= t[:, None]).sum(axis=1) - 1  # -1 before the pulse, p after
        inside = (j >= 0) & (j < self.p)
        jj = np.clip(j, 0, self.p - 1)
        r = np.arange(idx.size)
        seg_end = np.where(j < self.p, e[r, np.clip(j + 1, 0, self.p)], np.inf)
        fo = inp.forcing
        s0 = np.where(inside, t - e[r, jj], 0.0)
        c0 = np.where(inside, fo.c0[idx, jj], 0.0)
        c1 = np.where(inside, fo.c1[idx, jj], 0.0)
        S = np.where(inside, fo.s[idx, jj], 0.0)
        C = np.where(inside, fo.c[idx, jj], 0.0)
        w = np.where(inside, fo.w[idx, jj], 0.0)
        sw, cw = np.sin(w * s0), np.cos(w * s0)
        g = inp.gain[idx]
        m = inp.mass[idx]
        p0 = g * (c0 + c1 * s0) - inp.preload[idx] / m
        p1 = g * c1
        S2 = g * (S * cw - C * sw)
        C2 = g * (S * sw + C * cw)
        k = inp.stiffness[idx]
        c = inp.damping[idx]
        mode = self.mode[idx]
        if self.is_kv:
            kv = mode == KV
            K = self.cp["stiffness"][idx]
            Cc = self.cp["damping"][idx]
            k = k + np.where(kv, K, 0.0)
            c = c + np.where(kv, Cc, 0.0)
            p0 = p0 + np.where(kv, K * inp.gap[idx] / m, 0.0)
        ph = make_phase(self.u[idx], self.v[idx], c / (2 * m), k / m, p0, p1, S2, C2, w)
        if self.ph is None:
            self.ph = Phase(*(np.zeros(self.n, dtype=getattr(ph, f).dtype)
                              for f in ph.__dataclass_fields__))
        for f in ph.__dataclass_fields__:
            getattr(self.ph, f)[idx] = getattr(ph, f)
        self.t0[idx] = t
        self.tau[idx] = 0.0
        self.tau_end[idx] = np.maximum(np.minimum(seg_end, self.horizon[idx]) - t, 0.0)
        self.need[idx] = False

    def _sub(self, idx):
        return _take(self.ph, idx)

    # ------------------------------------------------------------------ records
    def _crest(self, idx, t, u):
        better = u > self.umax[idx]
        self.umax[idx] = np.where(better, u, self.umax[idx])
        self.tmax[idx] = np.where(better, t, self.tmax[idx])

    def _contact_on(self, idx, t):
        self.on[idx] = t
        first = np.isnan(self.closure[idx])
        self.closure[idx] = np.where(first, t, self.closure[idx])

    def _contact_off(self, idx, t):
        ok = ~np.isnan(self.on[idx])
        idx = idx[ok]
        t = t[ok]
        if idx.size == 0:
            return
        k = self.nc[idx]
        if k.max() >= self.cmax:
            grow = self.cmax
            self.c_on = np.hstack([self.c_on, np.full((self.n, grow), np.nan)])
            self.c_off = np.hstack([self.c_off, np.full((self.n, grow), np.nan)])
            self.cmax += grow
        self.c_on[idx, k] = self.on[idx]
        self.c_off[idx, k] = t
        self.cdur[idx] += t - self.on[idx]
        self.nc[idx] = k + 1
        self.on[idx] = np.nan

    def _record_window(self, idx, ph, tlo, thi, last):
        """Fill history samples with tlo <= t < thi (<= thi at a phase end)."""
        if self.t_eval is None or idx.size == 0:
            return
        te = self.t_eval[idx]
        sel = (te >= tlo[:, None]) & ((te < thi[:, None]) | (last[:, None] & (te <= thi[:, None])))
        if not sel.any():
            return
        tau = np.where(sel, te - self.t0[idx][:, None], 0.0)
        u, v, _ = ph.evaluate(tau)
        if self.is_kv:
            P = np.where(self.mode[idx][:, None] == KV,
                         np.maximum(self.cp["stiffness"][idx][:, None]
                                    * (u - self.inp.gap[idx][:, None])
                                    + self.cp["damping"][idx][:, None] * v, 0.0), 0.0)
        else:
            P = np.zeros_like(u)
        stuck = self.mode[idx][:, None] == STUCK
        u = np.where(stuck, 0.0, u)
        v = np.where(stuck, 0.0, v)
        r, c = np.nonzero(sel)
        self.hu[idx[r], c] = u[r, c]
        self.hv[idx[r], c] = v[r, c]
        self.hp[idx[r], c] = P[r, c]

    # ------------------------------------------------------------------ closed-form modes
    def _window(self, idx: np.ndarray) -> None:
        """Advance closed-form cases (FREE, KV, STUCK) by one window or to the first event."""
        ph = self._sub(idx)
        inp = self.inp
        d = inp.gap[idx]
        mode = self.mode[idx]
        tau0 = self.tau[idx]
        tend = self.tau_end[idx]
        wfast = np.maximum(np.sqrt(ph.wn2), ph.w)
        wfast = np.maximum(wfast, ph.sigma)
        span = np.minimum(2 * np.pi / wfast, tend - tau0)
        span = np.where(np.isfinite(span), span, 0.0)
        frac = np.linspace(0.0, 1.0, _SUB + 1)
        tg = tau0[:, None] + span[:, None] * frac[None, :]
        tg[:, -1] = tau0 + span
        u, v, a = ph.evaluate(tg)
        stuck = mode == STUCK
        n = idx.size
        best = np.full(n, np.inf)
        kind = np.full(n, -1)

        # an event must lie strictly after the window start: a record-only event (crest, force
        # peak) just handled sits at tau0 and must not be found again
        eps = tau0 + 1e-10 * np.maximum(span, 1e-300)

        def consider(tev, k):
            nonlocal best, kind
            better = (tev < best) & (tev > eps)
            best = np.where(better, tev, best)
            kind = np.where(better, k, kind)

        def up_cross(f, fp, fun, mask):
            """First up-crossing of 0 by f after the first sample (with hidden crests)."""
            out = np.full(n, np.inf)
            if not mask.any():
                return out
            f = np.where(mask[:, None], f, -1.0)
            fp = np.where(mask[:, None], fp, -1.0)
            direct = (f[:, :-1] < 0) & (f[:, 1:] >= 0)
            hidden = (f[:, :-1] < 0) & (f[:, 1:] < 0) & (fp[:, :-1] > 0) & (fp[:, 1:] <= 0)
            kd, hd = _first_true(direct)
            kh, hh = _first_true(hidden)
            use_h = hh & (~hd | (kh < kd))
            # hidden crests: find the crest, check its height
            if use_h.any():
                ii = np.nonzero(use_h)[0]
                lo = tg[ii, kh[ii]]
                hi = tg[ii, kh[ii] + 1]
                sub = _SubFun(fun, ii)
                tc = safe_newton(lambda x: sub.d(x), lo, hi, fp[ii, kh[ii]], fp[ii, kh[ii] + 1])
                fc = sub.f(tc)
                pos = fc >= 0
                if pos.any():
                    jj = ii[pos]
                    sub2 = _SubFun(fun, jj)
                    r = safe_newton(lambda x: sub2.fd(x), tg[jj, kh[jj]], tc[pos],
                                    f[jj, kh[jj]], fc[pos])
                    out[jj] = r
                use_h[ii[~pos]] = False
            dd = hd & ~use_h
            if dd.any():
                ii = np.nonzero(dd)[0]
                lo = tg[ii, kd[ii]]
                hi = tg[ii, kd[ii] + 1].copy()
                fhi = f[ii, kd[ii] + 1].copy()
                # a crest inside the interval: the first crossing lies before it
                cr = (fp[ii, kd[ii]] > 0) & (fp[ii, kd[ii] + 1] <= 0)
                if cr.any():
                    jj = ii[cr]
                    subc = _SubFun(fun, jj)
                    tc = safe_newton(lambda x: subc.d(x), tg[jj, kd[jj]], tg[jj, kd[jj] + 1],
                                     fp[jj, kd[jj]], fp[jj, kd[jj] + 1])
                    hi[cr] = tc
                    fhi[cr] = np.maximum(subc.f(tc), fhi[cr])
                sub = _SubFun(fun, ii)
                r = safe_newton(lambda x: sub.fd(x), lo, hi, f[ii, kd[ii]], fhi)
                out[ii] = np.minimum(out[ii], r)
            return out

        # --- functions of tau for each event (value, derivative, second derivative)
        def f_gap(x, ii):
            uu, vv, aa = self._sub_eval(ph, ii, x)
            return uu - d[ii], vv, aa

        def f_neg_gap(x, ii):
            uu, vv, aa = self._sub_eval(ph, ii, x)
            return d[ii] - uu, -vv, -aa

        def f_vel_neg(x, ii):  # -v: its up-crossing is a crest
            p = _take(ph, ii)
            uu, vv, aa = p.evaluate(x)
            return -vv, -aa, -p.jerk(x, uu, vv, aa)

        def f_neg_u(x, ii):
            uu, vv, aa = self._sub_eval(ph, ii, x)
            return -uu, -vv, -aa

        def f_force(x, ii):  # stuck: net forcing per unit mass
            p = _take(ph, ii)
            f, fd, fdd = p.forcing(x)
            return f, fd, fdd

        has_contact = self.kind is not None
        free = mode == FREE
        below = u[:, 0] < d
        # 1. reaching the gap (closure / contact start)
        t_close = up_cross(u - d[:, None], v, f_gap, free)
        consider(t_close, 0)
        # 2. leaving the gap region downward (free passage or after a KV force release)
        t_leave = up_cross(d[:, None] - u, -v, f_neg_gap, free & ~below)
        consider(t_leave, 1)
        # 3. crest (local max of u) in FREE/KV
        mov = ~stuck
        t_crest = up_cross(-v, -a, f_vel_neg, mov)
        consider(t_crest, 2)
        # 4. back stop
        if inp.back_stop[idx].any():
            t_stop = up_cross(-u, -v, f_neg_u, free & inp.back_stop[idx])
            consider(t_stop, 3)
        # 5. release from the stop
        if stuck.any():
            f, fd, _ = ph.forcing(tg)
            t_rel = up_cross(f, fd, f_force, stuck)
            consider(t_rel, 4)
            # pushed off the stop already (a jump in the pulse, or a landing while the load
            # exceeds the preload): released at once
            f0, fd0, fdd0 = ph.forcing(tau0)
            push = np.where(f0 != 0, f0 > 0, np.where(fd0 != 0, fd0 > 0, fdd0 > 0))
            now = stuck & push
            best = np.where(now, tau0, best)
            kind = np.where(now, 4, kind)
        if self.is_kv:
            K = self.cp["stiffness"][idx][:, None]
            Cc = self.cp["damping"][idx][:, None]
            P = K * (u - d[:, None]) + Cc * v
            Pd = K * v + Cc * a
            kvm = mode == KV

            def f_negP(x, ii):
                p = _take(ph, ii)
                uu, vv, aa = p.evaluate(x)
                jk = p.jerk(x, uu, vv, aa)
                Ki, Ci = K[ii, 0], Cc[ii, 0]
                return -(Ki * (uu - d[ii]) + Ci * vv), -(Ki * vv + Ci * aa), -(Ki * aa + Ci * jk)

            def f_P(x, ii):
                a1, b1, c1 = f_negP(x, ii)
                return -a1, -b1, -c1

            def f_negPd(x, ii):
                p = _take(ph, ii)
                uu, vv, aa = p.evaluate(x)
                jk, sn = p.derivatives(x, uu, vv, aa)
                Ki, Ci = K[ii, 0], Cc[ii, 0]
                return -(Ki * vv + Ci * aa), -(Ki * aa + Ci * jk), -(Ki * jk + Ci * sn)

            t_off = up_cross(-P, -Pd, f_negP, kvm)
            consider(t_off, 5)
            t_pk = up_cross(-Pd, -(K * a), f_negPd, kvm)
            consider(t_pk, 6)
            # re-contact while still past the gap after a force release
            t_on = up_cross(np.where(u > d[:, None], P, -1.0), Pd, f_P, free & (u[:, 0] > d))
            consider(t_on, 7)
        # window end
        t_w = tau0 + span
        ev = best <= t_w
        tnew = np.where(ev, best, t_w)
        # record history before the state jumps
        self._record_window(idx, ph, self.t0[idx] + tau0, self.t0[idx] + tnew,
                            last=~ev & (tnew >= tend))
        uu, vv, aa = ph.evaluate(tnew)
        uu = np.where(stuck, 0.0, uu)
        vv = np.where(stuck, 0.0, vv)
        tt = self.t0[idx] + tnew
        self.tau[idx] = tnew
        self.t[idx] = tt
        self.u[idx] = uu
        self.v[idx] = vv
        self.events[idx] += 1
        # --- apply events
        k = np.where(ev, kind, -1)
        gi = idx
        # closure / contact start
        m0 = k == 0
        if m0.any():
            ii = gi[m0]
            self.u[ii] = inp.gap[ii]
            self._crest(ii, tt[m0], inp.gap[ii])  # a grazing crest may sit at this time
            self._contact_on(ii, tt[m0])
            self.vminus[ii] = vv[m0]
            if has_contact:
                self.mode[ii] = KV if self.is_kv else NL
                self.need[ii] = True
        m1 = k == 1
        if m1.any():
            ii = gi[m1]
            self.u[ii] = inp.gap[ii]
            self._contact_off(ii, tt[m1])
        m2 = k == 2
        if m2.any():
            ii = gi[m2]
            self._crest(ii, tt[m2], uu[m2])
            if inp.early_stop:
                stop = (self.mode[ii] == FREE) & (tt[m2] >= self.pulse_end[ii] - 1e-15)
                self._finish(ii[stop])
        m3 = k == 3
        if m3.any():
            ii = gi[m3]
            self.u[ii] = 0.0
            self.v[ii] = 0.0
            self.mode[ii] = STUCK
            self.need[ii] = True
        m4 = k == 4
        if m4.any():
            ii = gi[m4]
            self.u[ii] = 0.0
            self.v[ii] = 0.0
            self.mode[ii] = FREE
            self.need[ii] = True
        m5 = k == 5
        if m5.any():
            ii = gi[m5]
            self.mode[ii] = FREE
            self.need[ii] = True
            geo = uu[m5] <= inp.gap[ii]
            if geo.any():
                self.u[ii[geo]] = inp.gap[ii[geo]]
                self._contact_off(ii[geo], tt[m5][geo])
        m6 = k == 6
        if m6.any():
            ii = gi[m6]
            P6 = (self.cp["stiffness"][ii] * (uu[m6] - inp.gap[ii])
                  + self.cp["damping"][ii] * vv[m6])
            self.pmax[ii] = np.maximum(self.pmax[ii], P6)
        m7 = k == 7
        if m7.any():
            ii = gi[m7]
            self.mode[ii] = KV
            self.need[ii] = True
        if self.is_kv:
            # peak force also at window samples' ends (covers maxima at phase boundaries)
            kvm = self.mode[idx] == KV
            if kvm.any():
                ii = idx[kvm]
                Pn = (self.cp["stiffness"][ii] * (self.u[ii] - inp.gap[ii])
                      + self.cp["damping"][ii] * self.v[ii])
                self.pmax[ii] = np.maximum(self.pmax[ii], Pn)
        # phase end (piece boundary or horizon)
        pend = ~ev & (t_w >= tend)
        if pend.any():
            ii = gi[pend]
            self.need[ii] = True
        self._check_horizon(idx)

    def _sub_eval(self, ph, ii, x):
        return _take(ph, ii).evaluate(x)

    def _check_horizon(self, idx):
        over = (self.t[idx] >= self.horizon[idx]) & ~self.done[idx]
        if inp_early := self.inp.early_stop:
            st = (self.mode[idx] == STUCK) & (self.t[idx] >= self.pulse_end[idx]) & self.need[idx]
            over = over | (st & inp_early)
        if over.any():
            self._finish(idx[over])
        tooMany = (self.events[idx] >= self.inp.max_events) & ~self.done[idx]
        if tooMany.any():
            self.status[idx[tooMany]] = 1
            self._finish(idx[tooMany])

    def _finish(self, ii):
        ii = ii[~self.done[ii]]
        if ii.size == 0:
            return
        self.done[ii] = True
        self.need[ii] = False
        # the end of the observation can be the maximum
        self._crest(ii, self.t[ii], self.u[ii])
        open_ = ~np.isnan(self.on[ii])
        if open_.any():
            self._contact_off(ii[open_], self.t[ii[open_]])
        if self.inp.early_stop:
            self.horizon[ii] = self.t[ii]

    # ------------------------------------------------------------------ nonlinear contact
    def _nl(self, idx: np.ndarray) -> None:
        """Integrate cases in nonlinear contact until they separate or reach a phase end."""
        inp = self.inp
        kernel = self.kind.kernel
        cp = {k: v[idx] for k, v in self.cp.items()}
        ph = self._sub(idx)
        m = inp.mass[idx]
        d = inp.gap[idx]
        vm = self.vminus[idx]
        sig = ph.sigma
        wn2 = ph.wn2
        t0 = self.t0[idx]
        tend = self.tau_end[idx]
        tau = self.tau[idx].copy()
        u = self.u[idx].copy()
        v = self.v[idx].copy()
        rtol = inp.rtol
        scale_u = d
        scale_v = np.maximum(np.abs(vm), d * np.sqrt(wn2))
        expo = cp.get("exponent", np.ones_like(d))
        K = cp["stiffness"]

        def rhs(tq, uq, vq, sel):
            f, _, _ = _forcing_sel(ph, sel, tq)
            P = kernel({k: w[sel] for k, w in cp.items()}, uq - d[sel], vq, vm[sel])
            return f - 2 * sig[sel] * vq - wn2[sel] * uq - P / m[sel], P

        def local_rate(uq, sel):
            pen = np.maximum(uq - d[sel], 1e-30)
            keff = K[sel] * expo[sel] * pen ** (expo[sel] - 1.0)
            raw1 = kernel({k: w[sel] for k, w in cp.items()}, pen, np.full_like(pen, 1.0),
                          np.maximum(vm[sel], 1e-30))
            raw0 = kernel({k: w[sel] for k, w in cp.items()}, pen, np.zeros_like(pen),
                          np.maximum(vm[sel], 1e-30))
            ceff = np.maximum(raw1 - raw0, 0.0)
            w_loc = np.sqrt(keff / m[sel] + wn2[sel])
            return w_loc, ceff / m[sel] + 2 * sig[sel]

        h = self.h_nl[idx].copy()
        new = np.isnan(h)
        if new.any():
            sel = np.nonzero(new)[0]
            vv = np.maximum(np.abs(v[sel]), 1e-6)
            # Hertz-type scale of the penetration and the contact time
            dm = ((expo[sel] + 1) * m[sel] * vv**2 / (2 * K[sel])) ** (1 / (expo[sel] + 1))
            h[sel] = np.clip(dm / vv / 50.0, 1e-12, None)
        active = np.ones(idx.size, bool)
        steps = np.zeros(idx.size, int)
        sep = np.zeros(idx.size, bool)
        while active.any():
            s = np.nonzero(active)[0]
            ts, us, vs = tau[s], u[s], v[s]
            wl, rate = local_rate(us, s)
            hmax = np.minimum(0.3 / wl, 2.5 / np.maximum(rate, 1e-300))
            hs = np.minimum(np.minimum(h[s], hmax), tend[s] - ts)
            hs = np.maximum(hs, 1e-300)
            k1, P1 = rhs(ts, us, vs, s)
            ks_u = []
            ks_v = []
            ku, kv = vs, k1
            ks_u.append(ku)
            ks_v.append(kv)
            for i in range(1, 7):
                uu_ = us + hs * sum(_A[i][j] * ks_u[j] for j in range(i))
                vv_ = vs + hs * sum(_A[i][j] * ks_v[j] for j in range(i))
                acc, _ = rhs(ts + _Cn[i] * hs, uu_, vv_, s)
                ks_u.append(vv_)
                ks_v.append(acc)
            un = us + hs * sum(_B[j] * ks_u[j] for j in range(7))
            vn = vs + hs * sum(_B[j] * ks_v[j] for j in range(7))
            eu = hs * sum(_E[j] * ks_u[j] for j in range(7))
            evv = hs * sum(_E[j] * ks_v[j] for j in range(7))
            err = np.maximum(np.abs(eu) / (rtol * (scale_u[s] + np.abs(un - d[s])) * 1e-3
                                          + rtol * np.abs(un - d[s])),
                             np.abs(evv) / (rtol * scale_v[s]))
            ok = err <= 1.0
            fac = np.clip(0.9 * np.where(err > 0, err, 1e-10) ** -0.2, 0.2, 5.0)
            steps[s] += 1
            # rejected steps: shrink
            h[s] = np.where(ok, np.minimum(hs * fac, hmax * 4), hs * np.minimum(fac, 0.9))
            if not ok.all():
                under = ~ok & (hs < 1e-15 * np.maximum(np.abs(ts + t0[s]), 1e-9))
                if under.any():
                    bad = s[under]
                    self.status[idx[bad]] = 2
                    active[bad] = False
            if not ok.any():
                continue
            so = s[ok]
            hs_o = hs[ok]
            tn = ts[ok] + hs_o
            u0_, v0_, a0_ = us[ok], vs[ok], k1[ok]
            un_o, vn_o = un[ok], vn[ok]
            a1_, P_end = rhs(tn, un_o, vn_o, so)
            # crest inside the step (velocity changes sign + to -)
            cr = (v0_ > 0) & (vn_o <= 0)
            if cr.any():
                tc, uc = _hermite_crest(u0_[cr], v0_[cr], a0_[cr], un_o[cr], vn_o[cr],
                                        a1_[cr], hs_o[cr])
                self._crest(idx[so[cr]], t0[so[cr]] + ts[ok][cr] + tc, uc)
            # separation inside the step
            sp = un_o <= d[so]
            tcut = tn.copy()
            ucut, vcut = un_o.copy(), vn_o.copy()
            if sp.any():
                q = np.nonzero(sp)[0]
                tr = _hermite_root(u0_[q] - d[so[q]], v0_[q], un_o[q] - d[so[q]], vn_o[q],
                                   hs_o[q])
                # re-integrate exactly to the root (twice, Newton-corrected)
                uq, vq = u0_[q], v0_[q]
                for _ in range(3):
                    ue, ve = _dp5_step(rhs, ts[ok][q], uq, vq, tr, so[q])
                    tr = tr - (ue - d[so[q]]) / np.where(ve < 0, ve, -1e-30)
                    tr = np.clip(tr, 0.0, hs_o[q])
                ue, ve = _dp5_step(rhs, ts[ok][q], uq, vq, tr, so[q])
                tcut[q] = ts[ok][q] + tr
                ucut[q] = d[so[q]]
                vcut[q] = ve
            # history
            if self.t_eval is not None:
                self._record_nl(idx[so], t0[so] + ts[ok], t0[so] + tcut, u0_, v0_, a0_,
                                un_o, vn_o, a1_, hs_o, d[so], cp, vm[so], kernel, so)
            tau[so] = tcut
            u[so] = ucut
            v[so] = vcut
            Pe = kernel({k: w[so] for k, w in cp.items()}, ucut - d[so], vcut, vm[so])
            pk = np.maximum(P_end * ~sp, Pe)
            # the force peak lies inside a step: sample the quintic interpolant there too
            frac = np.where(sp, (tcut - ts[ok]) / hs_o, 1.0)
            cpo = {k: w[so] for k, w in cp.items()}
            for x in (0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875):
                ux, vx = _hermite5(u0_, v0_, a0_, un_o, vn_o, a1_, hs_o, x * frac)
                pk = np.maximum(pk, kernel(cpo, ux - d[so], vx, vm[so]))
            self.pmax[idx[so]] = np.maximum(self.pmax[idx[so]], pk)
            done_sep = sp
            sep[so[done_sep]] = True
            finished = done_sep | (tcut >= tend[so])
            active[so[finished]] = False
            over = steps[s] >= inp.max_steps
            if over.any():
                self.status[idx[s[over]]] = 3
                active[s[over]] = False
        self.steps[idx] += steps
        self.h_nl[idx] = h
        gi = idx
        self.tau[gi] = tau
        self.t[gi] = t0 + tau
        self.u[gi] = u
        self.v[gi] = v
        self.events[gi] += 1
        if sep.any():
            ii = gi[sep]
            self._contact_off(ii, self.t[ii])
            self.mode[ii] = FREE
            self.h_nl[ii] = np.nan
        self.need[gi] = True
        bad = self.status[gi] >= 2
        if bad.any():
            self._finish(gi[bad])
        self._check_horizon(gi)

    def _record_nl(self, gidx, ta, tb, u0, v0, a0, u1, v1, a1, h, d, cp, vm, kernel, so):
        te = self.t_eval[gidx]
        sel = (te >= ta[:, None]) & (te < tb[:, None])
        if not sel.any():
            return
        x = np.where(sel, (te - ta[:, None]) / h[:, None], 0.0)
        uu, vv = _hermite5(u0[:, None], v0[:, None], a0[:, None], u1[:, None], v1[:, None],
                           a1[:, None], h[:, None], x)
        r, c = np.nonzero(sel)
        self.hu[gidx[r], c] = uu[r, c]
        self.hv[gidx[r], c] = vv[r, c]
        P = kernel({k: w[so][r] for k, w in cp.items()}, uu[r, c] - d[r], vv[r, c], vm[r])
        self.hp[gidx[r], c] = P

    # ------------------------------------------------------------------ main loop
    def run(self) -> dict[str, np.ndarray]:
        it = 0
        while True:
            act = ~self.done
            if not act.any():
                break
            it += 1
            need = np.nonzero(act & self.need)[0]
            self._init_phases(need)
            self._check_horizon(need)
            act = ~self.done
            nl = np.nonzero(act & (self.mode == NL))[0]
            cf = np.nonzero(act & (self.mode != NL))[0]
            if cf.size:
                self._window(cf)
            if nl.size:
                self._nl(nl)
        return self._results()

    def _results(self) -> dict[str, np.ndarray]:
        nc = self.nc
        first = np.where(nc > 0, self.c_off[:, 0] - self.c_on[:, 0], 0.0)
        out = dict(
            closed=~np.isnan(self.closure),
            closure_time=self.closure,
            max_displacement=self.umax,
            time_of_max=self.tmax,
            contact_duration=self.cdur,
            first_contact_duration=first,
            bounces=np.maximum(nc - 1, 0),
            n_contacts=nc,
            peak_contact_force=self.pmax,
            contact_on=self.c_on[:, : max(int(nc.max()), 1)],
            contact_off=self.c_off[:, : max(int(nc.max()), 1)],
            status=self.status,
            horizon=self.horizon if self.inp.early_stop else np.minimum(self.t, self.horizon),
            steps=self.steps,
        )
        if self.t_eval is not None:
            out.update(displacement=self.hu, velocity=self.hv, contact_force=self.hp)
        return out


class _SubFun:
    """Wrap an event function for a subset of the window's cases."""

    def __init__(self, fun, ii):
        self.fun = fun
        self.ii = ii

    def f(self, x):
        return self.fun(x, self.ii)[0]

    def fd(self, x):
        f, fp, _ = self.fun(x, self.ii)
        return f, fp

    def d(self, x):
        _, fp, fpp = self.fun(x, self.ii)
        return fp, fpp


def _take(ph: Phase, ii) -> Phase:
    return Phase(*(getattr(ph, f)[ii] for f in ph.__dataclass_fields__))


def _forcing_sel(ph: Phase, sel, t):
    w = ph.w[sel]
    sw, cw = np.sin(w * t), np.cos(w * t)
    f = ph.p0[sel] + ph.p1[sel] * t + ph.S[sel] * sw + ph.C[sel] * cw
    return f, None, None


# Dormand-Prince 5(4) tableau (Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19)
_Cn = [0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0]
_A = [
    [],
    [1 / 5],
    [3 / 40, 9 / 40],
    [44 / 45, -56 / 15, 32 / 9],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
]
_B = [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0]
_Bs = [5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40]
_E = [b - bs for b, bs in zip(_B, _Bs, strict=True)]


def _dp5_step(rhs, t, u, v, h, sel):
    ks_u, ks_v = [v], [rhs(t, u, v, sel)[0]]
    for i in range(1, 6):
        uu = u + h * sum(_A[i][j] * ks_u[j] for j in range(i))
        vv = v + h * sum(_A[i][j] * ks_v[j] for j in range(i))
        ks_u.append(vv)
        ks_v.append(rhs(t + _Cn[i] * h, uu, vv, sel)[0])
    un = u + h * sum(_B[j] * ks_u[j] for j in range(6))
    vn = v + h * sum(_B[j] * ks_v[j] for j in range(6))
    return un, vn


def _hermite5(u0, v0, a0, u1, v1, a1, h, x):
    """Quintic Hermite interpolant (u, u', u'' at both ends) at fraction x of the step."""
    x2, x3 = x * x, x * x * x
    h00 = 1 - 10 * x3 + 15 * x3 * x - 6 * x3 * x2
    h10 = x - 6 * x3 + 8 * x3 * x - 3 * x3 * x2
    h20 = 0.5 * x2 - 1.5 * x3 + 1.5 * x3 * x - 0.5 * x3 * x2
    h01 = 10 * x3 - 15 * x3 * x + 6 * x3 * x2
    h11 = -4 * x3 + 7 * x3 * x - 3 * x3 * x2
    h21 = 0.5 * x3 - x3 * x + 0.5 * x3 * x2
    u = h00 * u0 + h10 * h * v0 + h20 * h * h * a0 + h01 * u1 + h11 * h * v1 + h21 * h * h * a1
    d00 = (-30 * x2 + 60 * x3 - 30 * x3 * x) / h
    d10 = (1 - 18 * x2 + 32 * x3 - 15 * x3 * x) / h
    d20 = (x - 4.5 * x2 + 6 * x3 - 2.5 * x3 * x) / h
    d01 = -d00
    d11 = (-12 * x2 + 28 * x3 - 15 * x3 * x) / h
    d21 = (1.5 * x2 - 4 * x3 + 2.5 * x3 * x) / h
    v = d00 * u0 + d10 * h * v0 + d20 * h * h * a0 + d01 * u1 + d11 * h * v1 + d21 * h * h * a1
    return u, v


def _hermite_root(f0, fp0, f1, fp1, h):
    """Root in [0, h] of the cubic Hermite interpolant of f with f0 > 0 >= f1 (bisection)."""
    lo = np.zeros_like(h)
    hi = h.copy()

    def ev(t):
        x = t / h
        return ((2 * x**3 - 3 * x**2 + 1) * f0 + (x**3 - 2 * x**2 + x) * h * fp0
                + (-2 * x**3 + 3 * x**2) * f1 + (x**3 - x**2) * h * fp1)

    for _ in range(60):
        mid = 0.5 * (lo + hi)
        pos = ev(mid) > 0
        lo = np.where(pos, mid, lo)
        hi = np.where(pos, hi, mid)
    return 0.5 * (lo + hi)


def _hermite_crest(u0, v0, a0, u1, v1, a1, h):
    """Time in the step and height of the crest of the quintic Hermite interpolant."""
    lo = np.zeros_like(h)
    hi = np.ones_like(h)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        _, vm = _hermite5(u0, v0, a0, u1, v1, a1, h, mid)
        pos = vm > 0
        lo = np.where(pos, mid, lo)
        hi = np.where(pos, hi, mid)
    x = 0.5 * (lo + hi)
    uc, _ = _hermite5(u0, v0, a0, u1, v1, a1, h, x)
    return x * h, uc


def run(inp: EngineInput) -> dict[str, np.ndarray]:
    """Run a batch through the engine.

    Parameters
    ----------
    inp : EngineInput
        The batch (SI arrays of shape (n,)).

    Returns
    -------
    dict
        Arrays of shape (n,): ``closed``, ``closure_time`` [s], ``max_displacement`` [m],
        ``time_of_max`` [s], ``contact_duration`` [s], ``first_contact_duration`` [s],
        ``bounces``, ``n_contacts``, ``peak_contact_force`` [N], ``status``, ``horizon`` [s],
        ``contact_on``/``contact_off`` (n, k) [s]; and the histories ``displacement``,
        ``velocity``, ``contact_force`` of shape ``t_eval.shape`` when ``t_eval`` is given.
    """
    return _Engine(inp).run()
