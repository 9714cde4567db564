"""Compiled per-case kernel for the closed-form modes (numba), run over a batch in parallel.

The same hybrid model, closed forms and contact integrator as :mod:`gswitch.engine.core`
(modes STUCK, FREE, Kelvin-Voigt contact in closed form, nonlinear contact with adaptive
Dormand-Prince 5(4); no contact law = free passage through the gap), written as a scalar event
loop per case and compiled with numba (``nogil``), with the batch spread over the cores by
threads (``GSWITCH_THREADS`` overrides the count).
It is a second implementation: the test-suite checks the two against each other and against
scipy.

Events are searched on 16 samples per period of the fastest component; the scan stops at the
first sample interval holding an event (direct sign change, or a crest of the event function
that pokes through the level between samples), which is then refined by safeguarded Newton on
the closed form.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

try:  # numba is a dependency; keep the package importable without it (numpy engine fallback)
    import numba as nb

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    HAVE_NUMBA = False

__all__ = ["HAVE_NUMBA", "run", "supports"]

FREE, STUCK, KV, NL = 0, 1, 2, 3
_SUB = 16
_NP = 18  # phase coefficient count
_MAXC = 64  # stored contact intervals per case


_HERTZ_FACTOR = {
    # hysteresis factor alpha in P = K delta^n (1 + alpha delta'/v-), from the restitution e
    "HuntCrossley": lambda e: 1.5 * (1.0 - e),
    "LankaraniNikravesh": lambda e: 0.75 * (1.0 - e * e),
    "Flores": lambda e: 1.6 * (1.0 - e) / e,
}


def supports(inp) -> bool:
    """Whether the compiled kernel handles this batch (every law gswitch ships)."""
    if not HAVE_NUMBA:
        return False
    kind = inp.contact_kind
    return kind is None or getattr(kind, "linear", False) or kind.__name__ in (
        "Impact", *_HERTZ_FACTOR)


def _law_arrays(inp, n):
    """Law code (0 none, 1 Kelvin-Voigt, 2 Impact, 3 Hertz-type) and its per-case parameters."""

    def arr(key, default=0.0):
        return np.ascontiguousarray(np.broadcast_to(inp.contact.get(key, default), (n,)), float)

    kind = inp.contact_kind
    zero = np.zeros(n)
    if kind is None:
        return 0, zero, zero, zero, zero
    if getattr(kind, "linear", False):
        return 1, arr("stiffness"), arr("damping"), zero, zero
    if kind.__name__ == "Impact":
        return 2, arr("stiffness"), arr("damping"), arr("exponent"), arr("penetration")
    alpha = _HERTZ_FACTOR[kind.__name__](arr("restitution"))
    return 3, arr("stiffness"), zero, arr("exponent"), np.ascontiguousarray(alpha)


if HAVE_NUMBA:
    jit = nb.njit(cache=True, fastmath=False, nogil=True)

    @jit
    def _sinc(x):
        if abs(x) < 1e-8:
            return 1.0 - x * x / 6.0
        return math.sin(x) / x

    @jit
    def _make(P, u0, v0, sig, wn2, p0, p1, S, C, w):
        beta2 = wn2 - sig * sig
        under = beta2 >= 0.0
        beta = math.sqrt(beta2) if under else 0.0
        gam = 0.0 if under else math.sqrt(-beta2)
        und = sig == 0.0
        A1 = p1 / wn2
        A0 = (p0 - 2.0 * sig * A1) / wn2
        X = 0.0
        Y = 0.0
        if not und:
            D = wn2 - w * w
            E = 2.0 * sig * w
            det = D * D + E * E
            X = (D * S + E * C) / det
            Y = (D * C - E * S) / det
        P[0] = sig
        P[1] = wn2
        P[2] = p0
        P[3] = p1
        P[4] = S
        P[5] = C
        P[6] = w
        P[7] = beta
        P[8] = gam
        P[9] = 1.0 if under else 0.0
        P[10] = 1.0 if und else 0.0
        P[11] = A0
        P[12] = A1
        P[13] = X
        P[14] = Y
        P[15] = u0 - A0 - Y
        P[16] = v0 - A1 - w * X
        P[17] = math.sqrt(wn2)

    @jit
    def _eval(P, tau):
        u, v, a, _, _ = _eval_sc(P, tau)
        return u, v, a

    @jit
    def _eval_sc(P, tau):
        """State at ``tau`` and ``sin, cos`` of the forcing phase (reused by the caller)."""
        sig = P[0]
        wn2 = P[1]
        w = P[6]
        S = P[4]
        C = P[5]
        y0 = P[15]
        yd0 = P[16]
        if P[9] > 0.5:
            e = math.exp(-sig * tau)
            eC = e * math.cos(P[7] * tau)
            eS = e * tau * _sinc(P[7] * tau)
        else:
            gam = P[8]
            r2 = sig + gam
            r1 = wn2 / r2
            E1 = math.exp(-r1 * tau)
            E2 = math.exp(-r2 * tau)
            eC = 0.5 * (E1 + E2)
            eS = -E1 * math.expm1(-2.0 * gam * tau) / (2.0 * gam)
        u = y0 * eC + (yd0 + sig * y0) * eS + P[11] + P[12] * tau
        v = yd0 * eC - (sig * yd0 + wn2 * y0) * eS + P[12]
        sw = math.sin(w * tau)
        cw = math.cos(w * tau)
        if P[10] > 0.5:
            if S != 0.0 or C != 0.0:
                wn = P[17]
                Sig = w + wn
                dl = w - wn
                sc = _sinc(0.5 * dl * tau)
                sS = math.sin(0.5 * Sig * tau)
                cS = math.cos(0.5 * Sig * tau)
                swn = math.sin(wn * tau)
                iS = 1.0 / Sig
                u += -S * iS * (tau * cS * sc - swn / wn) + C * iS * tau * sS * sc
                v += S * w * iS * tau * sS * sc + C * iS * (w * tau * cS * sc + swn)
        else:
            u += P[13] * sw + P[14] * cw
            v += w * (P[13] * cw - P[14] * sw)
        f = P[2] + P[3] * tau + S * sw + C * cw
        a = f - 2.0 * sig * v - wn2 * u
        return u, v, a, sw, cw

    @jit
    def _forcing(P, tau):
        w = P[6]
        sw = math.sin(w * tau)
        cw = math.cos(w * tau)
        f = P[2] + P[3] * tau + P[4] * sw + P[5] * cw
        fd = P[3] + w * (P[4] * cw - P[5] * sw)
        fdd = -w * w * (P[4] * sw + P[5] * cw)
        return f, fd, fdd

    @jit
    def _state(P, tau):
        """Displacement, velocity, acceleration, jerk, snap and the forcing at ``tau``."""
        u, v, a, sw, cw = _eval_sc(P, tau)
        w = P[6]
        f = P[2] + P[3] * tau + P[4] * sw + P[5] * cw
        fd = P[3] + w * (P[4] * cw - P[5] * sw)
        fdd = -w * w * (P[4] * sw + P[5] * cw)
        j = fd - 2.0 * P[0] * a - P[1] * v
        sn = fdd - 2.0 * P[0] * j - P[1] * a
        return u, v, a, j, sn, f, fd, fdd

    @jit
    def _pick(kind, u, v, a, j, sn, f, fd, fdd, d, K, Cc):
        """Event function value and two derivatives; events are up-crossings of zero."""
        if kind == 0:  # reach the gap
            return u - d, v, a
        if kind == 1:  # leave the gap region
            return d - u, -v, -a
        if kind == 2:  # crest
            return -v, -a, -j
        if kind == 3:  # back stop
            return -u, -v, -a
        if kind == 4:  # release from the stop: net forcing per unit mass
            return f, fd, fdd
        if kind == 5:  # KV force falls to zero
            return -(K * (u - d) + Cc * v), -(K * v + Cc * a), -(K * a + Cc * j)
        if kind == 6:  # KV force peak
            return -(K * v + Cc * a), -(K * a + Cc * j), -(K * j + Cc * sn)
        # kind 7: KV force rises again while past the gap
        if u <= d:
            return -1.0, 0.0, 0.0
        return K * (u - d) + Cc * v, K * v + Cc * a, K * a + Cc * j

    @jit
    def _efun(kind, P, tau, d, K, Cc):
        if kind == 4:
            return _forcing(P, tau)
        u, v, a, j, sn, f, fd, fdd = _state(P, tau)
        return _pick(kind, u, v, a, j, sn, f, fd, fdd, d, K, Cc)

    @jit
    def _newton(kind, deriv, P, lo, hi, flo, fhi, d, K, Cc):
        """Root of the event function (deriv=0) or of its derivative (deriv=1) in [lo, hi]."""
        if flo == 0.0:
            return lo
        if fhi == 0.0:
            return hi
        if flo < 0.0:
            a, b = lo, hi
        else:
            a, b = hi, lo
        x = lo - flo * (hi - lo) / (fhi - flo)
        if not (min(lo, hi) < x < max(lo, hi)):
            x = 0.5 * (lo + hi)
        scale = max(abs(lo), abs(hi), abs(hi - lo))
        tol = 1e-13 * scale
        for _ in range(80):
            f0, f1, f2 = _efun(kind, P, x, d, K, Cc)
            if deriv == 1:
                f, df = f1, f2
            else:
                f, df = f0, f1
            if f == 0.0:
                return x
            if f < 0.0:
                a = x
            else:
                b = x
            xn = x - f / df if df != 0.0 else 0.5 * (a + b)
            if not (min(a, b) <= xn <= max(a, b)) or not math.isfinite(xn):
                xn = 0.5 * (a + b)
            if abs(xn - x) <= tol or abs(b - a) <= tol:
                return xn
            x = xn
        return x

    @jit
    def _scan(P, kinds, nk, tau0, span, d, K, Cc):
        """First event in (tau0, tau0+span]: returns (tau, kind) or (inf, -1)."""
        fa = np.empty(8)
        pa = np.empty(8)
        fb = np.empty(8)
        pb = np.empty(8)
        u, v, a, j, sn, f, fd, fdd = _state(P, tau0)
        for q in range(nk):
            f0, f1, _ = _pick(kinds[q], u, v, a, j, sn, f, fd, fdd, d, K, Cc)
            fa[q] = f0
            pa[q] = f1
        ta = tau0
        eps = tau0 + 1e-10 * span
        for s in range(1, _SUB + 1):
            tb = tau0 + span * s / _SUB
            best = np.inf
            bk = -1
            u, v, a, j, sn, f, fd, fdd = _state(P, tb)
            for q in range(nk):
                kq = kinds[q]
                f0, f1, _ = _pick(kq, u, v, a, j, sn, f, fd, fdd, d, K, Cc)
                fb[q] = f0
                pb[q] = f1
                r = np.inf
                if fa[q] < 0.0 and f0 >= 0.0:
                    hi = tb
                    fh = f0
                    if pa[q] > 0.0 and f1 <= 0.0:  # a crest inside: the crossing precedes it
                        hi = _newton(kq, 1, P, ta, tb, pa[q], f1, d, K, Cc)
                        fh, _, _ = _efun(kq, P, hi, d, K, Cc)
                        fh = max(fh, 0.0)
                    r = _newton(kq, 0, P, ta, hi, fa[q], fh, d, K, Cc)
                elif fa[q] < 0.0 and f0 < 0.0 and pa[q] > 0.0 and f1 <= 0.0:
                    tc = _newton(kq, 1, P, ta, tb, pa[q], f1, d, K, Cc)
                    fc, _, _ = _efun(kq, P, tc, d, K, Cc)
                    if fc >= 0.0:
                        r = _newton(kq, 0, P, ta, tc, fa[q], fc, d, K, Cc)
                if r > eps and r < best:
                    best = r
                    bk = kq
            if bk >= 0:
                return best, bk
            for q in range(nk):
                fa[q] = fb[q]
                pa[q] = pb[q]
            ta = tb
        return np.inf, -1


    # ------------------------------------------------------------------ nonlinear contact
    _CN = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
    _AM = np.array([
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0.0],
        [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
    ])
    _BW = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
    _EW = _BW - np.array([5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200,
                          187 / 2100, 1 / 40])

    @jit
    def _nlforce(law, K, ex, Cc, ax, vm, pen, dv):
        """Impact (law 2) or Hertz-type with hysteresis damping factor ``ax`` (law 3) [N]."""
        if pen <= 0.0:
            return 0.0
        base = K * pen**ex
        if law == 2:
            D = min(pen / ax, 1.0)
            f = base + Cc * D * D * (3.0 - 2.0 * D) * dv
        elif vm > 0.0:
            f = base * (1.0 + ax * dv / vm)
        else:
            f = base
        return max(f, 0.0)

    @jit
    def _nlacc(P, law, m, d, K, ex, Cc, ax, vm, tau, u, v):
        f, _, _ = _forcing(P, tau)
        return f - 2.0 * P[0] * v - P[1] * u - _nlforce(law, K, ex, Cc, ax, vm, u - d, v) / m

    @jit
    def _dp5(P, law, m, d, K, ex, Cc, ax, vm, tau, u, v, a0, h):
        ku = np.empty(7)
        kv = np.empty(7)
        ku[0] = v
        kv[0] = a0
        for st in range(1, 7):
            uu = u
            vv = v
            for q in range(st):
                uu += h * _AM[st, q] * ku[q]
                vv += h * _AM[st, q] * kv[q]
            ku[st] = vv
            kv[st] = _nlacc(P, law, m, d, K, ex, Cc, ax, vm, tau + _CN[st] * h, uu, vv)
        un = u
        vn = v
        eu = 0.0
        ev = 0.0
        for q in range(7):
            un += h * _BW[q] * ku[q]
            vn += h * _BW[q] * kv[q]
            eu += h * _EW[q] * ku[q]
            ev += h * _EW[q] * kv[q]
        return un, vn, eu, ev, kv[6]

    @jit
    def _herm5(u0, v0, a0, u1, v1, a1, h, x):
        x2 = x * x
        x3 = x2 * x
        x4 = x3 * x
        x5 = x4 * x
        u = ((1 - 10 * x3 + 15 * x4 - 6 * x5) * u0 + (x - 6 * x3 + 8 * x4 - 3 * x5) * h * v0
             + (0.5 * x2 - 1.5 * x3 + 1.5 * x4 - 0.5 * x5) * h * h * a0
             + (10 * x3 - 15 * x4 + 6 * x5) * u1 + (-4 * x3 + 7 * x4 - 3 * x5) * h * v1
             + (0.5 * x3 - x4 + 0.5 * x5) * h * h * a1)
        d00 = (-30 * x2 + 60 * x3 - 30 * x4) / h
        v = (d00 * u0 + (1 - 18 * x2 + 32 * x3 - 15 * x4) * v0
             + (x - 4.5 * x2 + 6 * x3 - 2.5 * x4) * h * a0 - d00 * u1
             + (-12 * x2 + 28 * x3 - 15 * x4) * v1 + (1.5 * x2 - 4 * x3 + 2.5 * x4) * h * a1)
        return u, v

    @jit
    def _pushed(P):
        """Whether the net load at the phase start pushes the mass off its stop: the first
        non-zero of (f, f', f'') is positive."""
        f, fd, fdd = _forcing(P, 0.0)
        if f != 0.0:
            return f > 0.0
        if fd != 0.0:
            return fd > 0.0
        return fdd > 0.0

    @jit
    def _close(i, t, on, nc, cdur, first, c_on, c_off):
        """End the open contact interval ``[on, t]``: returns ``(on, nc, cdur, first)``."""
        if math.isnan(on):
            return on, nc, cdur, first
        if nc < _MAXC:
            c_on[i, nc] = on
            c_off[i, nc] = t
        if nc == 0:
            first = t - on
        return np.nan, nc + 1, cdur + t - on, first

    @jit
    def _case(i, m, k, c, d, F0, g, stop, edges, c0, c1, s, cc, w, horizon, early, K, Cc,
              law, ex, ax, rtol, max_steps, u_init, v_init, t_eval, o_f, o_i, c_on, c_off,
              h_u, h_v, h_p, max_events):
        kv = law == 1
        p = c0.shape[1]
        pend = edges[i, p]
        hz = horizon[i]
        if early:
            hz = min(hz, pend + 2.0 * 2.0 * math.pi / math.sqrt(k / m))
        P = np.empty(_NP)
        kinds = np.empty(8, np.int64)
        t = 0.0
        u = u_init
        v = v_init
        mode = STUCK if (stop and u <= 0.0 and v <= 0.0) else FREE
        closure = np.nan
        umax = u
        tmax = 0.0
        pmax = 0.0
        on = np.nan
        nc = 0
        cdur = 0.0
        first = 0.0
        status = 0
        nev = 0
        nrec = t_eval.shape[1] if t_eval.shape[0] > 0 else 0
        ir = 0
        vm = 0.0
        hnl = np.nan
        steps = 0
        while True:
            # ---- phase set-up at time t
            j = -1
            for q in range(p + 1):
                if edges[i, q] <= t:
                    j = q
            if 0 <= j < p:
                seg_end = edges[i, j + 1]
                s0 = t - edges[i, j]
                a0 = c0[i, j]
                a1 = c1[i, j]
                S = s[i, j]
                Cq = cc[i, j]
                ww = w[i, j]
            else:
                seg_end = edges[i, 0] if j < 0 else np.inf
                s0 = 0.0
                a0 = 0.0
                a1 = 0.0
                S = 0.0
                Cq = 0.0
                ww = 0.0
            sw0 = math.sin(ww * s0)
            cw0 = math.cos(ww * s0)
            kk = k
            cq = c
            p0 = g * (a0 + a1 * s0) - F0 / m
            if mode == KV:
                kk += K
                cq += Cc
                p0 += K * d / m
            _make(P, u, v, cq / (2 * m), kk / m, p0, g * a1, g * (S * cw0 - Cq * sw0),
                  g * (S * sw0 + Cq * cw0), ww)
            t0 = t
            tend = max(min(seg_end, hz) - t, 0.0)
            if mode == STUCK and t < hz and _pushed(P):
                # pushed off the stop already (a jump in the pulse, or a landing while the
                # load exceeds the preload): released at once
                mode = FREE
                u = 0.0
                v = 0.0
                continue
            if early and mode == STUCK and t >= pend:
                hz = t
                break
            if t >= hz:
                break
            tau = 0.0
            newphase = False
            if mode == NL:
                # ---- adaptive Dormand-Prince 5(4) until separation or the phase end
                scale_v = max(abs(vm), d * P[17])
                a0 = _nlacc(P, law, m, d, K, ex, Cc, ax, vm, tau, u, v)
                if math.isnan(hnl):
                    vv0 = max(abs(v), 1e-6)
                    dm_ = ((ex + 1.0) * m * vv0 * vv0 / (2.0 * K)) ** (1.0 / (ex + 1.0))
                    hnl = max(dm_ / vv0 / 50.0, 1e-12)
                sep = False
                while tau < tend:
                    steps += 1
                    if steps > max_steps:
                        status = 3
                        break
                    pen = max(u - d, 1e-30)
                    keff = K * ex * pen ** (ex - 1.0)
                    ceff = (_nlforce(law, K, ex, Cc, ax, max(vm, 1e-30), pen, 1.0)
                            - _nlforce(law, K, ex, Cc, ax, max(vm, 1e-30), pen, 0.0))
                    wl = math.sqrt(keff / m + P[1])
                    rate = max(ceff, 0.0) / m + 2.0 * P[0]
                    hmax = min(0.3 / wl, 2.5 / max(rate, 1e-300))
                    h = max(min(hnl, hmax, tend - tau), 1e-300)
                    un, vn, eu, ev, a1 = _dp5(P, law, m, d, K, ex, Cc, ax, vm, tau, u, v, a0, h)
                    dl = abs(un - d)
                    err = max(abs(eu) / (rtol * (d + dl) * 1e-3 + rtol * dl),
                              abs(ev) / (rtol * scale_v))
                    fac = min(max(0.9 * max(err, 1e-10) ** -0.2, 0.2), 5.0)
                    if err > 1.0:
                        hnl = h * min(fac, 0.9)
                        if h < 1e-15 * max(t0 + tau, 1e-9):
                            status = 2
                            break
                        continue
                    hnl = min(h * fac, hmax * 4.0)
                    frac = 1.0
                    if un <= d:  # separation inside the step: root of the interpolant
                        lo = 0.0
                        hi = 1.0
                        for _ in range(60):
                            mid = 0.5 * (lo + hi)
                            um, _ = _herm5(u, v, a0, un, vn, a1, h, mid)
                            if um > d:
                                lo = mid
                            else:
                                hi = mid
                        tr = 0.5 * (lo + hi) * h
                        for _ in range(3):  # re-integrate exactly to the root
                            ue, ve, _, _, _ = _dp5(P, law, m, d, K, ex, Cc, ax, vm, tau, u, v,
                                                   a0, tr)
                            if ve < 0.0:
                                tr = min(max(tr - (ue - d) / ve, 0.0), h)
                        ue, ve, _, _, _ = _dp5(P, law, m, d, K, ex, Cc, ax, vm, tau, u, v, a0,
                                               tr)
                        frac = tr / h
                        sep = True
                    # crest, force peak and history inside the accepted (part of the) step
                    if v > 0.0 and vn <= 0.0:
                        lo = 0.0
                        hi = 1.0
                        for _ in range(60):
                            mid = 0.5 * (lo + hi)
                            _, vmid = _herm5(u, v, a0, un, vn, a1, h, mid)
                            if vmid > 0.0:
                                lo = mid
                            else:
                                hi = mid
                        xc = 0.5 * (lo + hi)
                        uc, _ = _herm5(u, v, a0, un, vn, a1, h, xc)
                        if uc > umax:
                            umax = uc
                            tmax = t0 + tau + xc * h
                    for q in range(1, 9):
                        ux, vx = _herm5(u, v, a0, un, vn, a1, h, q / 8.0 * frac)
                        pmax = max(pmax, _nlforce(law, K, ex, Cc, ax, vm, ux - d, vx))
                    tcut = tau + frac * h
                    lastp = (not sep) and tcut >= tend
                    while ir < nrec and (t_eval[i, ir] < t0 + tcut
                                         or (lastp and t_eval[i, ir] <= t0 + tcut)):
                        x = (t_eval[i, ir] - t0 - tau) / h
                        ux, vx = _herm5(u, v, a0, un, vn, a1, h, x)
                        h_u[i, ir] = ux
                        h_v[i, ir] = vx
                        h_p[i, ir] = _nlforce(law, K, ex, Cc, ax, vm, ux - d, vx)
                        ir += 1
                    if sep:
                        tau = tcut
                        u = d
                        v = ve
                        break
                    tau = tcut
                    u = un
                    v = vn
                    a0 = a1
                t = t0 + tau
                if status != 0:
                    break
                if sep:
                    mode = FREE
                    hnl = np.nan
                    on, nc, cdur, first = _close(i, t, on, nc, cdur, first, c_on, c_off)
                elif seg_end <= hz and abs(t - seg_end) <= 1e-12 * max(seg_end, 1e-300):
                    t = seg_end
                continue
            while not newphase:
                nev += 1
                if nev > max_events:
                    status = 1
                    break
                nk = 0
                if mode == STUCK:
                    kinds[0] = 4
                    nk = 1
                elif mode == FREE:
                    kinds[0] = 0
                    kinds[1] = 2
                    nk = 2
                    if u >= d:  # at or past the gap: watch for leaving it
                        kinds[nk] = 1
                        nk += 1
                    if kv and u > d:
                        kinds[nk] = 7
                        nk += 1
                    if stop:
                        kinds[nk] = 3
                        nk += 1
                else:
                    kinds[0] = 5
                    kinds[1] = 2
                    kinds[2] = 6
                    nk = 3
                wf = max(P[17], P[6], P[0])
                span = min(2.0 * math.pi / wf, tend - tau)
                tev, kev = _scan(P, kinds, nk, tau, span, d, K, Cc)
                tnew = tev if kev >= 0 else tau + span
                # history samples in [t0 + tau, t0 + tnew)
                tw = t0 + tnew
                last = kev < 0 and tnew >= tend
                while ir < nrec and (t_eval[i, ir] < tw or (last and t_eval[i, ir] <= tw)):
                    if mode == STUCK:
                        h_u[i, ir] = 0.0
                        h_v[i, ir] = 0.0
                    else:
                        uu, vv, _ = _eval(P, t_eval[i, ir] - t0)
                        h_u[i, ir] = uu
                        h_v[i, ir] = vv
                        if mode == KV:
                            h_p[i, ir] = max(K * (uu - d) + Cc * vv, 0.0)
                    ir += 1
                uu, vv, aa = _eval(P, tnew)
                if mode == STUCK:
                    uu = 0.0
                    vv = 0.0
                tau = tnew
                t = t0 + tnew
                u = uu
                v = vv
                if mode == KV:
                    pmax = max(pmax, K * (u - d) + Cc * v)
                if kev == 0:
                    u = d
                    on = t
                    if d > umax:  # a grazing crest may sit within rounding of this time
                        umax = d
                        tmax = t
                    if math.isnan(closure):
                        closure = t
                    vm = v
                    if kv:
                        mode = KV
                        newphase = True
                    elif law >= 2:
                        mode = NL
                        newphase = True
                        hnl = np.nan
                elif kev == 1:
                    u = d
                    on, nc, cdur, first = _close(i, t, on, nc, cdur, first, c_on, c_off)
                elif kev == 2:
                    if u > umax:
                        umax = u
                        tmax = t
                    if early and mode == FREE and t >= pend - 1e-15:
                        newphase = True
                        hz = t
                elif kev == 3:
                    u = 0.0
                    v = 0.0
                    mode = STUCK
                    newphase = True
                elif kev == 4:
                    u = 0.0
                    v = 0.0
                    mode = FREE
                    newphase = True
                elif kev == 5:
                    mode = FREE
                    newphase = True
                    if u <= d:
                        u = d
                        on, nc, cdur, first = _close(i, t, on, nc, cdur, first, c_on, c_off)
                elif kev == 7:
                    mode = KV
                    newphase = True
                if kev < 0 and tau >= tend:
                    newphase = True
                    t = t0 + tend if tend > 0.0 else t
                    if seg_end <= hz and abs(t - seg_end) <= 1e-12 * max(seg_end, 1e-300):
                        t = seg_end  # land exactly on the piece boundary
            if status != 0:
                break
        # the end of the observation can be the maximum
        if u > umax:
            umax = u
            tmax = t
        on, nc, cdur, first = _close(i, t, on, nc, cdur, first, c_on, c_off)
        o_f[i, 0] = closure
        o_f[i, 1] = umax
        o_f[i, 2] = tmax
        o_f[i, 3] = cdur
        o_f[i, 4] = first
        o_f[i, 5] = pmax
        o_f[i, 6] = hz if early else min(t, hz)
        o_i[i, 0] = nc
        o_i[i, 1] = status
        o_i[i, 2] = steps

    @jit
    def _batch(lo, hi, m, k, c, d, F0, g, stop, edges, c0, c1, s, cc, w, horizon, early, K, Cc,
               law, ex, ax, rtol, max_steps, u0, v0, t_eval, o_f, o_i, c_on, c_off, h_u, h_v,
               h_p, max_events):
        for i in range(lo, hi):
            _case(i, m[i], k[i], c[i], d[i], F0[i], g[i], stop[i], edges, c0, c1, s, cc, w,
                  horizon, early, K[i], Cc[i], law, ex[i], ax[i], rtol, max_steps, u0[i], v0[i],
                  t_eval, o_f, o_i, c_on, c_off, h_u, h_v, h_p, max_events)
        return 0


def _threads(n: int) -> int:
    """Worker threads for a batch of ``n`` cases: the cores, and no more than ``n / 256``."""
    env = os.environ.get("GSWITCH_THREADS")
    cores = int(env) if env else (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                                  else (os.cpu_count() or 1))
    return max(1, min(cores, n // 256))


def run(inp) -> dict[str, np.ndarray]:
    """Run a batch (an :class:`~gswitch.engine.core.EngineInput`) through the compiled kernel.

    Returns the same dictionary as :func:`gswitch.engine.core.run`.
    """
    n = inp.mass.shape[0]
    fo = inp.forcing
    law, K, Cc, ex, ax = _law_arrays(inp, n)
    u0 = np.zeros(n) if inp.u0 is None else np.ascontiguousarray(inp.u0, float)
    v0 = np.zeros(n) if inp.v0 is None else np.ascontiguousarray(inp.v0, float)
    t_eval = np.zeros((0, 0)) if inp.t_eval is None else np.ascontiguousarray(inp.t_eval, float)
    shp = t_eval.shape if inp.t_eval is not None else (0, 0)
    h_u = np.full(shp, np.nan)
    h_v = np.full(shp, np.nan)
    h_p = np.zeros(shp)
    o_f = np.zeros((n, 7))
    o_i = np.zeros((n, 3), np.int64)
    c_on = np.full((n, _MAXC), np.nan)
    c_off = np.full((n, _MAXC), np.nan)
    c = np.ascontiguousarray

    args = (c(inp.mass, float), c(inp.stiffness, float), c(inp.damping, float),
            c(inp.gap, float), c(inp.preload, float), c(inp.gain, float),
            c(inp.back_stop, np.bool_), c(fo.edges), c(fo.c0), c(fo.c1), c(fo.s), c(fo.c),
            c(fo.w), c(inp.horizon, float), bool(inp.early_stop), K, Cc, law, ex, ax,
            float(inp.rtol), int(inp.max_steps), u0, v0, t_eval, o_f, o_i, c_on, c_off, h_u,
            h_v, h_p, int(inp.max_events))
    nt = _threads(n)
    if nt == 1:
        _batch(0, n, *args)
    else:
        # the kernel releases the GIL: interleaved slices keep the threads' loads even
        cuts = np.linspace(0, n, 4 * nt + 1).astype(int)
        with ThreadPoolExecutor(nt) as pool:
            list(pool.map(lambda q: _batch(cuts[q], cuts[q + 1], *args), range(4 * nt)))
    nc = o_i[:, 0]
    kmax = max(int(min(nc.max(), _MAXC)), 1)
    out = dict(
        closed=~np.isnan(o_f[:, 0]),
        closure_time=o_f[:, 0],
        max_displacement=o_f[:, 1],
        time_of_max=o_f[:, 2],
        contact_duration=o_f[:, 3],
        first_contact_duration=o_f[:, 4],
        bounces=np.maximum(nc - 1, 0),
        n_contacts=np.minimum(nc, _MAXC),
        peak_contact_force=o_f[:, 5],
        contact_on=c_on[:, :kmax],
        contact_off=c_off[:, :kmax],
        status=o_i[:, 1],
        horizon=o_f[:, 6],
        steps=o_i[:, 2],
    )
    if inp.t_eval is not None:
        out.update(displacement=h_u, velocity=h_v, contact_force=h_p)
    return out
