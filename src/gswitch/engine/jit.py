"""The fast engine: a compiled per-case event loop (numba), run over a batch by threads.

Model (SI, per case)

.. math::

    m \\ddot u = \\gamma m a(t) - F_0 - c \\dot u - k u + N_{stop} - P(u - d, \\dot u, v^-)

Each case is, at any time, in one phase:

``STUCK``
    on the back stop (``u = 0``) while ``gamma a(t) <= F0/m``; it leaves when that net load
    turns positive (the first non-zero of ``f, f', f''`` decides at a jump of the pulse).
``FREE``
    no contact force: linear motion under the piecewise forcing, in closed form
    (constant + ramp + sinusoid against the damped oscillator, see :mod:`.linear`).
``KV``
    pressed on a Kelvin-Voigt electrode: also linear (``k + K``, ``c + C``), closed form, until
    the force ``K delta + C delta'`` falls to zero.
``NL``
    in contact with a nonlinear law (Impact, Hunt-Crossley, ...): adaptive Dormand-Prince
    8(5,3) (DOP853) with its 7th-order dense output, until the penetration returns to zero.
    While pressed it integrates the law's smooth unclamped branch
    (:func:`gswitch.contact.law_force_raw`); where that falls to zero (a damping term
    outweighs the elastic one: the clamp ``max(0, .)`` has a kink there) the zero is an event,
    and the clamped law (:func:`gswitch.contact.law_force`) takes over until the force is
    positive again at a step end.

The force laws are not restated here: the kernel calls :func:`gswitch.contact.law_force` on
the packed parameter rows of the law (:meth:`gswitch.contact.ContactLaw.pack`). The stop and
its release, the contact intervals and the records are each written once, in this module.
New physics slots in as a phase (a second body or a latch is a new mode with its own event
functions; a force with no closed form, such as squeeze-film damping or an electrostatic
pull, moves the motion into the integrated phase, whose right-hand side is ``_nlacc``).

Event location: what is guaranteed
----------------------------------
In the closed-form phases every event is an up-crossing of zero of a smooth function ``g``
of the exact solution (reaching or leaving the gap, landing on the stop, the release load,
the Kelvin-Voigt force falling to zero or rising again, and the crests of ``u`` and of the
force). The search over a phase does not sample; it proves:

- On an interval ``[a, b]`` of length ``h`` the exact solution is a short sum of damped
  sinusoids and polynomials, so every derivative has a cheap upper bound ``M_n`` over the
  interval (amplitude times rate to the power n, e.g. ``|c| w_n^n e^{-sigma a}``). The cubic
  Hermite interpolant ``H`` of ``g, g'`` at the ends then satisfies ``|g - H| <= M_4 h^4 /
  384``: when ``max H + M_4 h^4/384 < 0`` the interval holds no root -- it is ruled out,
  not sampled. A sign change is accepted as the first root only when ``g'`` is proven of one
  sign over the interval (same bound on ``g'`` with ``M_5``), so a double crossing inside an
  interval cannot pass as a single one. Anything not proven is split in two, left half first.
- After an event the state sits on that event's surface (``u = d`` after a separation, the
  force at zero after a Kelvin-Voigt release, the crest after a crest). The search restarts
  one-sided: the first derivative of ``g`` there that is not rounding noise gives the side it
  leaves to, and a Taylor bound with the ``M_4`` remainder proves the first sub-interval free,
  so a re-contact right after a separation (a hop shorter than any step) is found.
- Interval ends belong to both neighbours: the displacement, the force and their maxima are
  taken at every event and every phase end (a crest on a pulse edge or the window end counts).
- Splitting stops at ``1e-12`` of the fastest period (or 4 ulp of the time); a function still
  unresolved there is tangent to zero within rounding and its touch point counts as the root
  (a grazing closure is a closure).

The crests of ``u`` and of the Kelvin-Voigt force are records found by the same proofs inside
one search (they do not end it). A record is resolved to ``1e-13`` of its value: on an interval
where its possible rise (``max |u'| h``, or ``(K max |u'| + C max |u''|) h``) is below that, the
larger end is recorded and the crests inside are not searched for. This is what lets a damped
transient settle: once the proven bounds of ``u', u''`` fall below the rounding of the computed
``u'' = f - 2 sigma u' - wn^2 u`` (its terms cancel, ``~1e-16 |f|``), no interval can be proven
free of the crests of rounding noise, and the search would split each interval to the floor
(resting Kelvin-Voigt contact under a sustained load ran into the iteration cap).

In contact (``NL``) the integrator is DOP853 (order 8,
Hairer's error estimate: the 5th-order one corrected by the 3rd-order one, each component
against ``rtol`` times its scale: the penetration plus 1e-3 of the gap, and the larger of the
approach speed and ``d wn``; ``rtol`` is 1e-10 by default from :func:`gswitch.simulate`).
Steps are at most 0.3 / the linearised contact frequency and 5 / its damping rate (DOP853 is
stable on the negative real axis to -6.4; past the kink the rate is the one-sided derivative,
zero where the force stays clamped, and at the kink itself, where the unclamped force falls
through zero and the clamped one stays at zero ahead, the contact-free caps); the step size is
PI-controlled (Hairer's, beta 0.04) in the transient and past the kink, and by DOP853's standard
``err^(-1/8)`` in the release (pressed, velocity <= 0), where the error falls as the force relaxes
and the PI memory held the step back. The first step past the kink is tried long enough to reach
the gap under the contact-free motion (its error is controlled as any step's; the force rising
again inside it is a rejected step). In every step where an event or a history sample may lie
(the end below the gap, the velocity rising through zero, a sample time, the unclamped force
below zero at the end or at a stage), the step's 7th-order continuous extension (3 more
evaluations) is built: the separation and a dip below the gap inside one step (its trough, the
velocity's zero, is checked, not only its end) are located on it by Newton's method on the
polynomial (its exact derivative; to rounding), the kink by 16 samples, then regula falsi
(Anderson-Bjorck, to 1e-13 of the step); the separation time is then integrated to exactly
(Newton on re-integrated partial steps, until converged) and the kink's time integrated to
(the force is continuous there: a kink, not a jump); the peak force is located on it (Brent's
parabolic search to ~1e-6 of the step, over the step around each discrete force maximum where
the force rises or falls, and over a separating step whose force was above zero: a contact's
first step, or a stage past the kink) and valued on the integrated state at that time (a
stationary maximum's location error enters only at second order). The crest of ``u`` (the
velocity falling through zero) needs no continuous extension: guessed on the step's quintic
Hermite interpolant (``u, u', u''`` at both ends; ~1e-5 of the step), it is the integrated
state's there corrected by one Newton step, ``u - u'^2 / (2 u'')`` at ``dt = -u' / u''`` (an
error of ``|j| |dt|^3 / 6``, its time's ``|j| dt^2 / (2 |u''|)``, ``j`` the jerk: ~1e-20 m and
~1e-18 s at the PF-1's crests; integrated again if ``|dt|`` is above 1e-3 of the step). There
the guarantee is the integrator's (local error below ``rtol``), not a proof: two force maxima
inside one step would be seen as one.

Measured choice of the contact integrator (``benchmarks/README.md``): on the Adams-default
IMPACT contact of the PF-1 (over-damped, ``c/m`` up to 1e6-1e7 1/s) most steps resolve the
impact transient itself (the velocity falling from ~1 m/s to rest in ~10 us), where any method
of a given order needs about the same steps; an implicit Radau IIA(5) took 3.5x more steps than
DP5 at the same tolerances, DOP853 2.5-3.6x fewer. Of the step tries left (~40 a contact at
rtol 1e-10) ~23 resolve the transient, ~15 the over-damped release (the force falling slowly
to zero, steps limited by the error of the stiff damping at ``h c/m ~ 2-3``) and ~2 the flight
inside the gap past the kink; about 40 % of the contact's time was the law's ``pow`` (now
``exp(e ln pen)`` in :mod:`gswitch.contact`, about twice as fast). In the stages the law's
power is its binomial series about the step's start (:func:`gswitch.contact.power_near`:
``pen0^e (1 + x)^e`` to degree 10 on ``|x| <= X``, within a few ulp; the stage's relative
change ``x`` from its displacement in Nystrom form, ``c h v + h^2 (A A k)``), outside that
radius the anchors' table (:func:`gswitch.contact.power_far`: ``(1 + x)^e`` as the tabulated
power of the nearest of 16 anchors a binade times the same series in the ratio to it, for
ratios ``2^-8 ... 2^8``, within 3 ulp), so every step from a penetration above zero is taken by
a version with no ``log``/``exp`` in its stages (none of their calls' register saves); the
exact power only in a contact's first step (from zero penetration) and where a stage leaves
the table's reach. The step's end takes its power by the same series about the start, and the
exact power every 8th accepted step (the references' chain of roundings, a few ulp a step,
restarted); the step cap's law evaluations take theirs from the state's reference. The step
controller's ``err^-a`` is taken by a coarse ``log2``/``exp2`` on the bits (within ~2e-4 of
the factor: a heuristic, the error test itself is exact), no ``log``/``exp`` calls between
one step and the next.

Performance note: every array handed to a compiled function is reference-counted at each call
(atomic increments); the hot helpers therefore take and return scalars and tuples (the phase
coefficients ``P``, derivatives, bounds, the law's parameter row), which halved the search time;
the contact integrator's stages of ``u`` and ``v`` share one scratch array (one count a step,
not two). The contact integrator and its dense output take their multiply-adds as explicit
fused multiply-adds (``llvm.fma``, rounded once; not the compiler's contraction, whose choices
differed between a fresh build and a cached one): its stages are a dependency chain (each needs
the previous ones' force), so their latency is the step's time; for the same reason the stages
multiply by ``1 / m`` instead of dividing by ``m``.

Settling: a flight shorter than ``1e-10`` of the natural period ``2 pi sqrt(m/k)`` (a bounce
below the resolution, the tail of a Zeno sequence on the electrode under a sustained load) is
merged into the contact it left (which keeps the approach speed ``v-`` of its first impact), so
a shrinking bounce sequence ends in resting contact; the number merged is reported (``settled``;
the resolution is ``EngineInput.settle_resolution``). The back stop is rigid and plastic: a
landing rests at once. A sequence longer than the event budget ends with status ``max_events``
(truncated), never silently. Contact intervals are stored on demand (no fixed cap).
"""

from __future__ import annotations

import cmath
import math
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

try:  # numba is a dependency; keep the package importable without it (reference fallback)
    import numba as nb

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    HAVE_NUMBA = False

__all__ = ["HAVE_NUMBA", "run", "supports", "SETTLE_RESOLUTION"]

FREE, STUCK, KV, NL = 0, 1, 2, 3
_NP = 18  # phase coefficient count
PHASE_SIZE = _NP  # public: length of a phase tuple
_SLOTS = 4  # contact intervals a case in the output rows (more: the batch's overflow store)
OVERFLOW = 64  # first size of a batch's overflow store [intervals]; it doubles when full
#: Default of ``EngineInput.settle_resolution``: a flight shorter than this fraction of the
#: natural period 2 pi sqrt(m/k) is merged into the contact it left.
SETTLE_RESOLUTION = 1e-10
_HCAP = 0.25  # longest search interval, fraction of the fastest period
_HMIN = 1e-12  # splitting floor, fraction of the fastest period
_NOISE = 1e-9  # a derivative below this fraction of its bound is rounding noise
_KSUB = 16  # the kink scan's sub-intervals of a step (its resolution of a double crossing)
_REC = 1e-13  # resolution of a record (crest of u or of the force), relative to its value
_SCAN_CAP = 200000  # interval iterations per search (a safeguard; status max_events)
_ZB = (0.0,) * 14  # bounds not computed yet
# contact steps: at most _WCAP / (the linearised contact frequency), so one step never holds
# two force maxima, and _RCAP / (the linearised damping rate): DOP853 is stable on the
# negative real axis to -6.4 (|R(z)| < 0.06 at z = -5)
_WCAP = 0.3
_RCAP = 5.0
_LOG1EM4 = math.log2(1e-4)  # the least error the PI controller remembers (log2)
# the step controller's coarse log2 and exp2 (_log2c, _exp2c): cubics on the mantissa, through
# both ends of [1, 2) (continuous, increasing), fitted for the least largest error
_L2A = 1.4228654
_L2B = -0.5820856
_L2C = 1.0 - _L2A - _L2B
_E2A = 0.6954244
_E2B = 0.2263077
_E2C = 1.0 - _E2A - _E2B


def supports(inp) -> bool:
    """Whether the compiled kernel handles this batch (numba present, a law with a code)."""
    if not HAVE_NUMBA:
        return False
    kind = inp.contact_kind
    return kind is None or getattr(kind, "code", 0) > 0


if HAVE_NUMBA:
    from .. import contact as _contact
    from ..contact import compiled as _compiled_laws
    from . import kernelcache as _kernelcache

    law_force = _compiled_laws()
    law_force_raw = _contact.law_force_raw  # compiled by the call above
    law_force_raw_near = _contact.law_force_raw_near
    law_force_raw_pe = _contact.law_force_raw_pe
    law_parts_near = _contact.law_parts_near
    law_power = _contact.law_power
    law_power_near = _contact.law_power_near
    law_series = _contact.law_series
    power_ref = _contact.power_ref
    POWER_TABLE = _contact.POWER_TABLE
    power_ref_at = _contact.power_ref_at
    law_table = _contact.law_table
    _TAB = 32  # offset of the law power's anchor table in the stage scratch (after the stages)

    jit = nb.njit(cache=True, fastmath=False, nogil=True)
    # small helpers taking arrays are inlined in numba's IR: a call boundary would reference-
    # count every array argument (atomic NRT_incref / NRT_decref, half the time of a search)
    jit_inline = nb.njit(cache=True, fastmath=False, nogil=True, inline="always")
    # the contact integrator's stages and dense output take their multiply-adds as explicit
    # fused multiply-adds (:func:`gswitch.fma.fma`, rounded once), which shortens the stages'
    # dependency chain; not the compiler's contraction, whose choices differed between a fresh
    # build and the cached one (:mod:`gswitch.fma`)
    from ..fma import fma as _fma
    from ..fma import register as _register_fma

    _register_fma()

    @nb.extending.intrinsic
    def unowned(typingctx, arr):
        """The array ``arr`` as a view of the same data with no owner (a null ``meminfo``):
        reference counting it does nothing (each count of an owned array is an atomic operation,
        at every call of a compiled helper that takes it). Only while something else keeps
        ``arr`` (an argument of the calling function: its caller holds it)."""

        def codegen(context, builder, signature, args):
            ty = signature.args[0]
            src = context.make_array(ty)(context, builder, value=args[0])
            out = context.make_array(ty)(context, builder)
            context.populate_array(
                out,
                data=src.data,
                shape=src.shape,
                strides=src.strides,
                itemsize=src.itemsize,
                meminfo=None,
                parent=None,
            )
            return out._getvalue()

        return arr(arr), codegen

    _unowned = unowned

    @jit
    def _sinc(x):
        if abs(x) < 1e-8:
            return 1.0 - x * x / 6.0
        return math.sin(x) / x

    # numba keys a cached kernel by its own file only: after a change to a source it compiles
    # in (a force law in contact.py), drop the stale kernels before their first call
    _cache_dir = _kernelcache.cache_dir(_sinc)
    if _cache_dir is not None:
        _kernelcache.refresh(_cache_dir)

    @jit
    def _expm1c(z):
        """``exp(z) - 1`` for complex ``z`` without cancellation at small ``|z|``."""
        x = z.real
        y = z.imag
        sh = math.sin(0.5 * y)
        return complex(math.expm1(x) * math.cos(y) - 2.0 * sh * sh, math.exp(x) * math.sin(y))

    @jit
    def _zs_damped(sig, beta, w, tau):
        """Zero-state response ``x`` to ``e^(i w t)`` of ``x'' + 2 sig x' + wn2 x``, and ``x'``.

        With ``r = -sig + i beta``: ``x = (E(r) - E(conj r)) / (2 i beta)``, ``x' = (r E(r) -
        conj(r) E(conj r)) / (2 i beta)``, ``E(r) = (e^(r t) - e^(i w t)) / (r - i w)``. Near
        resonance ``E(r) = e^(i w t) t phi((r - i w) t)``, ``phi(z) = expm1(z) / z``, the damped
        form of the undamped sinc branch: no 1/zeta term cancels. Returns ``Re x, Im x, Re x',
        Im x'`` [s^2, s^2, s, s]."""
        eiw = complex(math.cos(w * tau), math.sin(w * tau))
        r = complex(-sig, beta)
        rb = complex(-sig, -beta)
        z = (r - 1j * w) * tau
        phi = _expm1c(z) / z if z != 0.0 else 1.0 + 0.0j
        E1 = eiw * tau * phi
        E2 = (cmath.exp(rb * tau) - eiw) / (rb - 1j * w)
        k = 1.0 / (2j * beta)
        x = (E1 - E2) * k
        xd = (r * E1 - rb * E2) * k
        return x.real, x.imag, xd.real, xd.imag

    @jit
    def _make(u0, v0, sig, wn2, p0, p1, S, C, w):
        """Coefficients of ``u'' + 2 sig u' + wn2 u = p0 + p1 t + S sin wt + C cos wt``.

        Returned as a tuple of ``_NP`` floats (passed by value: an array would be
        reference-counted at every call of the functions that read it)."""
        beta2 = wn2 - sig * sig
        under = beta2 >= 0.0
        beta = math.sqrt(beta2) if under else 0.0
        gam = 0.0 if under else math.sqrt(-beta2)
        wn = math.sqrt(wn2)
        # undamped near resonance: the cancellation-free form; elsewhere the plain particular
        # solution X sin + Y cos is exact to round-off (|wn^2 - w^2| >= 0.1 wn (w + wn))
        near = (S != 0.0 or C != 0.0) and abs(w - wn) < 0.1 * wn
        und = sig == 0.0 and near
        # lightly damped near resonance (sig < 0.1 wn): X, Y ~ 1/zeta would cancel against the
        # free part, so the zero-state response is kept whole instead (branch code 2)
        dnd = near and 0.0 < sig < 0.1 * wn
        A1 = p1 / wn2
        A0 = (p0 - 2.0 * sig * A1) / wn2
        X = 0.0
        Y = 0.0
        if not (und or dnd):
            D = wn2 - w * w
            E = 2.0 * sig * w
            det = D * D + E * E
            X = (D * S + E * C) / det
            Y = (D * C - E * S) / det
        return (
            sig,
            wn2,
            p0,
            p1,
            S,
            C,
            w,
            beta,
            gam,
            1.0 if under else 0.0,
            1.0 if und else (2.0 if dnd else 0.0),
            A0,
            A1,
            X,
            Y,
            u0 - A0 - Y,
            v0 - A1 - w * X,
            wn,
        )

    @jit_inline
    def _eval(P, tau):
        """Displacement and velocity of the phase at ``tau``."""
        sw, cw = _forcing_sc(P[6], tau)
        return _eval_with(P, tau, sw, cw)

    @jit_inline
    def _forcing_sc(w, tau):
        """``sin, cos`` of the forcing phase ``w tau`` (0 and 1 for an unforced phase)."""
        return (math.sin(w * tau) if w != 0.0 else 0.0), (math.cos(w * tau) if w != 0.0 else 1.0)

    @jit_inline
    def _forcing_rot(P, tau):
        """``(al, be)``: the phase's forcing sinusoid ``S sin w(tau + t) + C cos w(tau + t)``
        as ``al cos wt + be sin wt`` of the time ``t`` from ``tau`` (``al = S sin + C cos``,
        ``be = S cos - C sin`` at ``w tau``; zero, and no sine taken, when ``S = C = 0``: after
        a half-sine)."""
        if P[4] == 0.0 and P[5] == 0.0:
            return 0.0, 0.0
        s0 = math.sin(P[6] * tau)
        c0 = math.cos(P[6] * tau)
        return _fma(P[4], s0, P[5] * c0), _fma(P[4], c0, -P[5] * s0)

    @jit_inline
    def _eval_with(P, tau, sw, cw):
        """Displacement and velocity of the phase at ``tau``, given ``sw, cw`` of
        :func:`_forcing_sc` (two phases under the same forcing share them)."""
        sig = P[0]
        wn2 = P[1]
        w = P[6]
        S = P[4]
        C = P[5]
        y0 = P[15]
        yd0 = P[16]
        if P[9] > 0.5:
            e = math.exp(-sig * tau) if sig != 0.0 else 1.0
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
        if P[10] > 1.5:
            xr, xi, dr, di = _zs_damped(sig, P[7], w, tau)
            u += C * xr + S * xi
            v += C * dr + S * di
        elif P[10] > 0.5:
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
        if P[10] < 0.5:
            u += P[13] * sw + P[14] * cw
            v += w * (P[13] * cw - P[14] * sw)
        return u, v

    @jit_inline
    def _derivs(P, tau):
        """``D, F``: ``D[n] = u^(n)(tau)`` for n = 0..7 and ``F[n] = f^(n)(tau)`` for n = 0..5.

        Higher derivatives from the equation itself, ``u^(n+2) = f^(n) - 2 sig u^(n+1) - wn2
        u^(n)``."""
        sw, cw = _forcing_sc(P[6], tau)
        return _derivs_with(P, tau, sw, cw)

    @jit_inline
    def _derivs_with(P, tau, sw, cw):
        """:func:`_derivs` given ``sw, cw`` of :func:`_forcing_sc`."""
        u, v = _eval_with(P, tau, sw, cw)
        w = P[6]
        a1 = P[4] * sw + P[5] * cw  # S sin + C cos
        b1 = P[4] * cw - P[5] * sw  # its derivative / w
        f0 = P[2] + P[3] * tau + a1
        f1 = P[3] + w * b1
        w2 = w * w
        f2 = -w2 * a1
        f3 = -w2 * w * b1
        f4 = w2 * w2 * a1
        f5 = w2 * w2 * w * b1
        s2 = 2.0 * P[0]
        wn2 = P[1]
        d2 = f0 - s2 * v - wn2 * u
        d3 = f1 - s2 * d2 - wn2 * v
        d4 = f2 - s2 * d3 - wn2 * d2
        d5 = f3 - s2 * d4 - wn2 * d3
        d6 = f4 - s2 * d5 - wn2 * d4
        d7 = f5 - s2 * d6 - wn2 * d5
        return (u, v, d2, d3, d4, d5, d6, d7), (f0, f1, f2, f3, f4, f5)

    @jit_inline
    def _ubounds(P, a, b):
        """``B`` (14 floats): ``B[n] >= max |u^(n)|`` over ``tau`` in ``[a, b]`` for n = 1..7
        and the forcing's ``B[8 + n] >= max |f^(n)|``, n = 1..5 (``B[0], B[8]`` unused)."""
        sig = P[0]
        wn2 = P[1]
        wn = P[17]
        y0 = P[15]
        Bh = P[16] + sig * y0
        ay = abs(y0)
        ab = abs(Bh)
        w = P[6]
        S = P[4]
        C = P[5]
        amp = math.sqrt(S * S + C * C)
        under = P[9] > 0.5
        beta = P[7]
        gam = P[8]
        if under:
            sb = sig + beta
            ea = math.exp(-sig * a)
            cc = math.sqrt(y0 * y0 + (Bh / beta) ** 2) if beta > 0.0 else math.inf
        else:
            r2 = sig + gam
            r1 = wn2 / r2
            c1 = abs(0.5 * (y0 + Bh / gam))
            c2 = abs(0.5 * (y0 - Bh / gam))
            e1 = math.exp(-r1 * a)
            e2 = math.exp(-r2 * a)
            ecosh = 0.5 * (e1 + e2)
            sb = r2
        und = 0.5 < P[10] < 1.5
        dnd = P[10] > 1.5
        # damped near resonance: |E(r)^(n)| <= n Om^(n-1) e^(-sig a) + w^n b (|phi| <= 1 as
        # Re z <= 0) or <= (wn^n e^(-sig a) + w^n) / |r - i w|; |E(conj r)^(n)| <= (wn^n
        # e^(-sig a) + w^n) / (beta + w); |x^(n)| <= their sum / (2 beta), |u_s^(n)| <= amp |x^(n)|
        if dnd:
            eda = math.exp(-sig * a)
            gap_r = math.sqrt(sig * sig + (beta - w) ** 2)
        Sig = w + wn
        Om = max(w, wn)
        den = abs(w * w - wn2)
        px = math.sqrt(P[13] * P[13] + P[14] * P[14])
        # running powers (no pow calls): x^n and x^(n-1) for each rate
        p_sb = 1.0  # sb^(n-1)
        p_sig = 1.0  # sig^(n-1)
        p_wn = 1.0  # wn^(n-1)
        p_w = 1.0  # w^(n-1)
        p_om = 1.0  # Om^(n-1)
        p_r1 = 1.0
        p_r2 = 1.0
        b1 = b2 = b3 = b4 = b5 = b6 = b7 = 0.0
        for n in range(1, 8):
            q_sb = p_sb * sb
            q_sig = p_sig * sig
            q_wn = p_wn * wn
            q_w = p_w * w
            if under:
                hb = ea * (ay * q_sb + ab * (q_sig * b + n * p_sb))
                hb = min(hb, ea * cc * q_wn)
            else:
                p_r1 *= r1
                p_r2 *= r2
                hb = c1 * p_r1 * e1 + c2 * p_r2 * e2
                hb = min(hb, ecosh * (ay * q_sb + ab * (q_sig * b + n * p_sb)))
            pb = 0.0
            if und:
                if amp > 0.0:
                    q_om = p_om * Om
                    pb = (abs(S) + abs(C)) / Sig * (b * q_om + n * p_om) + abs(S) / Sig * p_wn
                    if den > 0.0:
                        pb = min(pb, (abs(S) + abs(C)) * (q_w + q_wn) / den + abs(S) * p_wn / Sig)
                    p_om = q_om
            elif dnd:
                q_om = p_om * Om
                tr = eda * q_wn + q_w
                e1b = n * p_om * eda + q_w * b
                if gap_r > 0.0:
                    e1b = min(e1b, tr / gap_r)
                pb = amp * (e1b + tr / (beta + w)) / (2.0 * beta)
                p_om = q_om
            elif w != 0.0:
                pb = px * q_w
            val = hb + pb + (abs(P[12]) if n == 1 else 0.0)
            if n == 1:
                b1 = val
            elif n == 2:
                b2 = val
            elif n == 3:
                b3 = val
            elif n == 4:
                b4 = val
            elif n == 5:
                b5 = val
            elif n == 6:
                b6 = val
            else:
                b7 = val
            p_sb = q_sb
            p_sig = q_sig
            p_wn = q_wn
            p_w = q_w
        w2 = w * w
        f1 = amp * w + abs(P[3])
        f2 = amp * w2
        f3 = f2 * w
        f4 = f2 * w2
        f5 = f4 * w
        return (0.0, b1, b2, b3, b4, b5, b6, b7, 0.0, f1, f2, f3, f4, f5)

    @jit_inline
    def _coef(kind, d, K, Cc):
        """Event function ``g = cu (u - off) + cv u' + ca u''`` (kind 4: the forcing)."""
        if kind == 0:  # reach the gap
            return 1.0, 0.0, 0.0, d
        if kind == 1:  # leave the gap
            return -1.0, 0.0, 0.0, d
        if kind == 2:  # crest of u
            return 0.0, -1.0, 0.0, 0.0
        if kind == 3:  # land on the back stop
            return -1.0, 0.0, 0.0, 0.0
        if kind == 5:  # Kelvin-Voigt force falls to zero
            return -K, -Cc, 0.0, d
        if kind == 6:  # Kelvin-Voigt force crest
            return 0.0, -K, -Cc, 0.0
        if kind == 7:  # Kelvin-Voigt force rises from zero again while past the gap
            return K, Cc, 0.0, d
        return 0.0, 0.0, 0.0, 0.0

    @jit_inline
    def _g(kind, d0, d1, d2, f, d, K, Cc, first):
        """``g^(n)`` from ``d0, d1, d2 = u^(n), u^(n+1), u^(n+2)`` and ``f = f^(n)`` (kind 4,
        the release load); ``first``: n = 0. Scalars, not arrays: an array argument would be
        reference-counted at every call."""
        if kind == 4:
            return f
        cu, cv, ca, off = _coef(kind, d, K, Cc)
        r = cu * d0 + cv * d1 + ca * d2
        if first:
            r -= cu * off
        return r

    @jit_inline
    def _gbound(kind, b0, b1, b2, bf, d, K, Cc):
        """Bound of ``|g^(n)|`` from the bounds ``b0, b1, b2`` of ``|u^(n)|, |u^(n+1)|,
        |u^(n+2)|`` (and ``bf`` of ``|f^(n)|``, kind 4) over an interval."""
        if kind == 4:
            return bf
        cu, cv, ca, _ = _coef(kind, d, K, Cc)
        r = abs(cu) * b0
        if cv != 0.0:
            r += abs(cv) * b1
        if ca != 0.0:
            r += abs(ca) * b2
        return r

    @jit
    def _cubic_max(ga, pa, gb, pb, h):
        """Maximum over ``[0, 1]`` of the cubic Hermite interpolant and its position."""
        c0 = ga
        c1 = h * pa
        c2 = -3.0 * ga - 2.0 * h * pa + 3.0 * gb - h * pb
        c3 = 2.0 * ga + h * pa - 2.0 * gb + h * pb
        best = ga
        xb = 0.0
        if gb > best:
            best = gb
            xb = 1.0
        # roots of qa x^2 + qb x + qc = H'(x), in the cancellation-free form
        qa = 3.0 * c3
        qb = 2.0 * c2
        qc = c1
        disc = qb * qb - 4.0 * qa * qc
        if disc >= 0.0:
            qq = -0.5 * (qb + math.copysign(math.sqrt(disc), qb))
            for r in range(2):
                if r == 0:
                    if qa == 0.0:
                        continue
                    x = qq / qa
                else:
                    if qq == 0.0:
                        continue
                    x = qc / qq
                if 0.0 < x < 1.0:
                    val = c0 + x * (c1 + x * (c2 + x * c3))
                    if val > best:
                        best = val
                        xb = x
        return best, xb

    # Public names of the closed-form phase helpers: the extended model's engine
    # (:mod:`gswitch.engine.jit_extended`) builds its free two-body phase on them.
    #: ``phase_coefficients(u0, v0, sig, wn2, p0, p1, S, C, w)`` -> phase tuple (see ``_make``)
    phase_coefficients = _make
    #: ``phase_state(P, tau)`` -> ``(u, u')``
    phase_state = _eval
    #: ``phase_state_with(P, tau, sw, cw)``: the same given the forcing's ``sin, cos``
    phase_state_with = _eval_with
    #: ``phase_derivatives(P, tau)`` -> ``(D, F)``: ``u^(n)``, n = 0..7, forcing ``f^(n)``, n = 0..5
    phase_derivatives = _derivs
    #: ``phase_derivatives_with(P, tau, sw, cw)``: the same given the forcing's ``sin, cos``
    phase_derivatives_with = _derivs_with
    #: ``forcing_sincos(w, tau)`` -> ``(sin w tau, cos w tau)`` as the phase functions take them
    forcing_sincos = _forcing_sc
    #: ``phase_bounds(P, a, b)`` -> 14 bounds of ``|u^(n)|`` and ``|f^(n)|`` over ``[a, b]``
    phase_bounds = _ubounds
    #: ``cubic_max(ga, pa, gb, pb, h)`` -> maximum of the cubic Hermite interpolant and its place
    cubic_max = _cubic_max

    @jit_inline
    def _halley(x, f, df, ddf, a, b, fine, tol):
        """One safeguarded Halley step for a root bracketed in ``[a, b]`` (``f(a) < 0 <= f(b)``),
        from ``x`` with ``f, f', f''`` there: ``(x_next, a, b, done)``.

        The bracket shrinks to ``x`` on the side of the sign of ``f``; the step ``x - 2 f f' /
        (2 f'^2 - f f'')`` (cubic convergence) is replaced by the bisection where it leaves the
        bracket. ``done`` when the step is below ``fine`` (``x`` returned: the next step is
        rounding noise) or the step or the bracket is below ``tol``."""
        if f < 0.0:
            a = x
        else:
            b = x
        den = 2.0 * df * df - f * ddf
        xn = x - 2.0 * f * df / den if den != 0.0 else 0.5 * (a + b)
        if abs(xn - x) <= fine:
            return x, a, b, True
        if not (a < xn < b) or not math.isfinite(xn):
            xn = 0.5 * (a + b)
        if abs(xn - x) <= tol or abs(b - a) <= tol:
            return (b if xn > b else xn), a, b, True
        return xn, a, b, False

    #: ``halley_step(x, f, df, ddf, a, b, fine, tol)`` -> ``(x_next, a, b, done)``: the root
    #: finders' safeguarded Halley step
    halley_step = _halley

    @jit
    def _root(kind, P, lo, hi, glo, ghi, plo, phi, d, K, Cc):
        """Root of ``g`` in ``[lo, hi]`` with ``glo < 0 <= ghi`` and ``g`` monotone there.

        Started from the root of the cubic Hermite interpolant (slopes ``plo, phi``), then
        safeguarded Halley steps on the exact ``g`` (cubic convergence) inside the bracket."""
        if ghi == 0.0:
            return hi
        h = hi - lo
        c1 = h * plo
        c2 = -3.0 * glo - 2.0 * h * plo + 3.0 * ghi - h * phi
        c3 = 2.0 * glo + h * plo - 2.0 * ghi + h * phi
        x = -glo / (ghi - glo)
        for _ in range(8):  # Newton on the interpolant (no transcendental calls)
            hv = glo + x * (c1 + x * (c2 + x * c3))
            hd = c1 + x * (2.0 * c2 + 3.0 * x * c3)
            if hd <= 0.0:
                break
            xn = x - hv / hd
            if not (0.0 < xn < 1.0):
                break
            x = xn
        x = lo + x * h
        if not (lo < x < hi):
            x = lo - glo * h / (ghi - glo)
        a = lo
        b = hi
        tol = 2e-15 * max(abs(lo), abs(hi)) + 1e-300
        fine = max(tol, 1e-13 * h)
        for _ in range(100):
            D, F = _derivs(P, x)
            f = _g(kind, D[0], D[1], D[2], F[0], d, K, Cc, True)
            df = _g(kind, D[1], D[2], D[3], F[1], d, K, Cc, False)
            ddf = _g(kind, D[2], D[3], D[4], F[2], d, K, Cc, False)
            if f == 0.0:
                return x
            x, a, b, done = _halley(x, f, df, ddf, a, b, fine, tol)
            if done:  # converged to round-off
                return x
        return b

    @jit
    def _start_free(kind, s, Da, Fa, Bp, B, d, K, Cc, h):
        """One-sided start on an event surface ``g(a) = 0``.

        The side ``g`` leaves to is the sign of its first derivative above rounding noise.
        Returns 1 when it leaves upward and ``s < 0`` (it came from below: an up-crossing at
        ``a`` itself), 0 when it provably stays on the side it leaves to over ``(a, a + h]``
        (Taylor polynomial against the ``M_4`` remainder), 2 when ``h`` is too long to tell."""
        k = 0
        gk = 0.0
        for n in range(1, 4):
            gn = _g(kind, Da[n], Da[n + 1], Da[n + 2], Fa[n], d, K, Cc, n == 0)
            if abs(gn) > _NOISE * _gbound(kind, Bp[n], Bp[n + 1], Bp[n + 2], Bp[8 + n], d, K, Cc):
                k = n
                gk = gn
                break
        if k == 0:
            # no derivative above noise: at rest (g identically zero) nothing happens
            return (
                0
                if _gbound(kind, B[4], B[5], B[6], B[12], d, K, Cc) == 0.0
                and _gbound(kind, B[1], B[2], B[3], B[9], d, K, Cc) == 0.0
                else 2
            )
        if gk > 0.0 and s < 0.0:
            return 1
        s = 1.0 if gk > 0.0 else -1.0
        fact = 1.0
        for n in range(2, k + 1):
            fact *= n
        lead = abs(gk) / fact
        rest = 0.0
        fj = fact
        for n in range(k + 1, 4):
            fj *= n
            gn = _g(kind, Da[n], Da[n + 1], Da[n + 2], Fa[n], d, K, Cc, n == 0)
            if gn * s < 0.0:
                rest += abs(gn) / fj * h ** (n - k)
        rest += _gbound(kind, B[4], B[5], B[6], B[12], d, K, Cc) / 24.0 * h ** (4 - k)
        return 0 if lead > rest else 2

    @jit_inline
    def _scan(P, kinds, nk, tau0, tend, d, K, Cc, surf, sneg, hcap, hmin, W, nonterm, t0):
        """First terminal event in ``(tau0, tend]`` of the phase ``P``: ``(tau, kind)``,
        ``(inf, -1)`` when none, ``(tau, -2)`` when the safeguard cap was reached, ``(tau, -3)``
        when the motion is not finite.

        ``surf`` is the bit mask of the kinds whose surface the state sits on at ``tau0``;
        those in ``sneg`` came from below, the others from above (an up-crossing just
        fired). The kinds in the mask ``nonterm`` (crests of ``u`` and of the Kelvin-Voigt
        force) are records, not events: their roots before the first terminal event update
        ``W[11] = (u_max, t_max, P_max)`` (``t0``: the phase origin) and the search goes on.
        ``W`` is scratch (derivatives and bounds)."""
        a = tau0
        Da, Fa = _derivs(P, a)
        Bp = _ZB
        have_bp = False
        h = min(hcap, tend - a)
        start = True
        it = 0
        while True:
            it += 1
            if it > _SCAN_CAP:
                return a, -2
            if h <= 0.0:
                return math.inf, -1
            b = a + h
            if b >= tend:
                b = tend
            hh = b - a
            Db, Fb = _derivs(P, b)
            B = _ubounds(P, a, b)
            small = hh <= hmin
            unsure = False
            best = math.inf
            bk = -1
            nnt = 0
            for q in range(nk):
                kq = kinds[q]
                if (nonterm >> kq) & 1:
                    # a record (crest of u, kind 2, or of the Kelvin-Voigt force, kind 6) whose
                    # possible rise over [a, b] is below _REC of its value is resolved: its
                    # larger end is recorded. (Else a settled transient crawls: once the
                    # proven bounds of u', u'' fall below the rounding of the computed
                    # u'' = f - 2 sig u' - wn^2 u, no interval can be proven root-free.)
                    if kq == 2:
                        ra = Da[0]
                        rb = Db[0]
                        rise = B[1] * hh
                    else:
                        ra = K * (Da[0] - d) + Cc * Da[1]
                        rb = K * (Db[0] - d) + Cc * Db[1]
                        rise = (K * B[1] + Cc * B[2]) * hh
                    if rise <= _REC * max(abs(ra), abs(rb)):
                        W[9, nnt] = a if ra > rb else b
                        W[10, nnt] = kq
                        nnt += 1
                        continue
                ga = _g(kq, Da[0], Da[1], Da[2], Fa[0], d, K, Cc, True)
                on_s = (surf >> kq) & 1
                if start and (on_s or ga == 0.0):
                    sq = 1.0 if on_s and not ((sneg >> kq) & 1) else -1.0
                    if not have_bp:  # bounds at the point: the noise level of g's derivatives
                        Bp = _ubounds(P, a, a)
                        have_bp = True
                    r = _start_free(kq, sq, Da, Fa, Bp, B, d, K, Cc, hh)
                    if r == 1:
                        return a, kq
                    if r == 2:
                        if small:
                            continue  # rounding-level: leaves as the physics says
                        unsure = True
                        break
                    continue
                gb = _g(kq, Db[0], Db[1], Db[2], Fb[0], d, K, Cc, True)
                pa = _g(kq, Da[1], Da[2], Da[3], Fa[1], d, K, Cc, False)
                pb = _g(kq, Db[1], Db[2], Db[3], Fb[1], d, K, Cc, False)
                E4 = _gbound(kq, B[4], B[5], B[6], B[12], d, K, Cc) * hh**4 / 384.0
                if not (
                    math.isfinite(ga)
                    and math.isfinite(gb)
                    and math.isfinite(E4)
                    and math.isfinite(pa)
                    and math.isfinite(pb)
                ):
                    return a, -3  # the motion overflowed: no verdict can be trusted
                if E4 == 0.0 and ga == 0.0 and gb == 0.0 and pa == 0.0 and pb == 0.0:
                    continue  # identically zero (at rest): no crossing
                hmx, xm = _cubic_max(ga, pa, gb, pb, hh)
                if hmx + E4 < 0.0:
                    continue  # ruled out: negative throughout
                hmn, _ = _cubic_max(-ga, -pa, -gb, -pb, hh)
                if -hmn - E4 > 0.0:
                    continue  # positive throughout: no up-crossing
                # is g monotone on [a, b]?
                qa = _g(kq, Da[2], Da[3], Da[4], Fa[2], d, K, Cc, False)
                qb = _g(kq, Db[2], Db[3], Db[4], Fb[2], d, K, Cc, False)
                E5 = _gbound(kq, B[5], B[6], B[7], B[13], d, K, Cc) * hh**4 / 384.0
                pmx, _ = _cubic_max(pa, qa, pb, qb, hh)
                pmn, _ = _cubic_max(-pa, -qa, -pb, -qb, hh)
                if ga < 0.0 and gb >= 0.0 and -pmn - E5 > 0.0:
                    r = _root(kq, P, a, b, ga, gb, pa, pb, d, K, Cc)  # the one up-crossing
                elif gb < 0.0 and pmx + E5 < 0.0:
                    continue  # decreasing throughout, ends below: no up-crossing
                elif small:
                    # unresolved at the floor: tangent within rounding
                    if ga < 0.0 and gb >= 0.0:
                        r = _root(kq, P, a, b, ga, gb, pa, pb, d, K, Cc)
                    elif hmx >= 0.0 and ga < 0.0:
                        r = a + xm * hh
                    else:
                        continue
                else:
                    unsure = True
                    break
                if (nonterm >> kq) & 1:  # a record: kept, the search goes on
                    W[9, nnt] = r
                    W[10, nnt] = kq
                    nnt += 1
                elif r < best:
                    best = r
                    bk = kq
            if unsure:
                h = 0.5 * hh
                continue
            for j in range(nnt):  # the records before the first terminal event
                if W[9, j] <= best:
                    uu, vv = _eval(P, W[9, j])
                    if W[10, j] == 2.0:
                        if uu > W[11, 0]:
                            W[11, 0] = uu
                            W[11, 1] = t0 + W[9, j]
                    else:
                        W[11, 2] = max(W[11, 2], K * (uu - d) + Cc * vv)
            if bk >= 0:
                return best, bk
            if b >= tend:
                return math.inf, -1
            # advance
            Da = Db
            Fa = Fb
            a = b
            start = False
            h = min(2.0 * hh, hcap)

    # ------------------------------------------------------------------ nonlinear contact
    @jit_inline
    def _log2c(x):
        """``log2 x`` for a normal ``x > 0``, coarse: the binary exponent plus a cubic in the
        mantissa's fraction ``f`` (exact at ``f = 0`` and 1, continuous and increasing, within
        9e-4; Horner's scheme in fused multiply-adds). For the step controller, whose factor
        ``err^-a`` it makes within ``a 6e-4`` relative: no ``log`` call on the chain from one
        step to the next."""
        b = np.float64(x).view(np.int64)
        f = np.int64((b & 0x000FFFFFFFFFFFFF) | 0x3FF0000000000000).view(np.float64) - 1.0
        return _fma(f, _fma(f, _fma(f, _L2C, _L2B), _L2A), float((b >> 52) - 1023))

    @jit_inline
    def _exp2c(y):
        """``2^y`` for ``|y| < 1000``, coarse: the power of two of ``floor y`` times a cubic in
        the fraction (exact at 0 and 1, continuous and increasing, within 1.1e-4 relative);
        for the step controller (see :func:`_log2c`)."""
        n = math.floor(y)
        f = y - n
        s = np.int64((int(n) + 1023) << 52).view(np.float64)
        return s * _fma(f, _fma(f, _fma(f, _E2C, _E2B), _E2A), 1.0)

    @jit
    def _lawf(code, q, pen, dv, vm, raw):
        """The law's force [N]: its unclamped branch (``raw``, see
        :func:`gswitch.contact.law_force_raw`) or the force itself (clamped at zero)."""
        if raw:
            return law_force_raw(code, q, pen, dv, vm)
        return law_force(code, q, pen, dv, vm)

    @jit_inline
    def _lawn(code, q, pen, x, dv, vm, raw, ref, cs, KS, exact):
        """:func:`_lawf` with the law's power about the reference ``ref`` of the step's start
        (:func:`gswitch.contact.law_force_raw_near`; ``x`` the relative change of the
        penetration from there, ``cs`` the law's series, its anchors' table in ``KS[_TAB:]``;
        not ``exact``: NaN outside the series' and the table's reach)."""
        f = law_force_raw_near(code, q, pen, x, dv, vm, ref, cs, KS, _TAB, exact)
        if raw or f > 0.0:
            return f
        return 0.0

    @jit
    def _lawp(code, q, pen, dv, vm, raw, pe):
        """:func:`_lawf` with the law's power ``pe`` given
        (:func:`gswitch.contact.law_force_raw_pe`)."""
        f = law_force_raw_pe(code, q, pen, dv, vm, pe)
        if raw or f > 0.0:
            return f
        return 0.0

    @jit
    def _nlacc(P, code, q, m, d, vm, tau, u, v, raw):
        """Acceleration in contact: the phase's linear part minus the law's force over m."""
        w = P[6]
        f = P[2] + P[3] * tau + P[4] * math.sin(w * tau) + P[5] * math.cos(w * tau)
        return f - 2.0 * P[0] * v - P[1] * u - _lawf(code, q, u - d, v, vm, raw) / m

    @jit
    def _nlaccp(P, code, q, m, d, vm, tau, u, v, raw, pe):
        """:func:`_nlacc` at ``u > d`` with the law's power ``pe`` of ``u - d`` given (the same
        numbers where ``pe`` is :func:`gswitch.contact.law_power`'s)."""
        w = P[6]
        f = P[2] + P[3] * tau + P[4] * math.sin(w * tau) + P[5] * math.cos(w * tau)
        return f - 2.0 * P[0] * v - P[1] * u - _lawp(code, q, u - d, v, vm, raw, pe) / m

    @jit
    def _sincos_small(x):
        """``sin x, cos x``: Taylor to x^9 / x^10 below |x| = 0.05 (error < 3e-20), else math.
        Horner in ``x^2`` with the reciprocal factorials (no division: the stages call it)."""
        if abs(x) < 0.05:
            x2 = x * x
            s = _fma(x2, 1.0 / 362880.0, -1.0 / 5040.0)
            s = _fma(x2, s, 1.0 / 120.0)
            s = _fma(x2, s, -1.0 / 6.0)
            s = _fma(x2, s, 1.0)
            c = _fma(x2, -1.0 / 3628800.0, 1.0 / 40320.0)
            c = _fma(x2, c, -1.0 / 720.0)
            c = _fma(x2, c, 1.0 / 24.0)
            c = _fma(x2, c, -0.5)
            return x * s, _fma(x2, c, 1.0)
        return math.sin(x), math.cos(x)

    #: ``sincos_small(x)`` -> ``(sin x, cos x)``, the series below ``|x| = 0.05``: the forcing's
    #: rotation across a step's stages (the extended kernel's too)
    sincos_small = _sincos_small

    # Dormand-Prince 8(5,3) (Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed., II.10), the
    # coefficients of scipy's DOP853 (one home for the table)
    from scipy.integrate._ivp import dop853_coefficients as _d8

    _A8 = np.ascontiguousarray(_d8.A[:12, :12])
    _B8 = np.ascontiguousarray(_d8.B)
    _C8 = np.ascontiguousarray(_d8.C[:12])
    _E38 = np.ascontiguousarray(_d8.E3[:12])
    _E58 = np.ascontiguousarray(_d8.E5[:12])
    _A28 = np.ascontiguousarray(_A8 @ _A8)  # the Nystrom form's weights of the stages

    @jit_inline
    def _stage8(P, code, q, im, d, vm, tau, c, h, al, be, u, du, x, vv, raw, ref, cs, KS, exact):
        """One stage at ``tau + c h`` from its displacement ``du`` from ``u`` and its velocity
        ``vv`` (the caller's): its acceleration (:func:`_nlacc`, the forcing's sinusoid ``S sin
        w t + C cos w t`` as ``al cos w c h + be sin w c h``, ``al, be`` its value and
        derivative over ``w`` at ``tau``, the caller's, the phase by rotation; not taken where
        both are zero, after a half-sine; ``im = 1 / m``: a product, not a division, on the
        stages' dependency chain) and the law's force there (its power about the start's
        reference ``ref``: the penetration ``u - d + du``, exact from ``u - d``, its relative
        change ``x = du / (u - d)``, the caller's; the force ``f0 + c1 vv`` from the law's
        parts, :func:`gswitch.contact.law_parts_near`, in one fused multiply-add: the rate
        is the last input known)."""
        us = u + du
        f0, c1 = law_parts_near(code, q, (u - d) + du, x, vm, ref, cs, KS, _TAB, exact)
        fl = _fma(c1, vv, f0)
        if not (raw or fl > 0.0):
            fl = 0.0
        f = _fma(P[3], _fma(c, h, tau), P[2])
        if al != 0.0 or be != 0.0:
            sx, cx = _sincos_small(P[6] * c * h)
            f = _fma(al, cx, _fma(be, sx, f))
        f = _fma(-2.0 * P[0], vv, f)
        return vv, _fma(-fl, im, _fma(-P[1], us, f)), fl

    @jit_inline
    def _dop853_body(P, code, q, m, d, vm, tau, u, v, a0, h, KS, raw, cs, ref, pex, exact):
        """One Dormand-Prince 8(5,3) step of ``u'' = _nlacc`` from ``(u, v)`` (``a0 = u''``):
        the 8th-order state, the square of each component's error estimate (the 5th-order
        estimate corrected by the 3rd-order one, ``h e5 |e5| / hypot(e5, e3 / 10)``, as in
        DOP853; squared: no square root), the acceleration and the contact force at the end
        (FSAL) and an extreme force of the
        stages: the least on the unclamped branch ``raw`` (below zero: a kink may lie), the
        largest on the clamped one (above zero: the force rises inside). ``KS``: the
        stages, kept for :func:`_dense`. The stages' law power is its series ``cs``
        (:func:`gswitch.contact.law_series`) about the start's reference ``ref``
        (:func:`gswitch.contact.power_ref` of ``u - d``), outside its radius the anchors' table
        (:func:`gswitch.contact.power_far`), outside its reach the exact power (``exact``) or
        NaN (then the state and the errors are NaN: see :func:`_dop853s`); the end's power is
        exact if ``pex``, else by the same series or table about the start (exact outside
        their reach), and the end's reference is returned last (the next step's)."""
        w = P[6]
        al, be = _forcing_rot(P, tau)
        im = 1.0 / m
        hv = h * v
        hh = h * h
        hvr = hv * ref[0]
        hhr = hh * ref[0]
        KS[0] = v
        KS[16] = a0
        fmin = math.inf
        fmax = 0.0
        # the last two stages' accelerations carried in registers (the stages' chain runs
        # through them: no store and load of KS on it)
        k1 = a0
        k2 = 0.0
        for st in range(1, 12):
            # the stage's displacement from u in Nystrom form, c h v + h^2 sum (A A)_j k_j (the
            # same as h sum A_j v_j in exact arithmetic): it depends on the stages before the
            # last one only, so the law's power overlaps the last stage (no test of the zeros:
            # 0 * k adds exactly nothing)
            s2 = 0.0
            sv = 0.0
            for j in range(st - 2):
                s2 = _fma(_A28[st, j], KS[16 + j], s2)
                sv = _fma(_A8[st, j], KS[16 + j], sv)
            if st >= 2:
                s2 = _fma(_A28[st, st - 2], k2, s2)
                sv = _fma(_A8[st, st - 2], k2, sv)
            # the stage's velocity v + h sum A_j k_j, the last stage's term last (one fused
            # multiply-add after it, on the stages' chain)
            vv = _fma(h * _A8[st, st - 1], k1, _fma(h, sv, v))
            du = _fma(_C8[st], hv, hh * s2)
            # its relative change from the start's penetration, from s2 directly (the power
            # waits for one multiply-add after the stage before last, not three)
            x = _fma(hhr, s2, _C8[st] * hvr)
            ku, kv, fl = _stage8(
                P,
                code,
                q,
                im,
                d,
                vm,
                tau,
                _C8[st],
                h,
                al,
                be,
                u,
                du,
                x,
                vv,
                raw,
                ref,
                cs,
                KS,
                exact,
            )
            KS[st] = ku
            KS[16 + st] = kv
            k2 = k1
            k1 = kv
            fmin = min(fmin, fl)
            fmax = max(fmax, fl)
        bu = 0.0
        bv = 0.0
        e5u = 0.0
        e5v = 0.0
        e3u = 0.0
        e3v = 0.0
        for j in range(12):
            bu = _fma(_B8[j], KS[j], bu)
            bv = _fma(_B8[j], KS[16 + j], bv)
            e5u = _fma(_E58[j], KS[j], e5u)
            e5v = _fma(_E58[j], KS[16 + j], e5v)
            e3u = _fma(_E38[j], KS[j], e3u)
            e3v = _fma(_E38[j], KS[16 + j], e3v)
        un = _fma(h, bu, u)
        vn = _fma(h, bv, v)
        pn = un - d
        # the end's power (the next step's reference): exact if asked (``pex``), else by the
        # series or the anchors about the start (``un - u`` exact), exact outside their reach
        pe = math.nan
        if not pex:
            pe = law_power_near(code, q, pn, (un - u) * ref[0], ref, cs, KS, _TAB, False)
        if not pe == pe:
            pe = law_power(code, q, pn)
        fend = _lawp(code, q, pn, vn, vm, raw, pe)
        f = _fma(P[3], tau + h, P[2])
        if al != 0.0 or be != 0.0:
            sx, cx = _sincos_small(w * h)
            f = _fma(al, cx, _fma(be, sx, f))
        acc1 = _fma(-fend, im, _fma(-P[1], un, _fma(-2.0 * P[0], vn, f)))
        # the errors' squares (h e5^2)^2 / (e5^2 + e3^2 / 100): no square root and one division
        # on the chain from the last stage to the next step's size
        du = _fma(0.01 * e3u, e3u, e5u * e5u)
        dv = _fma(0.01 * e3v, e3v, e5v * e5v)
        nu = h * (e5u * e5u)
        nv = h * (e5v * e5v)
        eu2 = nu * nu / du if du > 0.0 else 0.0
        ev2 = nv * nv / dv if dv > 0.0 else 0.0
        refn = power_ref_at(pn if pn > 0.0 else math.nan, pe, cs)
        return un, vn, eu2, ev2, acc1, fend, (fmin if raw else fmax), refn

    @jit
    def _dop853(P, code, q, m, d, vm, tau, u, v, a0, h, KS, raw, cs, ref, pex):
        """One DOP853 step (:func:`_dop853_body`), the stages' power by the series about the
        start where it converges, else exact."""
        return _dop853_body(P, code, q, m, d, vm, tau, u, v, a0, h, KS, raw, cs, ref, pex, True)

    @jit
    def _dop853s(P, code, q, m, d, vm, tau, u, v, a0, h, KS, raw, cs, ref, pex):
        """:func:`_dop853` with the stages' power by the series only (no ``log, exp`` in the
        stages' code, nor their calls' register saves): NaN state where a stage lies outside
        its radius (the step is then taken by :func:`_dop853`)."""
        return _dop853_body(P, code, q, m, d, vm, tau, u, v, a0, h, KS, raw, cs, ref, pex, False)

    @jit_inline
    def _step8(P, code, q, m, d, vm, tau, u, v, a0, h, KS, raw, cs, ref, pex):
        """One DOP853 step: by :func:`_dop853s` (the series and the anchors' table alone)
        where the start has a reference (``u > d``), else, or if a stage lay outside their
        reach (a ratio to the start's penetration below 2^-8 or above 2^8), by
        :func:`_dop853`."""
        if ref[0] == ref[0]:
            r = _dop853s(P, code, q, m, d, vm, tau, u, v, a0, h, KS, raw, cs, ref, pex)
            if not math.isnan(r[1]):
                return r
        return _dop853(P, code, q, m, d, vm, tau, u, v, a0, h, KS, raw, cs, ref, pex)

    _A8X = np.ascontiguousarray(_d8.A[13:16, :16])
    _C8X = np.ascontiguousarray(_d8.C[13:16])
    _D8 = np.ascontiguousarray(_d8.D)

    @jit
    def _dense(P, code, q, m, d, vm, tau, u, v, h, un, vn, a1, KS, S, r, raw, cs, ref):
        """DOP853's 7th-order continuous extension of the step just taken from ``(tau, u, v)``
        (its 12 stages in ``KS``; 3 more evaluations, on the same branch ``raw`` of the
        law) into row ``r`` of ``S``: columns 0-6 (u) and 7-13 (v) the coefficients of
        :func:`_dval`, 18 set to 1. ``cs, ref``: as for :func:`_dop853`."""
        KS[12] = vn
        KS[28] = a1
        al, be = _forcing_rot(P, tau)
        im = 1.0 / m
        for st in range(13, 16):
            su = 0.0
            sv = 0.0
            for j in range(st):
                a = _A8X[st - 13, j]
                if a != 0.0:
                    su = _fma(a, KS[j], su)
                    sv = _fma(a, KS[16 + j], sv)
            ku, kv, _ = _stage8(
                P,
                code,
                q,
                im,
                d,
                vm,
                tau,
                _C8X[st - 13],
                h,
                al,
                be,
                u,
                h * su,
                h * su * ref[0],
                _fma(h, sv, v),
                raw,
                ref,
                cs,
                KS,
                True,
            )
            KS[st] = ku
            KS[16 + st] = kv
        du = un - u
        dv = vn - v
        S[r, 0] = du
        S[r, 1] = h * KS[0] - du
        S[r, 2] = 2.0 * du - h * (KS[12] + KS[0])
        S[r, 7] = dv
        S[r, 8] = h * KS[16] - dv
        S[r, 9] = 2.0 * dv - h * (KS[28] + KS[16])
        for k in range(4):
            fu = 0.0
            fv = 0.0
            for j in range(16):
                fu = _fma(_D8[k, j], KS[j], fu)
                fv = _fma(_D8[k, j], KS[16 + j], fv)
            S[r, 3 + k] = h * fu
            S[r, 10 + k] = h * fv
        S[r, 18] = 1.0

    @jit_inline
    def _sref(S, r, d, cs):
        """The law power's reference of the step stored in row ``r`` of ``S`` (its start's
        penetration and, in column 21, its power: :func:`gswitch.contact.power_ref`)."""
        pen0 = S[r, 14] - d
        if pen0 > 0.0:
            return power_ref_at(pen0, S[r, 21], cs)
        return power_ref_at(math.nan, 0.0, cs)

    @jit
    def _redense(P, code, q, m, d, vm, S, r, KS, cs):
        """The continuous extension of the step stored in row ``r`` of ``S`` (start ``u0, v0,
        a0`` in columns 14, 15, 19, length 16, time 17, the law's branch in 20: 1 unclamped,
        its reference's power in 21 and whether its end's power was exact in 22), taken again
        when its stages are gone (the same numbers)."""
        if S[r, 16] <= 0.0 or S[r, 18] > 0.5:
            return
        tau = S[r, 17]
        u = S[r, 14]
        v = S[r, 15]
        h = S[r, 16]
        raw = S[r, 20] > 0.5
        ref = _sref(S, r, d, cs)
        un, vn, _, _, a1, _, _, _ = _dop853(
            P, code, q, m, d, vm, tau, u, v, S[r, 19], h, KS, raw, cs, ref, S[r, 22] > 0.5
        )
        _dense(P, code, q, m, d, vm, tau, u, v, h, un, vn, a1, KS, S, r, raw, cs, ref)

    @jit
    def _dval(S, r, x):
        """Displacement and velocity at the fraction ``x`` of the step in row ``r`` of ``S``
        (DOP853's dense output, order 7: ``y0 + x (F0 + (1 - x) (F1 + x (F2 + ...))))``)."""
        y = 1.0 - x
        fu = _fma(x, S[r, 6], S[r, 5])
        fv = _fma(x, S[r, 13], S[r, 12])
        fu = _fma(y, fu, S[r, 4])
        fv = _fma(y, fv, S[r, 11])
        fu = _fma(x, fu, S[r, 3])
        fv = _fma(x, fv, S[r, 10])
        fu = _fma(y, fu, S[r, 2])
        fv = _fma(y, fv, S[r, 9])
        fu = _fma(x, fu, S[r, 1])
        fv = _fma(x, fv, S[r, 8])
        fu = _fma(y, fu, S[r, 0])
        fv = _fma(y, fv, S[r, 7])
        return _fma(x, fu, S[r, 14]), _fma(x, fv, S[r, 15])

    @jit
    def _dvald(S, r, iv, x):
        """Component ``iv`` (0 the displacement, 1 the velocity) of the dense output of row
        ``r`` of ``S`` at the fraction ``x`` (the same numbers as :func:`_dval`) and its exact
        derivative in ``x`` (the polynomial's, by the product rule through the nested form)."""
        o = 7 * iv
        y = 1.0 - x
        f = _fma(x, S[r, o + 6], S[r, o + 5])
        df = S[r, o + 6]
        df = _fma(y, df, -f)
        f = _fma(y, f, S[r, o + 4])
        df = _fma(x, df, f)
        f = _fma(x, f, S[r, o + 3])
        df = _fma(y, df, -f)
        f = _fma(y, f, S[r, o + 2])
        df = _fma(x, df, f)
        f = _fma(x, f, S[r, o + 1])
        df = _fma(y, df, -f)
        f = _fma(y, f, S[r, o])
        df = _fma(x, df, f)
        return _fma(x, f, S[r, 14 + iv]), df

    @jit
    def _dzero(S, r, iv, y0, hi, pos):
        """Fraction in ``(0, hi]`` where the dense output of row ``r`` (component ``iv``: 0 the
        displacement, 1 the velocity) crosses ``y0``: above ``y0`` after 0 if ``pos`` (else
        below; at 0 it may be on ``y0``, a contact's first step), on the other side or at
        ``y0`` at ``hi``. Newton's method on the polynomial (its exact derivative,
        :func:`_dvald`) from the secant through the ends, kept inside the bracket (a step
        leaving it is a bisection; bisections only after 12 iterations), until a step is
        below 1e-14 of the step (converging quadratically: the root then within rounding) or
        the bracket below 3e-14."""
        lo = 0.0
        ga = S[r, 14 + iv] - y0  # the dense output at 0 is the step's start
        gb = _dvald(S, r, iv, hi)[0] - y0
        if gb == 0.0:
            return hi
        x = (lo * gb - hi * ga) / (gb - ga)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        for it in range(100):
            g, dg = _dvald(S, r, iv, x)
            g -= y0
            if g == 0.0:
                return x
            if (g > 0.0) == pos:
                lo = x
            else:
                hi = x
            if hi - lo <= 3e-14:
                break
            xn = x - g / dg if dg != 0.0 else math.nan
            if it >= 12 or not lo < xn < hi:
                xn = 0.5 * (lo + hi)
            if abs(xn - x) <= 1e-14:
                return xn
            x = xn
        return 0.5 * (lo + hi)

    @jit
    def _crest5(du, pa, qa, pb, qb):
        """Fraction in ``(0, 1]`` of the crest of the quintic Hermite interpolant of a step's
        displacement: ``du`` its change over the step, ``pa, qa`` and ``pb, qb`` its first and
        second derivatives (per unit of the fraction) at the start and the end, ``pa > 0 >=
        pb``. Newton on the quartic derivative from the secant of the slopes, kept in the
        bracket (bisection where a step leaves it), to 1e-12. A first guess only: the caller
        refines it on the integrated state."""
        if pb == 0.0:
            return 1.0
        dd = du - pa - 0.5 * qa
        ee = pb - pa - qa
        ff = qb - qa
        c3 = 10.0 * dd - 4.0 * ee + 0.5 * ff
        c4 = -15.0 * dd + 7.0 * ee - ff
        c5 = 6.0 * dd - 3.0 * ee + 0.5 * ff
        lo = 0.0
        hi = 1.0
        x = pa / (pa - pb)
        for _ in range(40):
            g = pa + x * (qa + x * (3.0 * c3 + x * (4.0 * c4 + x * 5.0 * c5)))
            if g > 0.0:
                lo = x
            else:
                hi = x
            dg = qa + x * (6.0 * c3 + x * (12.0 * c4 + x * 20.0 * c5))
            xn = x - g / dg if dg != 0.0 else math.nan
            if not lo < xn < hi:
                xn = 0.5 * (lo + hi)
            if abs(xn - x) <= 1e-12 or hi - lo <= 1e-12:
                return min(max(xn, 1e-300), 1.0)
            x = xn
        return 0.5 * (lo + hi)

    @jit
    def _fzero8(S, r, code, q, d, vm, xhi, cs, KS):
        """Fraction of the step in row ``r`` of ``S`` where the unclamped force of its dense
        output first falls below zero in ``(0, xhi]``: the first of ``_KSUB`` (16) equal
        sub-intervals that ends below zero, then regula falsi (Anderson-Bjorck) to 1e-13 of the
        step; -1 if no sample is below zero. The law's power by its series ``cs`` about the
        step's start (exact outside its radius)."""
        u0 = S[r, 14]
        ref = _sref(S, r, d, cs)
        lo = 0.0
        hi = -1.0
        u, v = _dval(S, r, 0.0)
        glo = law_force_raw_near(code, q, u - d, (u - u0) * ref[0], v, vm, ref, cs, KS, _TAB, True)
        ghi = 0.0
        for j in range(1, _KSUB + 1):
            x = xhi * j / _KSUB
            u, v = _dval(S, r, x)
            g = law_force_raw_near(
                code, q, u - d, (u - u0) * ref[0], v, vm, ref, cs, KS, _TAB, True
            )
            if g < 0.0:
                hi = x
                ghi = g
                break
            lo = x
            glo = g
        if hi < 0.0:
            return -1.0
        side = 0
        for _ in range(60):
            if hi - lo <= 1e-13:
                break
            x = (lo * ghi - hi * glo) / (ghi - glo) if glo > 0.0 else lo
            if not lo < x < hi:
                x = 0.5 * (lo + hi)
            u, v = _dval(S, r, x)
            g = law_force_raw_near(
                code, q, u - d, (u - u0) * ref[0], v, vm, ref, cs, KS, _TAB, True
            )
            if g < 0.0:
                if side < 0:
                    # Anderson-Bjorck: the retained end's value scaled by 1 - g / g_replaced
                    mm = 1.0 - g / ghi
                    glo *= mm if mm > 0.0 else 0.5
                hi = x
                ghi = g
                side = -1
            else:
                if side > 0:
                    mm = 1.0 - g / glo if glo > 0.0 else 0.5
                    ghi *= mm if mm > 0.0 else 0.5
                lo = x
                glo = g
                side = 1
            if g == 0.0:
                return x
        return 0.5 * (lo + hi)

    @jit
    def _fmax(S, r, code, q, d, vm, cs, KS):
        """Maximum of the force on the dense output of the step stored in row ``r`` of ``S``
        (see :func:`_dense`): Brent's method (parabolic steps, golden section where they do
        not shrink the bracket; Brent 1973, ch. 5), located to ~1e-6 of the step (a
        stationary maximum's value then errs by ~1e-13 of itself at most, below the
        integrated state's own error it is valued on; a tolerance of 2.5e-8 took 5 more
        evaluations in rounding noise: the force is flat there); returns the force, the row
        (-1 if the row is empty) and the step fraction of the maximum. The law's power by its
        series ``cs`` about the step's start (exact outside its radius)."""
        if S[r, 16] <= 0.0:
            return 0.0, -1, 0.0
        u0 = S[r, 14]
        ref = _sref(S, r, d, cs)
        cg = 0.5 * (3.0 - math.sqrt(5.0))
        tol = 1e-6
        a = 0.0
        b = 1.0
        x = cg
        w_ = x
        v_ = x
        u, v = _dval(S, r, x)
        fx = -max(
            law_force_raw_near(code, q, u - d, (u - u0) * ref[0], v, vm, ref, cs, KS, _TAB, True),
            0.0,
        )
        fw = fx
        fv = fx
        e = 0.0
        dd = 0.0
        for _ in range(80):
            xm = 0.5 * (a + b)
            if abs(x - xm) <= 2.0 * tol - 0.5 * (b - a):
                break
            para = False
            if abs(e) > tol:
                rr = (x - w_) * (fx - fv)
                qq = (x - v_) * (fx - fw)
                pp = (x - v_) * qq - (x - w_) * rr
                qq = 2.0 * (qq - rr)
                if qq > 0.0:
                    pp = -pp
                qq = abs(qq)
                if abs(pp) < abs(0.5 * qq * e) and qq * (a - x) < pp < qq * (b - x):
                    e = dd
                    dd = pp / qq
                    para = True
                    if (x + dd) - a < 2.0 * tol or b - (x + dd) < 2.0 * tol:
                        dd = tol if xm >= x else -tol
            if not para:
                e = (a - x) if x >= xm else (b - x)
                dd = cg * e
            xu = x + (dd if abs(dd) >= tol else (tol if dd > 0.0 else -tol))
            u, v = _dval(S, r, xu)
            fu = -max(
                law_force_raw_near(
                    code, q, u - d, (u - u0) * ref[0], v, vm, ref, cs, KS, _TAB, True
                ),
                0.0,
            )
            if fu <= fx:
                if xu >= x:
                    a = x
                else:
                    b = x
                v_ = w_
                fv = fw
                w_ = x
                fw = fx
                x = xu
                fx = fu
            else:
                if xu < x:
                    a = xu
                else:
                    b = xu
                if fu <= fw or w_ == x:
                    v_ = w_
                    fv = fw
                    w_ = xu
                    fw = fu
                elif fu <= fv or v_ == x or v_ == w_:
                    v_ = xu
                    fv = fu
        if -fx > 0.0:
            return -fx, r, x
        return 0.0, -1, 0.0

    _FS_LO = -35.0 * math.log(10.0)  # the first step's bracket in log(pen / d)
    _FS_HI = math.log(10.0)

    @jit
    def _first_ends(code, q, d, vm):
        """The law's force work ``P(pen) pen`` [J] at zero rate at the two fixed starting
        points of :func:`_first_step`'s secant, ``pen = 10 d`` and ``d e^-5``. At zero rate
        no law of :mod:`gswitch.contact` depends on ``v-`` (the Hertz hysteresis law's damping
        factor is ``1 + alpha 0 / v- = 1`` exactly), so a case keeps them for all its
        contacts, and a batch while ``d`` and the law are the same."""
        pa = d * math.exp(_FS_HI)
        pb = d * math.exp(-5.0)
        return law_force(code, q, pa, 0.0, vm) * pa, law_force(code, q, pb, 0.0, vm) * pb

    @jit
    def _first_step(code, q, m, d, vm, vv0, Tn, fwa, fwb):
        """First contact step [s]: 1/50 of the time ``pen / vv0`` to the penetration ``pen``
        where the law's force work ``P(pen) pen`` equals ``m vv0^2`` (at zero rate), ``pen``
        to 0.1 % in ``[1e-35 d, 10 d]``. Secant in ``log pen`` on ``log(P pen / (m vv0^2))``
        (exact in one step for a power law ``P = K pen^e``, the laws integrated here), kept
        inside the bracket; bisection if it does not converge in 6. ``fwa, fwb``: the force
        work at the secant's two starting points (:func:`_first_ends`)."""
        lo = _FS_LO
        hi = _FS_HI
        w0 = m * vv0 * vv0
        ya = hi
        yb = -5.0
        ga = math.nan
        gb = math.nan
        y = math.nan
        for it in range(8):
            yy = ya if it == 0 else yb
            if it >= 2:  # the secant through the last two, inside the bracket
                if not (gb != ga and math.isfinite(ga) and math.isfinite(gb)):
                    break
                yy = yb - gb * (yb - ya) / (gb - ga)
                if not lo < yy < hi:
                    break
                if code == 2 or code == 3:
                    # a power law at zero rate (Impact, the Hertz hysteresis law): the log of
                    # its force work is linear in log pen, the secant's root is the root (its
                    # check, ~1e-13, not evaluated: the same step)
                    y = yy
                    break
                ya = yb
                ga = gb
                yb = yy
            if it == 0:
                fw = fwa
            elif it == 1:
                fw = fwb
            else:
                pen = d * math.exp(yy)
                fw = law_force(code, q, pen, 0.0, vm) * pen
            gy = math.log(fw / w0) if fw > 0.0 else -math.inf
            if it == 0:
                ga = gy
            else:
                gb = gy
            if it >= 2 and abs(gy) < 1e-3:
                y = yy
                break
        if math.isnan(y):
            for _ in range(16):  # bisection to 0.1 % of the length
                mid = 0.5 * (lo + hi)
                pen = d * math.exp(mid)
                if law_force(code, q, pen, 0.0, vm) * pen > w0:
                    hi = mid
                else:
                    lo = mid
            y = hi
        return max(d * math.exp(y) / vv0 / 50.0, 1e-15 * Tn)

    @jit
    def _pushed(P):
        """Whether the net load at the phase start pushes the mass off its stop: the first
        non-zero of (f, f', f'') is positive."""
        w = P[6]
        f = P[2] + P[5]
        fd = P[3] + w * P[4]
        fdd = -w * w * P[5]
        if f != 0.0:
            return f > 0.0
        if fd != 0.0:
            return fd > 0.0
        return fdd > 0.0

    @jit
    def _case(
        W,
        kinds,
        SS,
        SK,
        idx,
        ms,
        ks,
        cs,
        ds,
        F0s,
        gs,
        stops,
        edges,
        c0,
        c1,
        s,
        cc,
        w,
        horizon,
        early,
        code,
        linear,
        Q,
        rtol,
        max_steps,
        u0s,
        v0s,
        t_eval,
        o_f,
        o_i,
        c_on,
        c_off,
        h_u,
        h_v,
        h_p,
        max_events,
        settle,
    ):
        """The cases ``idx`` of the batch (the arguments of :func:`_batch`, its scratch ``W,
        kinds, SS, SK`` first); case ``idx[row]`` is written to output row ``row``. One call runs
        them all: every array argument of a compiled call is reference-counted at the call
        (atomic increments), and the batch has some thirty of them. Returns the batch's
        overflow store: the intervals beyond a row's slots, ``(row, on, off)``."""
        # the scratch as views that are not reference-counted (:func:`unowned`; the caller,
        # :func:`_batch`, keeps the arrays): the step loop hands them to its helpers at every
        # step, and each count of an owned array is an atomic operation
        W = _unowned(W)
        kinds = _unowned(kinds)
        SS = _unowned(SS)
        SK = _unowned(SK)
        nonlinear = code > 0 and not linear
        SK[_TAB] = math.nan  # no anchors' table yet
        ov = np.full((OVERFLOW, 3), np.nan)
        nov = 0
        e_ser = math.nan  # the exponent of the law's series pser
        # the first contact step's secant ends (_first_ends) and the gap and law they are for
        fs_d = math.nan
        fs_q = (math.nan, math.nan, math.nan, math.nan)
        fs_a = math.nan
        fs_b = math.nan
        pser = law_series(code, (0.0, 1.0, 0.0, 1.0))
        # the law's powers at the step cap's penetration 1e-300 (a contact's first step), and
        # the exponent they are for
        e_tiny = math.nan
        pe_t0 = 0.0
        pe_t1 = 0.0
        for row in range(idx.shape[0]):
            i = idx[row]
            m = ms[i]
            k = ks[i]
            c = cs[i]
            d = ds[i]
            F0 = F0s[i]
            g = gs[i]
            stop = stops[i]
            hz0 = horizon[i]
            u_init = u0s[i]
            v_init = v0s[i]
            # the law's parameters as a tuple (by value; NPACK = 4 columns)
            q = (Q[i, 0], Q[i, 1], Q[i, 2], Q[i, 3])
            if not q[1] == e_ser:  # the series of its power (the contact's stages), per exponent
                pser = law_series(code, q)
                e_ser = q[1]
            if nonlinear:
                law_table(code, q, pser, SK, _TAB)  # and its anchors (kept while e is the same)
            p = c0.shape[1]
            pend = edges[i, p]
            Tn = 2.0 * math.pi / math.sqrt(k / m)
            hz = hz0
            if early:
                hz = min(hz, pend + 2.0 * Tn)
            t_res = settle * Tn
            slots = c_on.shape[1]
            K = q[0] if linear else 0.0
            Cc = q[1] if linear else 0.0
            has = code > 0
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
            last_on = np.nan
            last_off = np.nan
            last_vm = 0.0
            merged = 0
            status = 0
            nev = 0
            budget = max_events + 2 * p
            nrec = t_eval.shape[1] if t_eval.shape[0] > 0 else 0
            ir = 0
            vm = 0.0
            hnl = np.nan
            raw = True  # in contact: on the law's unclamped branch (pressed), else past its kink
            steps = 0
            surf = 0  # bit mask of the kinds whose surface the state is on
            sneg = 0  # those of them reached from below
            SS[0, 16] = 0.0
            SS[1, 16] = 0.0
            sc = 1  # the row of SS of the current step (the other: the previous step's)
            pprev = 0.0  # force at the start of the previous NL step
            pcur = 0.0  # force at the start of the current NL step
            while True:
                # ---- phase set-up at time t
                j = -1
                for qq in range(p + 1):
                    if edges[i, qq] <= t:
                        j = qq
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
                P = _make(
                    u,
                    v,
                    cq / (2 * m),
                    kk / m,
                    p0,
                    g * a1,
                    g * (S * cw0 - Cq * sw0),
                    g * (S * sw0 + Cq * cw0),
                    ww,
                )
                t0 = t
                tend = max(min(seg_end, hz) - t, 0.0)
                if mode == STUCK and t < hz and _pushed(P):
                    # pushed off the stop already (a jump in the pulse, or a landing while the
                    # load exceeds the preload): released at once, leaving the stop upward
                    mode = FREE
                    u = 0.0
                    v = 0.0
                    surf = 1 << 3
                    sneg = surf
                    continue
                if early and mode == STUCK and t >= pend:
                    hz = t
                    break
                if t >= hz:
                    break
                tau = 0.0
                if mode == NL:
                    # ---- adaptive DOP853 until separation or the phase end. The clamp of the law
                    # at zero force is a kink of the right-hand side: on the pressed branch
                    # (``raw``) the smooth unclamped law is integrated and its zero is located as
                    # an event; past it the clamped law, until the force is positive at a step end
                    scale_v = max(abs(vm), d * P[17])
                    itv2 = 1.0 / ((rtol * scale_v) * (rtol * scale_v))  # the rate's tolerance^-2
                    pref = power_ref(u - d, pser)  # the law power's reference at the state
                    if u > d:  # (a phase edge in contact) its power once, for both
                        acc0 = _nlaccp(P, code, q, m, d, vm, tau, u, v, raw, pref[1])
                    else:
                        acc0 = _nlacc(P, code, q, m, d, vm, tau, u, v, raw)
                    nref = 0  # accepted steps since the reference's power was exact
                    # the stored steps belong to the previous phase (its times and forcing): a
                    # maximum at the phase start is taken at its value there
                    SS[0, 16] = 0.0
                    SS[1, 16] = 0.0
                    if math.isnan(hnl):
                        if not (d == fs_d and q == fs_q):
                            fs_a, fs_b = _first_ends(code, q, d, vm)
                            fs_d = d
                            fs_q = q
                        hnl = _first_step(
                            code,
                            q,
                            m,
                            d,
                            vm,
                            max(abs(v), 1e-6 * d * P[17], 1e-300),
                            Tn,
                            fs_a,
                            fs_b,
                        )
                    sep = False
                    lerrold = 2.0 * _LOG1EM4  # log2 of the last accepted step's error^2 (PI)
                    nlk = 0
                    pen_cap = 0.0
                    hmax = 0.0
                    fnow = (
                        math.nan
                    )  # the law's force at the state, on the branch raw (the FSAL end)
                    kinked = False  # the state is at the kink
                    while tau < tend:
                        steps += 1
                        if steps > max_steps:
                            status = 3
                            break
                        # linearised contact: a frequency and a damping rate cap the step
                        # (stiffness: the law's secant over a small penetration step; damping:
                        # its change with the rate, on the pressed branch over the whole rate,
                        # past the kink one-sided: zero where the force stays clamped)
                        # (re-evaluated every 4th step, whenever the penetration has doubled, and
                        # at every step past the kink, where the force may be clamped or not; at
                        # the kink itself the unclamped force falls through zero, the clamped one
                        # stays at zero ahead: the contact-free caps, no law evaluation)
                        pen = max(u - d, 1e-300)
                        if kinked:
                            hmax = min(_WCAP / math.sqrt(P[1]), _RCAP / max(2.0 * P[0], 1e-300))
                            kinked = False
                        elif nlk % 4 == 0 or pen > 2.0 * pen_cap or not raw:
                            pen_cap = pen
                            f0_ = fnow if u > d else math.nan
                            dvs = max(abs(v), 1e-3 * scale_v) * (1.0 if raw else 1e-6)
                            if u > d:
                                # the law's power from the state's reference (no log, exp)
                                if math.isnan(f0_):
                                    f0_ = _lawp(code, q, pen, v, vm, raw, pref[1])
                                f1_ = _lawn(
                                    code,
                                    q,
                                    pen * (1.0 + 1e-6),
                                    1e-6,
                                    v,
                                    vm,
                                    raw,
                                    pref,
                                    pser,
                                    SK,
                                    True,
                                )
                                fc_ = _lawp(code, q, pen, v + dvs, vm, raw, pref[1])
                            else:
                                # (pen = 1e-300: the law's powers there kept per exponent)
                                if not q[1] == e_tiny:
                                    pe_t0 = law_power(code, q, pen)
                                    pe_t1 = law_power(code, q, pen * (1.0 + 1e-6))
                                    e_tiny = q[1]
                                if math.isnan(f0_):
                                    f0_ = _lawp(code, q, pen, v, vm, raw, pe_t0)
                                f1_ = _lawp(code, q, pen * (1.0 + 1e-6), v, vm, raw, pe_t1)
                                fc_ = _lawp(code, q, pen, v + dvs, vm, raw, pe_t0)
                            keff = max((f1_ - f0_) / (pen * 1e-6), 0.0)
                            ceff = abs(fc_ - f0_) / dvs
                            wl = math.sqrt(keff / m + P[1])
                            rate = ceff / m + 2.0 * P[0]
                            hmax = min(_WCAP / wl, _RCAP / max(rate, 1e-300))
                        nlk += 1
                        h = max(min(hnl, hmax, tend - tau), 1e-300)
                        # the end's power exact every 8th accepted step (else by the series about
                        # the start: the references' chain of roundings is restarted)
                        pex = nref >= 7
                        un, vn, eu2, ev2, acc1, fend, fext, refn = _step8(
                            P, code, q, m, d, vm, tau, u, v, acc0, h, SK, raw, pser, pref, pex
                        )
                        # the error's square (the tolerances' reciprocal squares: off the chain
                        # from the stages, with the end's state; the rate's once a phase)
                        dl = abs(un - d)
                        tu = rtol * (d + dl) * 1e-3 + rtol * dl
                        err2 = max(eu2 * (1.0 / (tu * tu)), ev2 * itv2)
                        if not math.isfinite(err2):
                            err2 = 1e20
                        # PI control (Hairer's, beta 0.04): err^-(1/8 - 0.2 beta) errold^beta in the
                        # transient and past the kink; in the release (pressed, v <= 0: the error
                        # falls as the force relaxes) DOP853's standard err^-(1/8) (beta 0), which
                        # lets the step follow the falling error sooner (measured: fewer steps)
                        # (by the coarse log2, exp2 of err^2, lerr and lerrold its log2: the factor
                        # within ~2e-4, no log, exp calls)
                        lerr = _log2c(max(err2, 1e-20))
                        if v > 0.0 or not raw:
                            fac = min(max(0.9 * _exp2c(-0.0585 * lerr + 0.02 * lerrold), 0.2), 5.0)
                        else:
                            fac = min(max(0.9 * _exp2c(-0.0625 * lerr), 0.2), 5.0)
                        if err2 > 1.0:
                            hnl = h * min(fac, 0.9)
                            if h < 1e-15 * max(t0 + tau, Tn):
                                status = 2
                                break
                            continue
                        hnl = min(h * fac, hmax * 4.0)
                        lerrold = max(lerr, 2.0 * _LOG1EM4)
                        frac = 1.0
                        # the step's row of SS: the rows alternate (row sc this step's, 1 - sc the
                        # previous one's: no copy); its dense output is computed when an event or
                        # a sample may lie in it
                        sc = 1 - sc
                        SS[sc, 14] = u
                        SS[sc, 15] = v
                        SS[sc, 16] = h
                        SS[sc, 17] = tau
                        SS[sc, 18] = 0.0
                        SS[sc, 19] = acc0
                        SS[sc, 20] = 1.0 if raw else 0.0
                        SS[sc, 21] = pref[1]
                        SS[sc, 22] = 1.0 if pex else 0.0
                        # the unclamped force below zero at the end or at a stage: a kink may lie
                        kink = raw and (fend < 0.0 or fext < 0.0)
                        if (
                            un <= d
                            or (v < 0.0 and vn > 0.0)
                            or (ir < nrec and t_eval[i, ir] <= t0 + tau + h)
                            or kink
                        ):
                            _dense(
                                P,
                                code,
                                q,
                                m,
                                d,
                                vm,
                                tau,
                                u,
                                v,
                                h,
                                un,
                                vn,
                                acc1,
                                SK,
                                SS,
                                sc,
                                raw,
                                pser,
                                pref,
                            )
                        # separation: the end below the gap, or a trough of the dense output below
                        xs = -1.0
                        if un <= d:
                            xs = 1.0
                        elif v < 0.0 and vn > 0.0:
                            xt = _dzero(SS, sc, 1, 0.0, 1.0, False)
                            ut, _ = _dval(SS, sc, xt)
                            if ut <= d:
                                xs = xt
                        # the kink: the first zero of the unclamped force (before a separation)
                        xk = (
                            _fzero8(SS, sc, code, q, d, vm, xs if xs > 0.0 else 1.0, pser, SK)
                            if kink
                            else -1.0
                        )
                        cut = False
                        # the stages in SK are this step's until a re-integration below
                        fresh = not (xk > 0.0 or xs > 0.0)
                        if xk > 0.0:
                            # integrated exactly to the kink: the step ends there, the clamped
                            # law takes over (the force is continuous: a kink, not a jump)
                            tr = xk * h
                            ue, ve, _, _, _, fk, _, refe = _step8(
                                P, code, q, m, d, vm, tau, u, v, acc0, tr, SK, raw, pser, pref, True
                            )
                            frac = xk
                            cut = True
                            fend = max(fk, 0.0)
                        elif xs > 0.0:
                            tr = _dzero(SS, sc, 0, d, xs, True) * h
                            for _ in range(4):  # re-integrate exactly to the root (Newton)
                                ue, ve, _, _, _, _, _, _ = _step8(
                                    P,
                                    code,
                                    q,
                                    m,
                                    d,
                                    vm,
                                    tau,
                                    u,
                                    v,
                                    acc0,
                                    tr,
                                    SK,
                                    raw,
                                    pser,
                                    pref,
                                    True,
                                )
                                if ve >= 0.0:
                                    break
                                tn_ = min(max(tr - (ue - d) / ve, 0.0), h)
                                if (
                                    abs(tn_ - tr) <= 1e-12 * h
                                ):  # converged: the state is at the root
                                    break
                                tr = tn_
                            frac = tr / h
                            sep = True
                        # the force at the step end; a discrete maximum at the step start is
                        # refined over the two steps around it, and so is a contact that separates
                        # in its first step (zero force at both ends of the step: its maximum is
                        # inside it; a gentle landing) or in a step past the kink whose force rose
                        # above zero at a stage (a step clamped at zero throughout is not searched)
                        if sep:
                            pend_ = 0.0
                        else:
                            pend_ = fend
                        pmax = max(pmax, pend_)
                        rr = -1
                        if (pcur >= pprev and pcur > pend_ and pcur > 0.0) or (
                            sep and pcur == 0.0 and (raw or fext > 0.0)
                        ):
                            # in this step if the force still rises at its start, else in the
                            # previous one (one maximum over the two steps, as the discrete one);
                            # a contact that separates in its first step: in this one
                            # (the power by the series about the start's reference: no log, exp)
                            eps = 1e-6 * h
                            due = eps * v + 0.5 * eps * eps * acc0
                            rising = pcur == 0.0 or (
                                law_force_raw_near(
                                    code,
                                    q,
                                    u + due - d,
                                    due * pref[0],
                                    v + eps * acc0,
                                    vm,
                                    pref,
                                    pser,
                                    SK,
                                    _TAB,
                                    True,
                                )
                                > pcur
                            )
                            rr = sc if rising else 1 - sc
                        elif (not sep) and tau + frac * h >= tend and pend_ > 0.0:
                            # the last step of a pulse piece: its maximum is taken now, while the
                            # step's forcing is current (the next piece starts with no stored step;
                            # a force peak just before a piece edge was left at the discrete value)
                            rr = sc
                        if rr >= 0:
                            if rr == sc and fresh and SS[sc, 18] < 0.5:
                                # this step's stages are still in SK: its continuous extension
                                # without taking the step again (the same numbers as _redense)
                                _dense(
                                    P,
                                    code,
                                    q,
                                    m,
                                    d,
                                    vm,
                                    tau,
                                    u,
                                    v,
                                    h,
                                    un,
                                    vn,
                                    acc1,
                                    SK,
                                    SS,
                                    sc,
                                    raw,
                                    pser,
                                    pref,
                                )
                            else:
                                _redense(P, code, q, m, d, vm, SS, rr, SK, pser)
                            _, rb, xb = _fmax(SS, rr, code, q, d, vm, pser, SK)
                            if rb >= 0:
                                # the force at the dense output's maximum, on the integrated state
                                # (the location's error enters the stationary maximum at 2nd order)
                                ux, vx, _, _, _, _, _, _ = _step8(
                                    P,
                                    code,
                                    q,
                                    m,
                                    d,
                                    vm,
                                    SS[rb, 17],
                                    SS[rb, 14],
                                    SS[rb, 15],
                                    SS[rb, 19],
                                    xb * SS[rb, 16],
                                    SK,
                                    SS[rb, 20] > 0.5,
                                    pser,
                                    _sref(SS, rb, d, pser),
                                    False,
                                )
                                pmax = max(pmax, law_force(code, q, ux - d, vx, vm))
                        # crest of u inside the accepted (part of the) step: first guessed on the
                        # quintic Hermite interpolant of the step (u, v, a at both ends), then
                        # Newton's method on the integrated state (a partial step from the step's
                        # start): the crest at dt = -v / a from there, u + v dt / 2 (its error
                        # |j| |dt|^3 / 6, its time's |j| dt^2 / (2 |a|), j the jerk; the guess's
                        # dt is ~1e-5 of the step; integrated again while |dt| is above 1e-3)
                        if v > 0.0 and vn <= 0.0:
                            xc = _crest5(un - u, h * v, h * h * acc0, h * vn, h * h * acc1)
                            if xc <= frac:
                                tc = xc * h
                                dtc = 0.0
                                for _ in range(4):
                                    uc, vc, _, _, ac, _, _, _ = _step8(
                                        P,
                                        code,
                                        q,
                                        m,
                                        d,
                                        vm,
                                        tau,
                                        u,
                                        v,
                                        acc0,
                                        tc,
                                        SK,
                                        raw,
                                        pser,
                                        pref,
                                        False,
                                    )
                                    dtc = -vc / ac if ac < 0.0 else 0.0
                                    if abs(dtc) <= 1e-3 * h:
                                        break
                                    tc = min(max(tc + dtc, 0.0), frac * h)
                                    dtc = 0.0
                                uc = _fma(0.5 * vc, dtc, uc)
                                if uc > umax:
                                    umax = uc
                                    tmax = t0 + tau + (tc + dtc)
                        pprev = pcur
                        pcur = pend_
                        tcut = tau + frac * h
                        lastp = (not sep) and tcut >= tend
                        while ir < nrec and (
                            t_eval[i, ir] < t0 + tcut or (lastp and t_eval[i, ir] <= t0 + tcut)
                        ):
                            x = (t_eval[i, ir] - t0 - tau) / h
                            ux, vx = _dval(SS, sc, x)
                            h_u[i, ir] = ux
                            h_v[i, ir] = vx
                            h_p[i, ir] = law_force(code, q, ux - d, vx, vm)
                            ir += 1
                        if sep:
                            tau = tcut
                            u = d
                            v = min(ve, 0.0)
                            break
                        tau = tcut
                        if cut:
                            # row 1 holds the step to the kink (its dense output taken again if
                            # needed); the clamped branch from here
                            SS[sc, 16] = tr
                            SS[sc, 18] = 0.0
                            u = ue
                            v = ve
                            pref = refe
                            nref = 0
                            raw = False
                            # (the partial step's end power is exact: its reference's, refe[1])
                            if u > d:
                                acc0 = _nlaccp(P, code, q, m, d, vm, tau, u, v, raw, refe[1])
                            else:
                                acc0 = _nlacc(P, code, q, m, d, vm, tau, u, v, raw)
                            nlk = 0
                            fnow = math.nan
                            kinked = True
                            # past the kink the force is clamped at zero and the motion is the
                            # contact-free one: the next step is tried long enough to reach the gap
                            # (u - d + v t + acc0 t^2 / 2 = 0; error-controlled as every step)
                            disc = v * v - 2.0 * acc0 * (u - d)
                            if v < 0.0 and disc > 0.0:
                                hnl = max(hnl, 1.02 * 2.0 * (u - d) / (math.sqrt(disc) - v))
                        else:
                            u = un
                            v = vn
                            pref = refn
                            nref = 0 if pex else nref + 1
                            acc0 = acc1
                            fnow = fend  # a clamped force above zero is the unclamped one
                            if not raw and fend > 0.0:  # pressed again: the unclamped branch
                                raw = True
                                nlk = 0
                        if u > umax:
                            umax = u
                            tmax = t0 + tau
                    t = t0 + tau
                    if status != 0:
                        break
                    if sep:
                        mode = FREE
                        hnl = np.nan
                        last_vm = vm
                        on, nc, cdur, first, last_on, last_off, ov, nov = _close(
                            row, t, on, nc, cdur, first, c_on, c_off, slots, ov, nov
                        )
                        surf = 1 << 0
                        sneg = surf
                    elif seg_end <= hz and abs(t - seg_end) <= 1e-12 * max(seg_end, 1e-300):
                        t = seg_end
                    continue
                # ---- closed-form phase: search events up to the phase end
                wf = max(P[17], P[6], P[0] + P[8])
                hcap = _HCAP * 2.0 * math.pi / wf
                hmin = max(_HMIN * 2.0 * math.pi / wf, 4e-16 * (t0 + tend))
                while True:
                    nev += 1
                    if nev > budget:
                        status = 1
                        break
                    nk = 0
                    if mode == STUCK:
                        kinds[0] = 4
                        nk = 1
                    elif mode == FREE:
                        if u < d or (u == d and surf & 1):
                            if math.isfinite(d):
                                kinds[nk] = 0
                                nk += 1
                        else:
                            kinds[nk] = 1
                            nk += 1
                            if linear:
                                kinds[nk] = 7
                                nk += 1
                        kinds[nk] = 2
                        nk += 1
                        if stop:
                            kinds[nk] = 3
                            nk += 1
                    else:  # KV
                        kinds[0] = 5
                        kinds[1] = 2
                        kinds[2] = 6
                        nk = 3
                    nonterm = (
                        (1 << 6)
                        if (early and mode == FREE and t0 >= pend - 1e-15)
                        else ((1 << 2) | (1 << 6))
                    )
                    W[11, 0] = umax
                    W[11, 1] = tmax
                    W[11, 2] = pmax
                    tev, kev = _scan(
                        P, kinds, nk, tau, tend, d, K, Cc, surf, sneg, hcap, hmin, W, nonterm, t0
                    )
                    umax = W[11, 0]
                    tmax = W[11, 1]
                    pmax = W[11, 2]
                    if kev == -2:
                        status = 1
                        break
                    if kev == -3:
                        status = 4
                        break
                    tnew = tev if kev >= 0 else tend
                    # history samples in [t0 + tau, t0 + tnew)
                    tw = t0 + tnew
                    last = kev < 0
                    while ir < nrec and (t_eval[i, ir] < tw or (last and t_eval[i, ir] <= tw)):
                        if mode == STUCK:
                            h_u[i, ir] = 0.0
                            h_v[i, ir] = 0.0
                        else:
                            uu, vv = _eval(P, t_eval[i, ir] - t0)
                            h_u[i, ir] = uu
                            h_v[i, ir] = vv
                            if mode == KV:
                                h_p[i, ir] = law_force(code, q, uu - d, vv, vm)
                        ir += 1
                    if mode == STUCK:
                        uu = 0.0
                        vv = 0.0
                    else:
                        uu, vv = _eval(P, tnew)
                    same = tnew == tau
                    tau = tnew
                    t = t0 + tnew
                    u = uu
                    v = vv
                    # interval ends belong to both neighbours: records at every event and end
                    if u > umax:
                        umax = u
                        tmax = t
                    if mode == KV:
                        pmax = max(pmax, K * (u - d) + Cc * v)
                    if kev >= 0:  # an up-crossing leaves g positive; simultaneous ones accumulate
                        if same:
                            surf |= 1 << kev
                            sneg &= ~(1 << kev)
                        else:
                            surf = 1 << kev
                            sneg = 0
                    if kev < 0:
                        surf = 0
                        sneg = 0
                        t = t0 + tend if tend > 0.0 else t
                        if seg_end <= hz and abs(t - seg_end) <= 1e-12 * max(seg_end, 1e-300):
                            t = seg_end  # land exactly on the piece boundary
                        break
                    if kev == 0:  # reaches the gap: a contact starts (or a sub-resolution hop ends)
                        u = d
                        if d > umax:
                            umax = d
                            tmax = t
                        if math.isnan(closure):
                            closure = t
                        if nc > 0 and t - last_off <= t_res:
                            # a flight below the resolution: merged into the contact it left
                            merged += 1
                            nc -= 1
                            if nc >= slots:  # its interval was the store's last: reopened
                                nov -= 1
                            on = last_on
                            cdur -= last_off - last_on
                            vm = last_vm
                        else:
                            on = t
                            vm = v
                        if linear:
                            pmax = max(pmax, Cc * v)  # the dashpot's force jump C v-
                            mode = KV
                            # on the force-zero surface only when the force starts at zero
                            surf = (1 << 5) if Cc * v == 0.0 else 0
                            sneg = surf
                            break
                        if has:
                            mode = NL
                            hnl = np.nan
                            raw = True
                            pprev = 0.0
                            pcur = 0.0
                            SS[0, 16] = 0.0
                            SS[1, 16] = 0.0
                            break
                        surf = 1 << 1  # no law: passes the gap, leaving above it
                        sneg = surf
                    elif kev == 1:  # leaves the gap
                        u = d
                        last_vm = vm
                        on, nc, cdur, first, last_on, last_off, ov, nov = _close(
                            row, t, on, nc, cdur, first, c_on, c_off, slots, ov, nov
                        )
                        surf = 1 << 0
                        sneg = surf
                    elif kev == 2:  # crest of u (recorded above)
                        if early and mode == FREE and t >= pend - 1e-15:
                            hz = t
                            break
                    elif kev == 3:  # plastic landing on the back stop
                        u = 0.0
                        v = 0.0
                        mode = STUCK
                        surf = 0
                        sneg = 0
                        break
                    elif kev == 4:  # released from the stop
                        u = 0.0
                        v = 0.0
                        mode = FREE
                        surf = 1 << 3
                        sneg = surf
                        break
                    elif kev == 5:  # Kelvin-Voigt force falls to zero
                        mode = FREE
                        if Cc == 0.0 or u <= d:  # the elastic law lets go exactly at the gap
                            u = d
                            last_vm = vm
                            on, nc, cdur, first, last_on, last_off, ov, nov = _close(
                                row, t, on, nc, cdur, first, c_on, c_off, slots, ov, nov
                            )
                            surf = 1 << 0
                        else:
                            surf = 1 << 7
                        sneg = surf
                        break
                    elif kev == 6:  # Kelvin-Voigt force crest (recorded above)
                        pass
                    elif kev == 7:  # the force rises from zero again, past the gap
                        mode = KV
                        surf = 1 << 5
                        sneg = surf
                        break
                if status != 0:
                    break
            # the end of the observation can be the maximum
            if u > umax:
                umax = u
                tmax = t
            on, nc, cdur, first, last_on, last_off, ov, nov = _close(
                row, t, on, nc, cdur, first, c_on, c_off, slots, ov, nov
            )
            if status == 0 and not (
                math.isfinite(umax)
                and math.isfinite(pmax)
                and math.isfinite(cdur)
                and math.isfinite(tmax)
            ):
                status = 4
            if status == 4:  # overflowed: no number of this case is meaningful
                umax = np.nan
                tmax = np.nan
                pmax = np.nan
            o_f[row, 0] = closure
            o_f[row, 1] = umax
            o_f[row, 2] = tmax
            o_f[row, 3] = cdur
            o_f[row, 4] = first
            o_f[row, 5] = pmax
            o_f[row, 6] = hz if early else min(t, hz)
            o_i[row, 0] = nc
            o_i[row, 1] = status
            o_i[row, 2] = steps
            o_i[row, 3] = merged
        return ov[:nov]

    @jit_inline
    def overflow_room(ov, nov):
        """The overflow store ``ov`` (rows ``(case row, on, off)`` [-, s, s]) with room for its
        row ``nov``: itself, or a copy of twice its length when full (both kernels' store)."""
        if nov < ov.shape[0]:
            return ov
        grown = np.full((2 * nov, 3), np.nan)
        grown[:nov] = ov
        return grown

    @jit_inline
    def _close(row, t, on, nc, cdur, first, c_on, c_off, slots, ov, nov):
        """End the open contact interval ``[on, t]``: into the case's row of ``c_on, c_off``,
        beyond its ``slots`` into the batch's overflow store ``ov[:nov]`` (rows ``(row, on,
        off)``, grown by doubling)."""
        if math.isnan(on):
            return on, nc, cdur, first, np.nan, np.nan, ov, nov
        if nc < slots:
            c_on[row, nc] = on
            c_off[row, nc] = t
        else:
            ov = overflow_room(ov, nov)
            ov[nov, 0] = row
            ov[nov, 1] = on
            ov[nov, 2] = t
            nov += 1
        if nc == 0:
            first = t - on
        return np.nan, nc + 1, cdur + t - on, first, on, t, ov, nov

    @jit
    def _batch(idx, *args):
        """Run the cases ``idx``; ``args``: the arrays and settings of :func:`_case` after its
        row (the batch's inputs, outputs and options, as :func:`_launch` passes them); returns
        the contact intervals beyond the rows' slots, ``(row, on, off)`` in their order."""
        W = np.zeros((12, 18))
        kinds = np.zeros(8, np.int64)
        SS = np.zeros((2, 23))
        # the contact integrator's stages of u (0-15) and of v (16-31) and the law's anchors'
        # table (:func:`gswitch.contact.power_table`) in one array, one for the batch
        SK = np.empty(_TAB + POWER_TABLE)
        return _case(W, kinds, SS, SK, idx, *args)


def _threads(n: int) -> int:
    """Worker threads for a batch of ``n`` cases: the cores, and no more than ``n / 256``."""
    env = os.environ.get("GSWITCH_THREADS")
    cores = (
        int(env)
        if env
        else (
            len(os.sched_getaffinity(0))
            if hasattr(os, "sched_getaffinity")
            else (os.cpu_count() or 1)
        )
    )
    return max(1, min(cores, n // 256))


def _law(inp, n):
    kind = inp.contact_kind
    if kind is None:
        return 0, False, np.zeros((n, 4))
    return int(kind.code), bool(kind.linear), kind.pack(inp.contact, n)


def _launch(idx, args_pre, args_post, t_eval, hist):
    """Run the cases ``idx``: the summary rows, the first ``_SLOTS`` contact intervals of each
    case in its row of ``c_on, c_off`` [s], and the rest as ``(case, on, off)`` rows, in each
    case's order (the slices' overflow stores, case indices into ``idx``)."""
    r = idx.size
    o_f = np.zeros((r, 7))
    o_i = np.zeros((r, 4), np.int64)
    c_on = np.full((r, _SLOTS), np.nan)
    c_off = np.full((r, _SLOTS), np.nan)
    h_u, h_v, h_p = hist

    def go(lo, hi):
        sub = idx[lo:hi]
        # each slice writes rows lo..hi: offset views of the outputs
        ov = _batch(
            sub,
            *args_pre,
            t_eval,
            o_f[lo:hi],
            o_i[lo:hi],
            c_on[lo:hi],
            c_off[lo:hi],
            h_u,
            h_v,
            h_p,
            *args_post,
        )
        ov[:, 0] += lo
        return ov

    nt = _threads(r)
    if nt == 1:
        parts = [go(0, r)]
    else:
        # the kernel releases the GIL: interleaved slices keep the threads' loads even
        cuts = np.linspace(0, r, 4 * nt + 1).astype(int)
        with ThreadPoolExecutor(nt) as pool:
            parts = list(pool.map(lambda j: go(cuts[j], cuts[j + 1]), range(4 * nt)))
    return o_f, o_i, c_on, c_off, np.concatenate(parts)


def case_outputs(o_f: np.ndarray, o_i: np.ndarray, nc: np.ndarray) -> dict[str, np.ndarray]:
    """The per-case summary record both compiled kernels return.

    Parameters
    ----------
    o_f : ndarray, shape (n, >= 7)
        Float outputs of each case: closure time [s] (NaN if open), maximum displacement [m],
        its time [s], total and first contact duration [s], peak contact force [N], horizon [s].
    o_i : ndarray, shape (n, >= 3)
        Integer outputs: (unused), status code, integration steps.
    nc : ndarray, shape (n,)
        Number of contacts of each case.

    Returns
    -------
    dict
        ``closed, closure_time, max_displacement, time_of_max, contact_duration,
        first_contact_duration, bounces`` (``max(nc - 1, 0)``), ``n_contacts,
        peak_contact_force, status, horizon, steps``.
    """
    return dict(
        closed=~np.isnan(o_f[:, 0]),
        closure_time=o_f[:, 0],
        max_displacement=o_f[:, 1],
        time_of_max=o_f[:, 2],
        contact_duration=o_f[:, 3],
        first_contact_duration=o_f[:, 4],
        bounces=np.maximum(nc - 1, 0),
        n_contacts=nc,
        peak_contact_force=o_f[:, 5],
        status=o_i[:, 1],
        horizon=o_f[:, 6],
        steps=o_i[:, 2],
    )


def run(inp) -> dict[str, np.ndarray]:
    """Run a batch (an :class:`~gswitch.engine.core.EngineInput`) through the compiled kernel.

    Returns
    -------
    dict
        ``closed``, ``closure_time`` [s], ``max_displacement`` [m], ``time_of_max`` [s],
        ``contact_duration`` [s], ``first_contact_duration`` [s], ``bounces``,
        ``n_contacts``, ``peak_contact_force`` [N], ``contact_ptr`` (n + 1) and
        ``contact_times`` (total, 2) [s] (case ``i``'s intervals are rows
        ``ptr[i]:ptr[i+1]``), ``status``, ``horizon`` [s], ``steps`` (integrator steps),
        ``settled`` (flights merged below the resolution); with ``inp.t_eval`` also
        ``displacement`` [m], ``velocity`` [m/s], ``contact_force`` [N].
    """
    n = inp.mass.shape[0]
    fo = inp.forcing
    code, linear, Q = _law(inp, n)
    c = np.ascontiguousarray
    u0 = np.zeros(n) if inp.u0 is None else c(inp.u0, float)
    v0 = np.zeros(n) if inp.v0 is None else c(inp.v0, float)
    t_eval = np.zeros((0, 0)) if inp.t_eval is None else c(inp.t_eval, float)
    shp = t_eval.shape
    hist = (np.full(shp, np.nan), np.full(shp, np.nan), np.zeros(shp))
    args_pre = (
        c(inp.mass, float),
        c(inp.stiffness, float),
        c(inp.damping, float),
        c(inp.gap, float),
        c(inp.preload, float),
        c(inp.gain, float),
        c(inp.back_stop, np.bool_),
        c(fo.edges),
        c(fo.c0),
        c(fo.c1),
        c(fo.s),
        c(fo.c),
        c(fo.w),
        c(inp.horizon, float),
        bool(inp.early_stop),
        code,
        linear,
        c(Q),
        float(inp.rtol),
        int(inp.max_steps),
        u0,
        v0,
    )
    args_post = (int(inp.max_events), float(inp.settle_resolution))
    idx = np.arange(n, dtype=np.int64)
    o_f, o_i, c_on, c_off, ov = _launch(idx, args_pre, args_post, t_eval, hist)
    nc = o_i[:, 0]
    ptr = np.zeros(n + 1, np.int64)
    np.cumsum(nc, out=ptr[1:])
    times = np.empty((int(ptr[-1]), 2))
    # the intervals in the rows
    k = np.minimum(nc, _SLOTS)
    rows = np.repeat(np.arange(n), k)
    kstart = np.concatenate([[0], np.cumsum(k)[:-1]])
    cols = np.arange(rows.size) - np.repeat(kstart, k)
    dest = np.repeat(ptr[:-1], k) + cols
    times[dest, 0] = c_on[rows, cols]
    times[dest, 1] = c_off[rows, cols]
    if ov.shape[0]:  # the rest, from the overflow stores: the j-th of a case is its _SLOTS + j
        case = ov[:, 0].astype(np.int64)
        order = np.argsort(case, kind="stable")
        case, ov = case[order], ov[order]
        j = np.arange(case.size) - np.searchsorted(case, case, side="left")
        times[ptr[case] + _SLOTS + j] = ov[:, 1:]
    out = case_outputs(o_f, o_i, nc)
    out.update(contact_ptr=ptr, contact_times=times, settled=o_i[:, 3])
    if inp.t_eval is not None:
        out.update(displacement=hist[0], velocity=hist[1], contact_force=hist[2])
    return out
