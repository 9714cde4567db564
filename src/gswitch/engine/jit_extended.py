"""The fast engine of the extended model: a compiled (numba) batch kernel, threads over cases.

Model (SI, per case; the same equations as :mod:`gswitch.engine.extended`):

.. math::

    m \\ddot u &= \\gamma m a(t) - F_0 - (c + c_{sq}(h)) \\dot u - k u + F_e(u)
                 - P(\\delta, \\dot\\delta, v^-) + N, \\qquad h = h_0 - u \\\\
    m_e \\ddot w &= \\gamma_e m_e a(t) - c_e \\dot w - k_e w + P(\\delta, \\dot\\delta, v^-),
                 \\qquad \\delta = u - d - w

with the compliant electrode ``w`` (:mod:`gswitch.electrode`), the squeeze film ``c_sq(h) =
G mu_eff(h) / h^3`` (:mod:`gswitch.squeeze`; every geometry, with or without Veijola's
rarefaction), the parallel-plate bias ``F_e = q / (g - u)^2`` (:mod:`gswitch.electrostatic`),
the latch (:mod:`gswitch.latch`) and the back stop; the contact force is the law's one scalar
function, :func:`gswitch.contact.law_force`, compiled by :func:`gswitch.contact.compiled`.

Free flight with a compliant electrode
--------------------------------------
Between contacts, with no squeeze film and no bias, the mass and the electrode are two uncoupled
linear oscillators under the same base pulse. Each is advanced in its closed form (the phase
coefficients of :mod:`gswitch.engine.jit`), and the events -- the gap ``u - w - d`` reaching zero,
landing on the back stop, arriving at or landing on the latch -- and the crests of ``u`` and of
``w`` are proven, as in the rigid engine: on each search interval (at most a quarter of the fastest
period) the cubic Hermite interpolant ``H`` of an event function ``g`` from ``g, g'`` at the ends
and the bounds ``M4 >= |g|``, ``M5 >= |g'|`` (those of the two bodies summed for the gap) either
rule a crossing out (``max H + M4 h^4/384 < 0``, or ``g'`` of one sign), or prove exactly one
(``g'`` of one sign and a sign change), or the interval is halved, down to ``1e-12`` of the fastest
period, where a touch within rounding counts (a function starting on zero, a body at rest, starts
one-sided: the sign of its first derivative above rounding noise and a Taylor bound). Each test is
tried first on a cheap bound of the interpolant's extreme (``max(g(a), g(b)) + 4/27 h (max(g'(a), 0)
+ max(-g'(b), 0))``, no square root), then on the extreme itself: the same decisions. The roots of
an interval are solved once no event splits it, by safeguarded Halley steps on the closed form
started from the root of the quintic Hermite interpolant of ``g, g', g''`` at the two ends (Newton
steps on the polynomial from a Halley step from the nearer end); the last point evaluated is the
root, so its state is at hand. A record (crest of ``u``, ``w`` or the force) is not searched for
over an interval where the Hermite bound of its value (``max H + M4 h^4/384``, the same interpolant)
cannot beat the record (``u``: strictly, so the time of its first crest is kept; ``w`` and the
force: by more than their ``1e-13`` resolution), and one whose possible rise over an interval is
below ``1e-13`` of its value is taken at the larger end; a body free and unforced (after the pulse)
oscillates about its rest with a decaying envelope, so its first crest is the phase's largest, the
later ones are not searched for, and the intervals may then grow past the quarter period. Likewise
the crests of ``w`` are not searched for over the rest of a phase (free or pressed) once a bound of
``|w|`` there from the closed form's amplitudes (ramp, sinusoid and each decaying mode at its
largest) cannot beat the record by more than its ``1e-13``, and the gap is ruled out over an
interval where the slow body's Hermite bound of ``u`` stays below ``d`` less that bound of ``|w|``
(no resolution of the electrode needed there: such an interval, too, may grow past the quarter
period).

Kelvin-Voigt contact with a compliant electrode
-----------------------------------------------
Pressed together (``P = K delta + C delta' > 0``, no film, no bias) the pair is linear, ``x' = A
x + b(t)`` with ``A`` of :func:`gswitch.electrode.pair_matrix`. With its eigenpairs ``A = V
diag(lam) V^-1`` (:func:`_modes`: one batched ``numpy.linalg.eig`` per distinct mechanics) each
mode ``z_i`` is a first-order response to the piece's constant, ramp and sinusoid, ``z_i = h_i
e^(lam_i tau) + P0_i + P1_i tau + qp_i e^(i w tau) + qm_i e^(-i w tau)``, and ``u = Re sum V[0,
i] z_i``, ``w = Re sum V[2, i] z_i`` in closed form (derivatives: powers of ``lam``; bounds:
``sum |V h| |lam|^n e^(Re lam a)`` plus the particular terms'). The release (the force falling to
zero), the crests of ``u``, ``w`` and of the force, the stop and the latch are proven by the same
search. Unloaded inside a contact (``delta > 0``, ``K delta + C delta' <= 0``: no force) the two
bodies are free again, in closed form, until ``delta`` falls past the gap (the contact ends) or
the force rises again. A pair is integrated instead when its eigenvectors are ill conditioned
(``cond > 1e5`` in the state scaled to one rate: near critical damping), its modes lie more than
``1e3`` apart (a nearly immovable electrode: the particular and free parts of the slow mode
cancel), or, for one piece, a mode lies within 10 % of the pulse's frequency (resonance).

Integration
-----------
With the other contact laws, a squeeze film or a bias, while held, and for the pairs above, each
case is integrated piece by
piece of its forcing (a piece is one smooth segment of the
pulse, so the right-hand side is smooth inside it) with the explicit Runge-Kutta method of
Dormand and Prince of order 8 (DOP853, Hairer, Norsett & Wanner 1993, section II.5), its 5th/3rd
order error estimate, step control and 7th-order dense output -- the tableau is scipy's
(:mod:`scipy.integrate._ivp.dop853_coefficients`), so this is the same integrator as the
reference path, compiled, at the tolerance ``EngineInput.rtol`` (:func:`gswitch.simulate`'s
``rtol``, 1e-10 by default) instead of 1e-12. The dense output's extra stages are evaluated only
for a step in which an event or a recorded sample falls. The stages run on scalars: the
right-hand side inlined into the step, the parameter rows as tuples (no array, so no reference
counting, in the stage loop), the tableau's zeros and, without an electrode, ``w, w'`` skipped --
the same numbers as the array form.

Each integrated segment runs on one branch of the contact force, smooth over its steps, as the
reference path's (and the rigid engine's): in flight no contact force at all (a trial stage
past the gap does not feel the electrode), inside a Kelvin-Voigt contact pressed its unclamped
force ``K delta + C delta'`` and unloaded none, the other laws inside their force. The branch
changes at terminal events only -- the gap on entry and exit, and with a damped Kelvin-Voigt law
the zero of ``K delta + C delta'`` (``EPS_GAP K d`` past it, as the reference path's) -- so no
step straddles the surface or the clamp's kink. A step that leaves an unloaded contact and
meets it again is caught by its trough of ``delta`` below the gap; an entry or exit located on
a long step's interpolant (whose error is that of ``u``, not of the gap) starts the next
segment on the side it enters (``|delta| >= EPS_GAP d``). The first step of a segment is
Hairer's estimate (scipy's ``select_initial_step``; its 8th root of the tolerance is far too
long against a contact's time scale) capped by the branch's own scale: pressed, 0.3 over the
contact's fastest rate (``sqrt(K/m + K/m_e)``, ``C/m + C/m_e``); unloaded, the time to part at
the current rate; in flight, the first accepted step of the last flight replaces it.

Events (on the step's dense output, Brent's method to 4 ulp; the same events and state changes
as :mod:`gswitch.engine.extended`): contact on/off (``delta`` crossing), landing on the back
stop, arrival at the latch, landing on an engaged latch, pull-in of a biased plate, and, while
held on the stop or the latch, the release (the net force turns forward, or pulls back harder
than the latch's release force). A sign change at the step ends locates an event; a crest of
``u`` (and, with an electrode, a crest of ``delta``) inside a step whose value already lies past
the gap or the armed latch is also an event (the grazing touch that no sign change shows), so a
crossing that enters and leaves inside one step is found through its crest. Crests of ``u`` and
of ``w`` and the peak of ``P`` are recorded on the interpolant. What is guaranteed is the
integrator's: the local error of every step below ``rtol``, and every event whose crossing is
visible at the step ends or through a crest inside the step. (With a squeeze film or a bias there
is no closed form between events, so no proof-based search.)

Status codes are those of the rigid engine (:data:`gswitch.engine.core.STATUS`): ``ok``,
``max_events`` (the event budget is exhausted), ``step_underflow`` (the step fell below 10 ulp
of the time), ``max_steps``.

A perforated squeeze film takes its coefficient from
:func:`gswitch.squeeze.perforated_film`, compiled as it is (the modified Reynolds series in
closed form but for ten terms and an Euler-Maclaurin tail, to ``2e-15`` of the series; its
hole cell once a case, :func:`gswitch.squeeze.perforated_cell`): the reference path sums the
same function. The stages read it from a table of ``c(h) h^3`` built from that function as the
case visits ``h``: on each of 16 intervals an octave of ``h``, the polynomial of degree 10
through its values at the interval's Chebyshev points (:func:`_sq_build`), evaluated in about
a third of the series' time. Its Chebyshev coefficients fall 30-100-fold a degree (the
singularities of ``c(h) h^3`` -- ``h = 0`` and the complex roots of the film's and the holes'
terms -- lie about ``h`` or more from ``h``, against intervals of half-width ``h/32`` or less);
an interval whose last coefficient is not at rounding level (above ``1e-15`` of the value) is
left to the series. Measured against the series: within ``2.6e-15`` (mean ~1.7 ulp) on ~530
random plates, holes, films and gases (``tests/test_jit_extended.py``), and as close as the
series to the 30-digit sum. A table is kept from one case to the next
while the film is the same (a batch of one plate builds it once a thread).
"""

from __future__ import annotations

import cmath
import math
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _dop

from ..squeeze import (
    VEIJOLA,
    effective_viscosity,
    effective_viscosity_of_power,
    perforated_cell,
    perforated_film,
    veijola_scale,
)
from .extended import EPS_GAP, EPS_STOP, H_CEIL, H_FLOOR, SAMPLES_HELD, ExtendedInput
from .jit import OVERFLOW, case_outputs

try:
    import numba as nb

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    HAVE_NUMBA = False

__all__ = ["HAVE_NUMBA", "supports", "run"]

_SLOTS = 16  # contact intervals a case in the output rows (more: the batch's overflow store)
_HCAP = 0.25  # longest search interval of the closed-form free phase [fastest periods]
_HMIN = 1e-12  # its splitting floor [fastest periods]
_HGROW = 64.0  # the longest search interval once no fast record is searched [_HCAP]
_HBOUNCE = 0.25  # the first search interval of a flight after a contact [_HCAP]
_QUINTIC_ITER = 6  # Newton steps on the quintic Hermite interpolant for a root's start
_HKV = 0.3  # longest first step pressed on a Kelvin-Voigt contact [1 / its fastest rate]
_TAYLOR_STEP = 1e-6  # longest converged root step whose state is a Taylor series [bracket]
# the closed-form search's one work array ``cw`` (:func:`_work`): row r of its first 16 rows holds
# root r (its state u, u', w, w', then its time and kind), pending crossing r (its row of
# :func:`_cf_search`) and event r of the phase's list (its kind and sign); the last row holds the
# records (u_max, t_max, w_max, P_max). One array, not eight: each array handed into the
# (inlined) search is reference-counted on every phase
_CW_PD = 4  # first column of a pending crossing (kind, sign, g, g', g'' at the two ends)
_CW_RT = 12  # a root's time
_CW_RK = 13  # a root's kind (exact as a float; a record's plus 100)
_CW_EK = 14  # an event's kind
_CW_ES = 15  # an event's sign
_CW_REC = 16  # the records' row
# parameter row of a case
(
    _M,
    _K,
    _C,
    _D,
    _F0,
    _GAIN,
    _STOP,
    _ME,
    _KE,
    _CE,
    _GE,
    _HAS_E,
    _HAS_SQ,
    _RAREFIED,
    _H0,
    _MU,
    _LAMBDA,
    _G,
    _HAS_B,
    _BQ,
    _BG,
    _USNAP,
    _HAS_L,
    _LPOS,
    _LREL,
    _LRESET,
    _HZ,
    _U0,
    _NOEQ,
    _ATOL,
    _KKV,
    _CKV,
    _MODAL,
    _PSHORT,  # perforated film (0: none): the short side, long side, pitch, G_cell, P
    _PLONG,
    _PPITCH,
    _PCELL,
    _PHOLE,
    _VB,  # a rarefied plain film: Veijola's b = 9.638 lambda^1.159 (squeeze.veijola_scale)
    _IM,  # 1 / m and 1 / m_e: the stages multiply (a division on their chain is slower)
    _IME,
) = range(41)
_NPAR = 41
# events
(
    E_GAP,
    E_CREST,
    E_STOP,
    E_ARRIVE,
    E_LAND,
    E_SNAP,
    E_RELEASE,
    E_PULL,
    E_WCREST,
    E_PDOT,
    E_DCREST,
    # events of the closed-form phases only (after the _NEV of the integrated path)
    E_GAPIN,  # delta + eps falls to zero: the contact ends
    E_KVOFF,  # the Kelvin-Voigt force K delta + C delta' falls to zero: the bodies unload
    E_KVON,  # it rises from zero again while delta > 0: they load again
    E_DUP,  # delta rises through zero while the force is positive: they load again
    E_PCREST,  # crest of the Kelvin-Voigt force (a record)
) = range(16)
_NEV = 11
_TERMINAL = (True, False, True, True, True, True, True, True, False, False, False)
_DIRECTION = (0.0, -1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 0.0, -1.0, -1.0)
_FNONE, _FGAP, _FCREST, _FSTOP, _FARRIVE, _FLAND, _FSNAP, _FRELEASE, _FPULL = range(9)
_FKVOFF, _FKVON = 9, 10  # unloading and loading inside a Kelvin-Voigt contact
# the state change each terminal event fires (none for the records)
_FIRED_OF = (_FGAP, _FCREST, _FSTOP, _FARRIVE, _FLAND, _FSNAP, _FRELEASE, _FPULL, 0, 0, 0)
_FIRED_OF += (_FGAP, _FKVOFF, _FKVON, _FKVON, 0)
_NOISE = 1e-9  # a derivative below this fraction of its bound is rounding noise
_REC = 1e-13  # resolution of a record (crest of u, w or the force), relative to its value
_MODAL_COND = 1e5  # largest condition number of the contact's eigenvectors for its closed form
_MODAL_SPREAD = 1e-3  # smallest ratio of its slowest to fastest mode for its closed form
_RESONANT = 0.1  # a mode with |i w - lambda| below this fraction of |lambda| is integrated
# the cubic Hermite interpolant of g, g' on [0, h] lies within max(g(0), g(h)) + 4/27 h
# (max(g'(0), 0) + max(-g'(h), 0)): its value-basis is a convex weight, and the slope-basis
# x (1 - x)^2, x^2 (1 - x) peaks at 4/27 on [0, 1]
_HERMITE_BUMP = 4.0 / 27.0


def supports(inp: ExtendedInput) -> bool:
    """Whether the compiled kernel handles this batch.

    Parameters
    ----------
    inp : ExtendedInput
        The batch.

    Returns
    -------
    bool
        numba present and the contact law compiled (a ``code``).
    """
    if not HAVE_NUMBA:
        return False
    kind = inp.base.contact_kind
    return kind is None or getattr(kind, "code", 0) > 0


_N_ST = _dop.N_STAGES  # 12
_A = np.ascontiguousarray(_dop.A)
_AA = np.ascontiguousarray(_dop.A @ _dop.A)  # the Nystrom form's weights (:func:`_step`)
_B = np.ascontiguousarray(_dop.B)
_CC = np.ascontiguousarray(_dop.C)
_E3 = np.ascontiguousarray(_dop.E3)
_E5 = np.ascontiguousarray(_dop.E5)
_DD = np.ascontiguousarray(_dop.D)
# the integrated path's events: those of ``_NEV`` and the Kelvin-Voigt force's zero while
# pressed (``E_KVOFF``) or unloaded (``E_KVON``), both up-crossings as in the closed form
_NEVI = E_KVON + 1
_TERM = np.array(_TERMINAL + (True, True, True))
_DIR = np.array(_DIRECTION + (0.0, 1.0, 1.0))
_FIRED = np.array(_FIRED_OF, np.int64)
# the perforated film's coefficient tabulated: ``c(h) h^3`` on each of ``_SQ_S`` intervals an
# octave of ``h`` (equal in the mantissa of ``h = m 2^e``, ``1/2 <= m < 1``), a polynomial of
# degree ``_SQ_N - 1`` through its values at the Chebyshev points (built on the first visit,
# :func:`_sq_build`), for the octaves ``_SQ_E0 <= e < _SQ_E1`` (``4.5e-13 .. 0.06 m``)
_SQ_S = 16
_SQ_N = 11
_SQ_E0, _SQ_E1 = -40, -4
_SQ_NI = (_SQ_E1 - _SQ_E0) * _SQ_S
_SQ_B0 = (1022 + _SQ_E0) * _SQ_S  # the top 16 bits of h = 2^_SQ_E0 / 2: interval 0
assert _SQ_S == 16 and _SQ_N == 11  # _csq reads 4 bits of the mantissa, evaluates degree 10
# an interval is tabulated when its last Chebyshev coefficient is below this fraction of the
# value (the series converged to the evaluations' rounding; else the series is summed there)
_SQ_TAIL = 1e-15
_SQ_X = np.cos(np.pi * (np.arange(_SQ_N) + 0.5) / _SQ_N)  # the Chebyshev points on [-1, 1]
# Chebyshev coefficients from the values (the discrete cosine transform, c_0 halved) ...
_SQ_COS = (2.0 / _SQ_N) * np.cos(np.pi * np.outer(np.arange(_SQ_N), np.arange(_SQ_N) + 0.5) / _SQ_N)
_SQ_COS[0] *= 0.5
# ... and the monomial coefficients of each T_k (exact integers)
_SQ_MONO = np.zeros((_SQ_N, _SQ_N))
_SQ_MONO[0, 0] = _SQ_MONO[1, 1] = 1.0
for _k in range(2, _SQ_N):  # T_k = 2 x T_(k-1) - T_(k-2)
    _SQ_MONO[_k, 1:] = 2.0 * _SQ_MONO[_k - 1, :-1]
    _SQ_MONO[_k] -= _SQ_MONO[_k - 2]
# the parameters the table depends on (a case with other values builds its own)
_SQ_KEY = np.array([_MU, _LAMBDA, _RAREFIED, _PSHORT, _PLONG, _PPITCH, _PCELL, _PHOLE])

if HAVE_NUMBA:
    from numba.cpython.unsafe.tuple import tuple_setitem
    from numba.np.unsafe.ndarray import to_fixed_tuple

    from .. import contact as _contact
    from ..contact import NPACK
    from ..contact import compiled as _compiled_laws
    from ..fma import fma as _fma
    from .jit import cubic_max as _cubic_max
    from .jit import forcing_sincos as _lin_sc
    from .jit import halley_step as _halley_step
    from .jit import overflow_room as _overflow_room
    from .jit import phase_bounds as _lin_bounds
    from .jit import phase_coefficients as _lin_make
    from .jit import phase_derivatives_with as _lin_derivs_with
    from .jit import phase_state_with as _lin_eval_with
    from .jit import sincos_small as _sincos_small
    from .jit import unowned as _unowned

    law_force = _compiled_laws()
    _power_near = _contact.power_near  # compiled by the call above
    _power_far = _contact.power_far
    _power_ref_at = _contact.power_ref_at
    # the binomial series of (1 + x)^1.159 and its radius, and its anchors' table (ratios 2^-8
    # to 2^8, :func:`gswitch.contact.power_far`): a rarefied film's h^e near a step's start
    # (:func:`_film_ref`), a constant of the compiled code
    _FILM_SERIES = _contact.power_series(VEIJOLA[1])
    _FILM_TABLE = np.empty(_contact.POWER_TABLE)
    _contact.power_table(VEIJOLA[1], _FILM_SERIES, _FILM_TABLE, 0)

    @nb.extending.intrinsic
    def _float_bits(typingctx, x):
        """The IEEE-754 bits of a float as an int64 (a bit cast)."""

        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], context.get_value_type(nb.types.int64))

        return nb.types.int64(nb.types.float64), codegen

    @nb.extending.intrinsic
    def _address(typingctx, addr):
        """The address ``addr`` (an integer, ``ndarray.ctypes.data``) as a float64 pointer."""
        ptr = nb.types.CPointer(nb.types.float64)

        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], context.get_value_type(ptr))

        return ptr(addr), codegen

    # error_model="numpy": a float division by zero gives inf or nan as in C (and in scipy's
    # brentq, whose steps these are), never an exception inside a batch
    jit = nb.njit(cache=True, fastmath=False, nogil=True, error_model="numpy")
    # inlined into the callers (numba's IR): the hot helpers of the integrated step loop (the
    # stages' right-hand side, the events at each step), whose tuple arguments a call would copy,
    # and the closed-form search's small dispatchers (a call passes only the part of a phase it
    # needs)
    jit_inline = nb.njit(
        cache=True, fastmath=False, nogil=True, error_model="numpy", inline="always"
    )

    @jit
    def _forcing(fc):
        """The piece ``fc = (t0, c0, c1, S, C, w)`` as the tuple ``(t0, c0, c1, R, phi, w)`` of
        the integrated path, ``S sin(w x) + C cos(w x) = R sin(w x + phi)``: one sine a stage
        (a pure sine, ``C = 0``, is kept exactly: ``R = S``, ``phi = 0``)."""
        S = fc[3]
        C = fc[4]
        if C == 0.0:
            return (fc[0], fc[1], fc[2], S, 0.0, fc[5])
        return (fc[0], fc[1], fc[2], math.hypot(S, C), math.atan2(C, S), fc[5])

    @jit
    def _acc(fi, t):
        """Housing acceleration of the current forcing piece ``fi`` (:func:`_forcing`)."""
        x = t - fi[0]
        r = fi[1] + fi[2] * x
        if fi[3] != 0.0:
            r += fi[3] * math.sin(fi[5] * x + fi[4])
        return r

    @jit
    def _pforce(par, q, code, vm, u, v, w, wd):
        """Contact force [N] between the bodies: the law on ``delta = u - d - w``.

        ``code`` the branch of the integrated path: the law's code (its clamped force), 0 no
        force (in flight, or unloaded inside a Kelvin-Voigt contact), -1 a Kelvin-Voigt contact
        pressed: ``K delta + C delta'`` unclamped (its smooth branch: the clamp's kink and the
        surface ``delta = 0`` are events, never stepped across)."""
        if code == 0:
            return 0.0
        if code == -1:
            return par[_KKV] * (u - par[_D] - w) + par[_CKV] * (v - wd)
        return law_force(code, q, u - par[_D] - w, v - wd, vm)

    _mu_eff = jit(effective_viscosity)
    _mu_eff_p = jit(effective_viscosity_of_power)
    _perforated = jit(perforated_film)

    @jit
    def _clamped(g, u):
        """The gap ``g - u`` [m] kept within ``[H_FLOOR, H_CEIL] g`` (as the reference path)."""
        return min(max(g - u, H_FLOOR * g), H_CEIL * g)

    @jit
    def _csq_series(par, h):
        """A perforated film's coefficient [N s/m] at ``h`` [m] summed:
        :func:`gswitch.squeeze.perforated_film` with ``mu_eff(h)`` in the film and the continuum
        ``mu`` in the holes."""
        mu = par[_MU]
        if par[_RAREFIED] != 0.0:
            mu = _mu_eff(mu, par[_LAMBDA] / h)
        return _perforated(
            h, mu, par[_MU], par[_PSHORT], par[_PLONG], par[_PPITCH], par[_PCELL], par[_PHOLE]
        )

    @jit
    def _sq_key(par, sq):
        """Keep the table ``sq`` of a perforated film (:func:`_sq_build`) if it is this case's
        film, else empty it for this one."""
        if par[_PSHORT] == 0.0:
            return
        same = True
        for j in range(_SQ_KEY.shape[0]):
            if sq[_SQ_NI, j] != par[_SQ_KEY[j]]:
                same = False
        if not same:
            for i in range(_SQ_NI):
                sq[i, _SQ_N] = 0.0
            for j in range(_SQ_KEY.shape[0]):
                sq[_SQ_NI, j] = par[_SQ_KEY[j]]

    @jit
    def _sq_build(par, sq, i):
        """Interval ``i`` of a perforated film's table: ``c(h) h^3`` (:func:`_csq_series`) at
        the interval's Chebyshev points, their interpolating polynomial in the local variable
        ``x = 4 S (m - m_mid)`` in ``[-1, 1]`` (monomial coefficients into ``sq[i, :N]``);
        ``sq[i, N]`` 1 when tabulated, -1 when its last Chebyshev coefficient is above
        ``_SQ_TAIL`` of the value (the series is summed there)."""
        e = i // _SQ_S + _SQ_E0
        mid = 0.5 + ((i % _SQ_S) + 0.5) / (2 * _SQ_S)
        fv = np.empty(_SQ_N)
        dx = np.empty(_SQ_N)
        for j in range(_SQ_N):
            mj = mid + _SQ_X[j] / (4 * _SQ_S)  # rounded: the node is off by dx
            dx[j] = _SQ_X[j] - (mj - mid) * (4 * _SQ_S)
            hj = math.ldexp(mj, e)
            fv[j] = _csq_series(par, hj) * (hj * hj * hj)
        cheb = np.empty(_SQ_N)
        res = np.empty(_SQ_N)
        for sweep in range(2):
            # the transform of what a line through the middle node leaves (each coefficient's
            # rounding is then a small part of the value's, not an ulp of it)
            f0 = fv[_SQ_N // 2]
            slope = (fv[0] - fv[_SQ_N - 1]) / (_SQ_X[0] - _SQ_X[_SQ_N - 1])
            for j in range(_SQ_N):
                res[j] = (fv[j] - f0) - slope * _SQ_X[j]
            for k in range(_SQ_N):
                acc = 0.0
                for j in range(_SQ_N):
                    acc += _SQ_COS[k, j] * res[j]
                cheb[k] = acc
            for n in range(_SQ_N):
                acc = 0.0
                for k in range(n, _SQ_N):
                    acc += _SQ_MONO[k, n] * cheb[k]
                sq[i, n] = acc
            sq[i, 0] += f0
            sq[i, 1] += slope
            if sweep == 0:  # the values moved to the Chebyshev points by the slope
                for j in range(_SQ_N):
                    x = _SQ_X[j]
                    d = (_SQ_N - 1) * sq[i, _SQ_N - 1]
                    for n in range(_SQ_N - 2, 0, -1):
                        d = d * x + n * sq[i, n]
                    fv[j] += d * dx[j]
        sq[i, _SQ_N] = 1.0 if abs(cheb[_SQ_N - 1]) <= _SQ_TAIL * abs(f0) else -1.0

    @jit_inline
    def _csq_table(par, sq, h):
        """A perforated film's coefficient [N s/m] at ``h`` [m] from its table at address
        ``sq`` (:func:`_sq_build`; the series outside it, :func:`_csq_series`)."""
        # the interval from the bits of h > 0: its exponent and the mantissa's top 4 bits;
        # x = 4 S (m - m_mid) exactly from the 48 below
        b = _float_bits(h)
        i = (b >> 48) - _SQ_B0
        if 0 <= i < _SQ_NI:
            # the row through the pointer itself (an array made of it in every stage would be
            # reference-counted there)
            t = _address(sq)
            r = i * (_SQ_N + 1)
            if t[r + _SQ_N] == 0.0:
                _sq_build(par, nb.carray(t, (_SQ_NI + 1, _SQ_N + 1)), i)
            if t[r + _SQ_N] > 0.0:
                x = float((b & 0xFFFFFFFFFFFF) - 0x800000000000) * 7.105427357601002e-15
                # Estrin's scheme (a shorter chain of dependent operations than Horner's)
                x2 = x * x
                x4 = x2 * x2
                p0 = (t[r] + t[r + 1] * x) + (t[r + 2] + t[r + 3] * x) * x2
                p1 = (t[r + 4] + t[r + 5] * x) + (t[r + 6] + t[r + 7] * x) * x2
                p2 = (t[r + 8] + t[r + 9] * x) + t[r + 10] * x2
                return (p0 + (p1 + p2 * x4) * x4) / (h * h * h)
        return _csq_series(par, h)

    @jit_inline
    def _csq(par, sq, u):
        """Squeeze-film coefficient ``c(h) = G mu_eff(h) / h^3`` [N s/m], ``h = h0 - u`` (a
        perforated plate: :func:`gswitch.squeeze.perforated_film`, continuum ``mu`` in the
        holes, through the case's table of ``c h^3`` at address ``sq``, :func:`_csq_table`:
        an address, not an array, so nothing is reference-counted in the stages)."""
        if par[_HAS_SQ] == 0.0:
            return 0.0
        h = _clamped(par[_H0], u)
        if par[_PSHORT] != 0.0:
            return _csq_table(par, sq, h)
        mu = par[_MU]
        if par[_RAREFIED] != 0.0:
            mu = _mu_eff(mu, par[_LAMBDA] / h)
        return par[_G] * mu / (h * h * h)

    @jit_inline
    def _film_ref(par, u):
        """The reference of :func:`_csq_near` at a step's start ``u`` [m]: ``(h, 1 / h,
        h^e, h^e c_1, ..., h^e c_10)`` of :func:`gswitch.contact.power_ref_at` for a rarefied
        plain film (``e = 1.159``, Veijola's exponent), NaN ``1 / h`` otherwise (never used)."""
        if par[_HAS_SQ] == 0.0 or par[_PSHORT] != 0.0 or par[_RAREFIED] == 0.0:
            return math.nan, _power_ref_at(math.nan, 0.0, _FILM_SERIES)
        h = _clamped(par[_H0], u)
        return h, _power_ref_at(h, h ** VEIJOLA[1], _FILM_SERIES)

    @jit_inline
    def _csq_near(par, sq, u, hs, ref):
        """:func:`_csq` at a stage ``u`` [m] of a step that starts at the film thickness
        ``hs`` with the reference ``ref`` (:func:`_film_ref`): a rarefied plain film's ``mu_eff
        = mu h^e / (h^e + b)`` (:func:`gswitch.squeeze.effective_viscosity_of_power`) with
        ``h^e = hs^e (1 + x)^e``, ``x = (h - hs) / hs``, by its binomial series
        (:func:`gswitch.contact.power_near`: within a few ulp of ``hs^e (h / hs)^e`` where
        ``|x|`` is inside the series' radius, 0.061; a stage's film moves by ``~|u'| h`` of a
        ~1 um film, a few nm pressed; beyond it ``hs^e (h / hs)^e`` by the anchors' table
        ``_FILM_TABLE``, :func:`gswitch.contact.power_far`, within ~3 ulp, for ratios ``h / hs``
        from 2^-8 to 2^8: the ratio itself, ``h (1 / hs)``, not ``1 + x``, which loses ``x``'s
        digits as the film thins far) instead of a ``pow`` a stage; past the table, and every
        other film, :func:`_csq` itself."""
        if not math.isnan(ref[0]):
            h = _clamped(par[_H0], u)
            x = (h - hs) * ref[0]
            if abs(x) <= _FILM_SERIES[0]:
                p = _power_near(h, x, ref, _FILM_SERIES, _FILM_TABLE, 0, False)
            else:
                p = _power_far(h * ref[0], ref[1], _FILM_SERIES, _FILM_TABLE, 0)
            if p == p:
                return par[_G] * _mu_eff_p(par[_MU], p, par[_VB]) / (h * h * h)
        return _csq(par, sq, u)

    @jit
    def _fbias(par, u):
        """Electrostatic attraction ``q / (g - u)^2`` [N]."""
        if par[_HAS_B] == 0.0:
            return 0.0
        h = _clamped(par[_BG], u)
        return par[_BQ] / (h * h)

    @jit_inline
    def _mforce_c(par, cf, a, u, v, P):
        """Net force on the moving contact [N] except the stop/latch reaction, the film's
        coefficient ``cf`` [N s/m] and the housing's acceleration ``a`` [m/s^2] given."""
        # the terms of the stage's velocity last (a stage's velocity comes last on its
        # chain: the rest is summed while it is computed)
        f = par[_GAIN] * par[_M] * a - par[_F0] - par[_K] * u + _fbias(par, u)
        return _fma(-(par[_C] + cf), v, f) - P

    @jit_inline
    def _mforce(par, sq, a, u, v, P):
        """Net force on the moving contact [N] except the stop/latch reaction."""
        return _mforce_c(par, _csq(par, sq, u), a, u, v, P)

    @jit_inline
    def _rhs_ac(par, q, code, vm, held, a, cf, u, v, w, wd):
        """The right-hand side at ``(u, u', w, w')`` with the housing's acceleration ``a``
        [m/s^2] and the film's coefficient ``cf`` [N s/m] given (:func:`_rhs4`, and the step's
        stages, which take both from the step's start)."""
        P = _pforce(par, q, code, vm, u, v, w, wd)
        du = 0.0
        dv = 0.0
        if not held:
            du = v
            dv = _mforce_c(par, cf, a, u, v, P) * par[_IM]
        if par[_HAS_E] != 0.0:
            fe = par[_GE] * par[_ME] * a - par[_KE] * w
            return du, dv, wd, (_fma(-par[_CE], wd, fe) + P) * par[_IME]
        return du, dv, 0.0, 0.0

    @jit_inline
    def _rhs4(par, sq, q, code, vm, held, fi, t, u, v, w, wd):
        """The right-hand side at ``(t, u, u', w, w')``: scalars in, a tuple out (no array in
        the stages' loop); ``fi`` the piece's forcing (:func:`_forcing`)."""
        return _rhs_ac(par, q, code, vm, held, _acc(fi, t), _csq(par, sq, u), u, v, w, wd)

    @jit_inline
    def _step_ref(par, fi, t, u):
        """What a step's stages take from its start ``(t, u)``: the time into the forcing
        piece ``xs``, the sine and cosine of its phase there (:func:`_rhs_near`) and the film's
        reference (:func:`_film_ref`): ``(xs, s0, c0, hs, fref)``."""
        xs = t - fi[0]
        s0 = 0.0
        c0 = 0.0
        if fi[3] != 0.0:
            th = fi[5] * xs + fi[4]
            s0 = math.sin(th)
            c0 = math.cos(th)
        hs, fref = _film_ref(par, u)
        return xs, s0, c0, hs, fref

    @jit_inline
    def _rhs_near(par, sq, q, code, vm, held, fi, sr, ch, u, v, w, wd):
        """:func:`_rhs4` at a stage ``ch = c h`` [s] after a step's start, from its references
        ``sr`` (:func:`_step_ref`): the forcing's phase rotated by the small angle ``w ch``
        (``sin(th + w ch) = s0 cos(w ch) + c0 sin(w ch)``, :func:`gswitch.engine.jit.
        sincos_small`) and the film's coefficient about the start (:func:`_csq_near`): no sine
        nor power a stage."""
        xs, s0, c0, hs, fref = sr
        acc = fi[1] + fi[2] * (xs + ch)
        if fi[3] != 0.0:
            sx, cx = _sincos_small(fi[5] * ch)
            acc += fi[3] * (s0 * cx + c0 * sx)
        cf = _csq_near(par, sq, u, hs, fref)
        return _rhs_ac(par, q, code, vm, held, acc, cf, u, v, w, wd)

    @jit
    def _rhs(par, sq, q, code, vm, held, fi, t, y, out):
        """:func:`_rhs4` on the state array ``y`` into ``out``."""
        r = _rhs4(par, sq, q, code, vm, held, fi, t, y[0], y[1], y[2], y[3])
        out[0] = r[0]
        out[1] = r[1]
        out[2] = r[2]
        out[3] = r[3]

    @jit_inline
    def _gstate(kind, par, inside, u, v, w, wd):
        """Value of an event function of the state alone (every kind but the release, the pull
        and the force's rate) at ``(u, u', w, w')``; inlined into the step loop."""
        if kind == E_GAP:
            eg = EPS_GAP * par[_D]
            return u - par[_D] - w + (eg if inside else -eg)
        if kind == E_CREST:
            return v
        if kind == E_STOP:
            return u + EPS_STOP
        if kind == E_ARRIVE:
            return u - par[_LPOS] - EPS_GAP * par[_LPOS]
        if kind == E_LAND:
            return u - par[_LPOS] + EPS_GAP * par[_LPOS]
        if kind == E_SNAP:
            return u - par[_USNAP]
        if kind == E_WCREST:
            return wd
        return v - wd  # E_DCREST

    @jit_inline
    def _gkv(kind, par, u, v, w, wd):
        """The Kelvin-Voigt force's zero as an event, ``+/- (K delta + C delta') - EPS_GAP K
        d`` (``E_KVON`` +, ``E_KVOFF`` -), at ``(u, u', w, w')``; inlined into the step loop
        (an array argument of a call is reference-counted at every step)."""
        r = par[_KKV] * (u - par[_D] - w) + par[_CKV] * (v - wd)
        return (r if kind == E_KVON else -r) - EPS_GAP * par[_KKV] * par[_D]

    @jit
    def _event(kind, par, sq, q, code, vm, inside, uh, held, fi, t, y, tmp):
        """Value of event function ``kind`` at ``(t, y)`` (zero on the event surface)."""
        if kind == E_RELEASE or kind == E_PULL:
            P = _pforce(par, q, code, vm, uh, 0.0, y[2], y[3])
            r = _mforce(par, sq, _acc(fi, t), uh, 0.0, P)
            return r if kind == E_RELEASE else r + par[_LREL]
        if kind == E_KVON or kind == E_KVOFF:
            return _gkv(kind, par, y[0], y[1], y[2], y[3])
        if kind != E_PDOT:
            return _gstate(kind, par, inside, y[0], y[1], y[2], y[3])
        # E_PDOT: rate of the contact force, dP/dt = P_delta delta' + P_rate delta''
        if _pforce(par, q, code, vm, y[0], y[1], y[2], y[3]) <= 0.0:
            return -1e-300
        _rhs(par, sq, q, code, vm, held, fi, t, y, tmp)
        return _pdot(par, q, code, vm, y[0], y[1], y[2], y[3], tmp[0], tmp[1], tmp[2], tmp[3])

    @jit_inline
    def _pdot(par, q, code, vm, u, v, w, wd, f0, f1, f2, f3):
        """The rate of the contact force at the state ``(u, u', w, w')`` whose derivative is
        ``f0 .. f3`` (the event :data:`E_PDOT`; the step's last stage when it ends a step)."""
        pen = u - par[_D] - w
        rate = v - wd
        P = _pforce(par, q, code, vm, u, v, w, wd)
        if P <= 0.0:
            return -1e-300
        if code == 1 or code == -1:  # Kelvin-Voigt: the gradient is (K, C) wherever P > 0
            gu = par[_KKV]
            gv = par[_CKV]
        else:
            # differences on delta and delta' themselves: a step taken on u is lost in its
            # rounding just after entry (delta ~ 1e-15 d), and a crest there was missed
            dl = 1e-7 * max(abs(pen), 1e-300)
            dv = 1e-7 * max(max(abs(rate), abs(vm)), 1e-300)
            if pen > dl:
                gu = (
                    law_force(code, q, pen + dl, rate, vm) - law_force(code, q, pen - dl, rate, vm)
                ) / (2 * dl)
            else:  # forward: the step would leave the contact
                gu = (law_force(code, q, pen + dl, rate, vm) - P) / dl
            gv = (
                law_force(code, q, pen, rate + dv, vm) - law_force(code, q, pen, rate - dv, vm)
            ) / (2 * dv)
        return gu * f0 + gv * f1 - gu * f2 - gv * f3

    @jit_inline
    def _dense_eval(F, y_old, t_old, h, t, out):
        """DOP853's 7th-order dense output at ``t`` (scipy's ``Dop853DenseOutput``)."""
        x = (t - t_old) / h
        for k in range(4):
            acc = 0.0
            for i in range(7):
                acc += F[6 - i, k]
                if i % 2 == 0:
                    acc *= x
                else:
                    acc *= 1.0 - x
            out[k] = acc + y_old[k]

    @jit
    def _stages(par, sq, q, code, vm, held, fi, t, h, y, K, ytmp, s0, s1):
        """Stages ``s0 .. s1 - 1`` of DOP853's tableau from ``(t, y)`` over ``h`` into ``K``
        (the right-hand side as the step's, :func:`_rhs_near`)."""
        sr = _step_ref(par, fi, t, y[0])
        for s in range(s0, s1):
            for k in range(4):
                acc = 0.0
                for j in range(s):
                    acc += K[j, k] * _A[s, j]
                ytmp[k] = y[k] + acc * h
            r = _rhs_near(
                par, sq, q, code, vm, held, fi, sr, _CC[s] * h, ytmp[0], ytmp[1], ytmp[2], ytmp[3]
            )
            K[s, 0] = r[0]
            K[s, 1] = r[1]
            K[s, 2] = r[2]
            K[s, 3] = r[3]

    @jit
    def _dense_build(par, sq, q, code, vm, held, fi, t_old, h, y_old, y_new, f_new, K, F, ytmp):
        """The extra stages and the coefficients ``F`` of the dense output of the last step."""
        _stages(par, sq, q, code, vm, held, fi, t_old, h, y_old, K, ytmp, _N_ST + 1, 16)
        for k in range(4):
            dy = y_new[k] - y_old[k]
            F[0, k] = dy
            F[1, k] = h * K[0, k] - dy
            F[2, k] = 2.0 * dy - h * (f_new[k] + K[0, k])
            for r in range(4):
                acc = 0.0
                for j in range(16):
                    acc += _DD[r, j] * K[j, k]
                F[3 + r, k] = h * acc

    @jit_inline
    def _ev_at(kind, ctx, dense, t, ys, tmp):
        """Event ``kind`` at ``t`` on the step's dense output; ``ctx = (par, sq, q, code,
        vm, inside, uh, held, fi)``, ``dense = (F, y_old, t_old, h, scratch)`` (``scratch``:
        8 floats of the root search's own, :func:`_brent`)."""
        par, sq, q, code, vm, inside, uh, held, fi = ctx
        F, y_old, t_old, h, _ = dense
        _dense_eval(F, y_old, t_old, h, t, ys)
        if kind == E_RELEASE or kind == E_PULL or kind == E_PDOT:
            return _event(kind, par, sq, q, code, vm, inside, uh, held, fi, t, ys, tmp)
        if kind == E_KVON or kind == E_KVOFF:
            return _gkv(kind, par, ys[0], ys[1], ys[2], ys[3])
        return _gstate(kind, par, inside, ys[0], ys[1], ys[2], ys[3])

    @jit
    def _brent(kind, ctx, dense, a, b, fa, fb):
        """Root of an event on the dense output in ``[a, b]`` (Brent, scipy's ``brentq`` with
        ``xtol = rtol = 4 eps``, as ``solve_ivp``); ``ctx``, ``dense`` as :func:`_ev_at` (its
        state and right-hand side in ``dense``'s scratch: nothing allocated a root)."""
        ys = dense[4][:4]
        tmp = dense[4][4:]
        xtol = 4.0 * 2.220446049250313e-16
        rtol = xtol
        xpre = a
        xcur = b
        fpre = fa
        fcur = fb
        xblk = 0.0
        fblk = 0.0
        spre = 0.0
        scur = 0.0
        if fpre == 0.0:
            return xpre
        if fcur == 0.0:
            return xcur
        for _ in range(100):
            if fpre != 0.0 and fcur != 0.0 and (fpre < 0.0) != (fcur < 0.0):
                xblk = xpre
                fblk = fpre
                spre = xcur - xpre
                scur = spre
            if abs(fblk) < abs(fcur):
                xpre = xcur
                xcur = xblk
                xblk = xpre
                fpre = fcur
                fcur = fblk
                fblk = fpre
            delta = (xtol + rtol * abs(xcur)) / 2.0
            sbis = (xblk - xcur) / 2.0
            if fcur == 0.0 or abs(sbis) < delta:
                return xcur
            if abs(spre) > delta and abs(fcur) < abs(fpre):
                # C's brentq lets a zero denominator give inf (then it bisects); compiled
                # Python raises, so a zero denominator bisects here explicitly
                stry = math.inf
                if xpre == xblk:
                    stry = -fcur * (xcur - xpre) / (fcur - fpre)
                elif xpre != xcur:
                    dpre = (fpre - fcur) / (xpre - xcur)
                    dblk = (fblk - fcur) / (xblk - xcur)
                    den = dblk * dpre * (fblk - fpre)
                    if den != 0.0:
                        stry = -fcur * (fblk * dblk - fpre * dpre) / den
                if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                    spre = scur
                    scur = stry
                else:
                    spre = sbis
                    scur = sbis
            else:
                spre = sbis
                scur = sbis
            xpre = xcur
            fpre = fcur
            if abs(scur) > delta:
                xcur += scur
            else:
                xcur += delta if sbis > 0 else -delta
            fcur = _ev_at(kind, ctx, dense, xcur, ys, tmp)
        return xcur

    @jit
    def _graw(kind, Du, Dw, gp, n):
        """``n``-th derivative of the event function ``kind`` of a closed-form phase from the
        derivatives ``Du``, ``Dw`` of ``u`` and ``w`` (``gp = (d, lpos, K, C)``: the gap, the
        latch position, the Kelvin-Voigt law). Scalars and tuples only: an array argument would
        be reference-counted at every call."""
        d, lpos, K, C = gp
        first = n == 0
        if kind == E_GAP or kind == E_GAPIN or kind == E_DUP:  # delta -/+ eps, delta
            r = Du[n] - Dw[n]
            if first:
                r -= d
                if kind == E_GAP:
                    r -= EPS_GAP * d
                elif kind == E_GAPIN:
                    r += EPS_GAP * d
            return r
        if kind == E_KVON or kind == E_KVOFF:  # +/- (K delta + C delta')
            r = K * (Du[n] - Dw[n] - (d if first else 0.0)) + C * (Du[n + 1] - Dw[n + 1])
            return r if kind == E_KVON else -r
        if kind == E_PCREST:  # K delta' + C delta''
            return K * (Du[n + 1] - Dw[n + 1]) + C * (Du[n + 2] - Dw[n + 2])
        if kind == E_CREST:
            return Du[n + 1]
        if kind == E_WCREST:
            return Dw[n + 1]
        r = Du[n]
        if first:
            if kind == E_STOP:
                r += EPS_STOP
            elif kind == E_ARRIVE:
                r -= lpos + EPS_GAP * lpos
            elif kind == E_LAND:
                r -= lpos - EPS_GAP * lpos
        return r

    @jit
    def _braw(kind, Bu, Bw, gp, n):
        """Bound of ``|g^(n)|`` (n >= 1) over the interval of the bounds ``Bu``, ``Bw``."""
        K = gp[2]
        C = gp[3]
        if kind == E_GAP or kind == E_GAPIN or kind == E_DUP:
            return Bu[n] + Bw[n]
        if kind == E_KVON or kind == E_KVOFF:
            return K * (Bu[n] + Bw[n]) + C * (Bu[n + 1] + Bw[n + 1])
        if kind == E_PCREST:
            return K * (Bu[n + 1] + Bw[n + 1]) + C * (Bu[n + 2] + Bw[n + 2])
        if kind == E_CREST:
            return Bu[n + 1]
        if kind == E_WCREST:
            return Bw[n + 1]
        return Bu[n]

    @jit
    def _hermite_cap(ga, pa, gb, pb, h):
        """``>= max H`` over ``[0, h]``, ``H`` the cubic Hermite interpolant of ``g, g'`` (``ga,
        pa`` at 0, ``gb, pb`` at ``h``): ``max(ga, gb) + 4/27 h (max(pa, 0) + max(-pb, 0))``
        (``_HERMITE_BUMP``), no square root."""
        return max(ga, gb) + _HERMITE_BUMP * h * (max(pa, 0.0) + max(-pb, 0.0))

    @jit
    def _classify(G0, G1, G2, H0, H1, H2, M4, M5, h):
        """Up-crossings of ``g`` on ``[a, b]`` from ``g, g', g''`` at the ends and the bounds
        ``M4 >= |g|``, ``M5 >= |g'|``: 0 none (proven), 1 exactly one (proven), 2 not
        proven. The cubic Hermite interpolant ``H`` of ``g, g'`` satisfies ``|g - H| <= M4 h^4 /
        384`` (and that of ``g', g''`` the same with ``M5``)."""
        if M4 == 0.0 and M5 == 0.0 and G0 == 0.0 and G1 == 0.0 and H0 == 0.0 and H1 == 0.0:
            return 0  # identically zero (a body at rest): never crosses
        h4 = h * h * h * h / 384.0
        r4 = M4 * h4
        r5 = M5 * h4
        # each test first on a cheap bound of the interpolant's extreme (:func:`_hermite_cap`),
        # then, where that does not decide, on the extreme itself: the same decisions
        if _hermite_cap(G0, G1, H0, H1, h) + r4 < 0.0:
            return 0  # below zero throughout
        if -_hermite_cap(-G0, -G1, -H0, -H1, h) - r4 > 0.0:
            return 0  # above zero throughout
        if _hermite_cap(G1, G2, H1, H2, h) + r5 < 0.0:
            return 0  # decreasing throughout
        if -_hermite_cap(-G1, -G2, -H1, -H2, h) - r5 > 0.0:
            return 1 if (G0 < 0.0 and H0 >= 0.0) else 0
        hmax, _ = _cubic_max(G0, G1, H0, H1, h)
        if hmax + r4 < 0.0:
            return 0  # below zero throughout
        hmin = -_cubic_max(-G0, -G1, -H0, -H1, h)[0]
        if hmin - r4 > 0.0:
            return 0  # above zero throughout
        dmax, _ = _cubic_max(G1, G2, H1, H2, h)
        if dmax + r5 < 0.0:
            return 0  # decreasing throughout
        dmin = -_cubic_max(-G1, -G2, -H1, -H2, h)[0]
        if dmin - r5 > 0.0:  # increasing throughout: one up-crossing iff the ends straddle 0
            return 1 if (G0 < 0.0 and H0 >= 0.0) else 0
        return 2

    @jit
    def _shift(fc, ts):
        """The forcing piece ``fc`` as seen from ``ts``: ``a(ts + tau) = a0 + a1 tau + S sin w
        tau + C cos w tau``; returns ``(a0, a1, S, C, w)``."""
        dlt = ts - fc[0]
        ww = fc[5]
        sw0 = math.sin(ww * dlt)
        cw0 = math.cos(ww * dlt)
        a0 = fc[1] + fc[2] * dlt
        S = fc[3] * cw0 - fc[4] * sw0
        C = fc[3] * sw0 + fc[4] * cw0
        return a0, fc[2], S, C, ww

    @jit_inline
    def _free_phase(par, fc, ts, y):
        """The two uncoupled bodies from ``ts`` on: the phase coefficients of :mod:`.jit`."""
        a0, a1, S, C, ww = _shift(fc, ts)
        m = par[_M]
        me = par[_ME]
        g = par[_GAIN]
        ge = par[_GE]
        Pu = _lin_make(
            y[0], y[1], par[_C] / (2 * m), par[_K] / m, g * a0 - par[_F0] / m, g * a1, g * S,
            g * C, ww,
        )  # fmt: skip
        Pw = _lin_make(
            y[2], y[3], par[_CE] / (2 * me), par[_KE] / me, ge * a0, ge * a1, ge * S, ge * C, ww
        )
        return Pu, Pw

    @jit
    def _static(par, f1, f3):
        """The ramp's particular solution ``x_p = X0 + X1 tau`` of the pressed pair, in real
        arithmetic: ``A X1 = -b1``, ``A X0 = X1 - b0`` (rows 0, 2: the velocities; rows 1, 3
        times the masses: ``[[-(k + K), K], [K, -(k_e + K)]]``, determinant ``k k_e + K (k +
        k_e)``, no cancellation). Returns ``(X0u, X0w, X1u, X1w)`` (the velocities are ``X0v =
        X1u``, ``X0wd = X1w``). Kept out of the modes: the static offsets (the gap term ``K d``)
        would cancel there to ``cond V`` ulps of the gap."""
        m = par[_M]
        me = par[_ME]
        k = par[_K]
        ke = par[_KE]
        K = par[_KKV]
        C = par[_CKV]
        det = k * ke + K * (k + ke)
        # X1: x1 = x3 = 0, right-hand side -b1
        s1 = -m * f1[1]
        s3 = -me * f3[1]
        X1u = (-(ke + K) * s1 - K * s3) / det
        X1w = (-K * s1 - (k + K) * s3) / det
        # X0: velocities X1u, X1w, right-hand side X1 - b0
        s1 = -m * f1[0] + (par[_C] + C) * X1u - C * X1w
        s3 = -me * f3[0] - C * X1u + (par[_CE] + C) * X1w
        X0u = (-(ke + K) * s1 - K * s3) / det
        X0w = (-K * s1 - (k + K) * s3) / det
        return X0u, X0w, X1u, X1w

    @jit
    def _mode(lam, Vr, yr, f1, f3, w):
        """Mode ``z' = lam z + beta(tau)`` of the coupled pair about the ramp's particular
        solution, ``z(0) = Vr . yr`` (``Vr``: a row of ``V^-1``, ``yr = y - x_p(0)``), ``beta =
        Vr[1] f_u + Vr[3] f_w`` with ``f = (bs, bc)`` the sinusoid ``bs sin w tau + bc cos w
        tau`` of the two velocity rows. Returns ``(ok, h, qp, qm)``: ``z = h e^(lam tau) + qp
        e^(i w tau) + qm e^(-i w tau)``; not ok near resonance (``|i w - lam| < _RESONANT
        |lam|``)."""
        bs = Vr[1] * f1[2] + Vr[3] * f3[2]
        bc = Vr[1] * f1[3] + Vr[3] * f3[3]
        qp = 0j
        qm = 0j
        ok = True
        if bs != 0.0 or bc != 0.0:
            dp = 1j * w - lam
            dm = -1j * w - lam
            if min(abs(dp), abs(dm)) < _RESONANT * abs(lam):
                ok = False
            qp = 0.5 * (bc - 1j * bs) / dp
            qm = 0.5 * (bc + 1j * bs) / dm
        z0 = Vr[0] * yr[0] + Vr[1] * yr[1] + Vr[2] * yr[2] + Vr[3] * yr[3]
        return ok, z0 - qp - qm, qp, qm

    @jit_inline
    def _modal_phase(MD, par, fc, ts, y):
        """The pair pressed together by a Kelvin-Voigt contact from ``ts`` on, in modal form.

        ``x' = A x + b(tau)`` with ``A = V diag(lam) V^-1`` (the eigenpairs ``MD = (lam, V[0],
        V[2], V^-1 rows)`` of the case, see :func:`_modes`): about the ramp's particular
        solution (:func:`_static`) each mode is a first-order response to the piece's
        sinusoid, and ``u = Re sum V[0, i] z_i``, ``w = Re sum V[2, i] z_i``. Returns ``(ok,
        M)``, ``M = ((lam, au, aw, pu, pw, w), (mag, w, pw))``: ``u = Re sum au_i e^(lam_i
        tau) + X0 + X1 tau + As sin w tau + Ac cos w tau`` with ``pu = (X0, X1, As, Ac)`` (and
        ``w`` the same with ``aw, pw``), ``mag`` the magnitudes of the bounds."""
        lam, V0, V2, R0, R1, R2, R3 = MD
        a0, a1, S, C, ww = _shift(fc, ts)
        m = par[_M]
        me = par[_ME]
        g = par[_GAIN]
        ge = par[_GE]
        kd = par[_KKV] * par[_D]
        f1 = (g * a0 - par[_F0] / m + kd / m, g * a1, g * S, g * C)
        f3 = (ge * a0 - kd / me, ge * a1, ge * S, ge * C)
        X0u, X0w, X1u, X1w = _static(par, f1, f3)
        yr = (y[0] - X0u, y[1] - X1u, y[2] - X0w, y[3] - X1w)
        ok0, h0, qp0, qm0 = _mode(lam[0], R0, yr, f1, f3, ww)
        ok1, h1, qp1, qm1 = _mode(lam[1], R1, yr, f1, f3, ww)
        ok2, h2, qp2, qm2 = _mode(lam[2], R2, yr, f1, f3, ww)
        ok3, h3, qp3, qm3 = _mode(lam[3], R3, yr, f1, f3, ww)
        au = (V0[0] * h0, V0[1] * h1, V0[2] * h2, V0[3] * h3)
        aw = (V2[0] * h0, V2[1] * h1, V2[2] * h2, V2[3] * h3)
        zpu = V0[0] * qp0 + V0[1] * qp1 + V0[2] * qp2 + V0[3] * qp3
        zpw = V2[0] * qp0 + V2[1] * qp1 + V2[2] * qp2 + V2[3] * qp3
        zmu = V0[0] * qm0 + V0[1] * qm1 + V0[2] * qm2 + V0[3] * qm3
        zmw = V2[0] * qm0 + V2[1] * qm1 + V2[2] * qm2 + V2[3] * qm3
        pu = (X0u, X1u, -(zpu - zmu).imag, (zpu + zmu).real)
        pw = (X0w, X1w, -(zpw - zmw).imag, (zpw + zmw).real)
        # the magnitudes the bounds take (computed once a phase, not once an interval)
        mag = (
            (abs(lam[0]), abs(lam[1]), abs(lam[2]), abs(lam[3])),
            (abs(au[0]), abs(au[1]), abs(au[2]), abs(au[3])),
            (abs(aw[0]), abs(aw[1]), abs(aw[2]), abs(aw[3])),
            (lam[0].real, lam[1].real, lam[2].real, lam[3].real),
            (math.hypot(pu[2], pu[3]), math.hypot(pw[2], pw[3]), abs(pu[1]), abs(pw[1])),
        )
        # two complex-conjugate pairs of modes (as numpy.linalg.eig returns them, next to each
        # other and exactly conjugate): Re(a0 E0 lam0^n + a1 conj(E0 lam0^n)) = Re((a0 +
        # conj a1) E0 lam0^n), whatever a1 (Re z = Re conj z), so each pair is one mode of the
        # coefficient a0 + conj(a1) -- half the products of an evaluation
        pairs = lam[1] == lam[0].conjugate() and lam[3] == lam[2].conjugate()
        cu = (au[0] + au[1].conjugate(), au[2] + au[3].conjugate())
        cv = (aw[0] + aw[1].conjugate(), aw[2] + aw[3].conjugate())
        # what an evaluation takes, and what the bounds take: a call passes only its part
        M = ((lam, au, aw, pu, pw, ww, (pairs, cu, cv)), (mag, ww, pw))
        return ok0 and ok1 and ok2 and ok3, M

    @jit
    def _mul4(x, y):
        """Element-wise product of two 4-tuples (the four modes)."""
        return (x[0] * y[0], x[1] * y[1], x[2] * y[2], x[3] * y[3])

    @jit
    def _msum(a, lam, E, p, w, tau, sw, cw):
        """``x^(n)`` for n = 0..5 (6, 7: not used, zero) of ``x = Re sum a_i e^(lam_i tau) + X0
        + X1 tau + As sin + Ac cos`` (``E_i = e^(lam_i tau)``, ``p = (X0, X1, As, Ac)``)."""
        t = _mul4(a, E)
        s0 = p[2] * sw + p[3] * cw  # the sinusoid's even derivatives, then its odd ones
        s1 = w * (p[2] * cw - p[3] * sw)
        w2 = -w * w
        d = (p[0] + p[1] * tau, p[1], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # the ramp's part
        for n in range(6):
            r = (t[0] + t[1] + t[2] + t[3]).real + (s0 if n % 2 == 0 else s1)
            d = tuple_setitem(d, n, d[n] + r)
            t = _mul4(t, lam)
            if n % 2 == 0:
                s0 *= w2
            else:
                s1 *= w2
        return d

    @jit
    def _msum2(c, lam, E0, E2, p, w, tau, sw, cw):
        """:func:`_msum` for two conjugate pairs of modes, each one mode of the coefficient
        ``c_j = a_(2j) + conj(a_(2j+1))`` (``x = Re sum_j c_j e^(lam_(2j) tau) + ...``)."""
        t0 = c[0] * E0
        t2 = c[1] * E2
        l0 = lam[0]
        l2 = lam[2]
        s0 = p[2] * sw + p[3] * cw
        s1 = w * (p[2] * cw - p[3] * sw)
        w2 = -w * w
        d = (p[0] + p[1] * tau, p[1], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        for n in range(6):
            r = t0.real + t2.real + (s0 if n % 2 == 0 else s1)
            d = tuple_setitem(d, n, d[n] + r)
            t0 = t0 * l0
            t2 = t2 * l2
            if n % 2 == 0:
                s0 *= w2
            else:
                s1 *= w2
        return d

    @jit
    def _mbound(am, lm, ea, amp, x1, w):
        """``B[n] >= max |x^(n)|`` (n = 1..7) over an interval: ``sum |a_i| |lam_i|^n e^(Re
        lam_i t*) + [n = 1] |X1| + |(As, Ac)| w^n`` (``am = |a|``, ``lm = |lam|``, ``amp = |(As,
        Ac)|``, ``x1 = |X1|``, ``ea_i = e^(Re lam_i t*)``, ``t*`` the end where the mode is
        largest); 14 floats as :func:`.jit.phase_bounds`."""
        c = _mul4(am, ea)
        b = (0.0, x1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        for n in range(1, 8):
            c = _mul4(c, lm)
            amp *= w
            b = tuple_setitem(b, n, b[n] + c[0] + c[1] + c[2] + c[3] + amp)
        return b

    @jit
    def _free_derivs(Pu, Pw, tau):
        """``(Du, Dw)`` of the two free bodies (:func:`_ph_derivs`); one ``sin, cos`` of the
        forcing's phase for both (the same piece drives them: :func:`_free_phase` gives both
        its ``w``)."""
        sw, cw = _lin_sc(Pu[6], tau)
        return _lin_derivs_with(Pu, tau, sw, cw)[0], _lin_derivs_with(Pw, tau, sw, cw)[0]

    @jit
    def _modal_derivs(Md, tau):
        """``(Du, Dw)`` of the pressed pair, ``Md`` the first part of :func:`_modal_phase`'s
        ``M`` (:func:`_ph_derivs`)."""
        lam, au, aw, pu, pw, w, pc = Md
        sw = math.sin(w * tau)
        cw = math.cos(w * tau)
        if pc[0]:  # two conjugate pairs: one mode each (:func:`_modal_phase`)
            E0 = cmath.exp(lam[0] * tau)
            E2 = cmath.exp(lam[2] * tau)
            return (
                _msum2(pc[1], lam, E0, E2, pu, w, tau, sw, cw),
                _msum2(pc[2], lam, E0, E2, pw, w, tau, sw, cw),
            )
        # a complex-conjugate pair of modes (as numpy.linalg.eig returns them, next to each
        # other and exactly conjugate): one exponential, the other its conjugate (exactly, as
        # exp(x) (cos y, sin y) with sin odd)
        E0 = cmath.exp(lam[0] * tau)
        E1 = E0.conjugate() if lam[1] == lam[0].conjugate() else cmath.exp(lam[1] * tau)
        E2 = cmath.exp(lam[2] * tau)
        E3 = E2.conjugate() if lam[3] == lam[2].conjugate() else cmath.exp(lam[3] * tau)
        E = (E0, E1, E2, E3)
        return _msum(au, lam, E, pu, w, tau, sw, cw), _msum(aw, lam, E, pw, w, tau, sw, cw)

    @jit_inline
    def _ph_derivs(ph, tau):
        """``(Du, Dw)``: ``u^(n), w^(n)`` (n = 0..5 or 7) of the closed-form phase ``ph = (kind,
        Pu, Pw, M)`` at ``tau`` (kind 1: the two free bodies ``Pu, Pw``; 2: the pressed pair
        ``M`` of :func:`_modal_phase`). Inlined, so that the call below passes only the part
        of ``ph`` it needs (a tuple argument is passed element by element)."""
        if ph[0] == 1:
            return _free_derivs(ph[1], ph[2], tau)
        return _modal_derivs(ph[3][0], tau)

    @jit
    def _free_bounds(Pu, Pw, a, b):
        """``(Bu, Bw)`` of the two free bodies (:func:`_ph_bounds`)."""
        return _lin_bounds(Pu, a, b), _lin_bounds(Pw, a, b)

    @jit
    def _modal_bounds(Mb, a, b):
        """``(Bu, Bw)`` of the pressed pair, ``Mb`` the second part of :func:`_modal_phase`'s
        ``M`` (:func:`_ph_bounds`)."""
        mag, w, _ = Mb
        lm, am, bm, re, amp = mag
        r0, r1, r2, r3 = re
        e0 = math.exp(r0 * (a if r0 <= 0.0 else b))
        e2 = math.exp(r2 * (a if r2 <= 0.0 else b))
        ea = (
            e0,
            e0 if r1 == r0 else math.exp(r1 * (a if r1 <= 0.0 else b)),  # a pair: one decay
            e2,
            e2 if r3 == r2 else math.exp(r3 * (a if r3 <= 0.0 else b)),
        )
        return _mbound(am, lm, ea, amp[0], amp[2], w), _mbound(bm, lm, ea, amp[1], amp[3], w)

    @jit_inline
    def _ph_bounds(ph, a, b):
        """``(Bu, Bw)``: bounds of ``|u^(n)|, |w^(n)|`` (n = 1..7) over ``[a, b]`` (inlined as
        :func:`_ph_derivs`)."""
        if ph[0] == 1:
            return _free_bounds(ph[1], ph[2], a, b)
        return _modal_bounds(ph[3][1], a, b)

    @jit
    def _wpeak_form(ph):
        """The amplitudes :func:`_wpeak` takes, once a phase: ``(c, r, X0, X1, A)``, ``|w| <=
        sum c_i e^(r_i t*) + max |X0 + X1 tau| + A`` (``t*`` the end where the term is
        largest). The free electrode ``P``: its homogeneous part ``e^(-sig tau) (y0 cos + (B /
        beta) sin)`` is at most ``hypot(y0, B / beta) e^(-sig tau)`` (over-damped: the two
        real exponentials); the pressed pair: ``|aw_i| e^(Re lam_i tau)``, a conjugate pair's
        two terms as one. Infinite for the forms near resonance (their particular part is not
        split off)."""
        z = (0.0, 0.0, 0.0, 0.0)
        inf = ((math.inf, 0.0, 0.0, 0.0), z, 0.0, 0.0, 0.0)
        if ph[0] == 1:
            P = ph[2]
            if P[10] > 0.5:
                return inf
            sig = P[0]
            y0 = P[15]
            Bh = P[16] + sig * y0
            if P[9] > 0.5:
                if P[7] <= 0.0:
                    return inf
                c = (math.hypot(y0, Bh / P[7]), 0.0, 0.0, 0.0)
                r = (-sig, 0.0, 0.0, 0.0)
            else:
                gam = P[8]
                r2 = sig + gam
                c = (abs(0.5 * (y0 + Bh / gam)), abs(0.5 * (y0 - Bh / gam)), 0.0, 0.0)
                r = (-P[1] / r2, -r2, 0.0, 0.0)
            return c, r, P[11], P[12], math.hypot(P[13], P[14])
        mag, _, pw = ph[3][1]
        _, _, bm, re, amp = mag
        c0, c1, c2, c3 = bm
        if re[1] == re[0]:  # a pair: one decay
            c0 += c1
            c1 = 0.0
        if re[3] == re[2]:
            c2 += c3
            c3 = 0.0
        return (c0, c1, c2, c3), re, pw[0], pw[1], amp[1]

    @jit
    def _wpeak(wf, a, b):
        """``W >= max |w|`` over ``[a, b]`` from the closed form's amplitudes ``wf`` of
        :func:`_wpeak_form`: ``max |X0 + X1 tau| + A + sum c_i e^(r_i t*)``."""
        c, r, X0, X1, A = wf
        hom = 0.0
        for i in range(4):
            if c[i] != 0.0:
                hom += c[i] * math.exp(r[i] * (a if r[i] <= 0.0 else b))
        return hom + max(abs(X0 + X1 * a), abs(X0 + X1 * b)) + A

    @jit
    def _ph_state(ph, tau):
        """The state ``(u, u', w, w')`` of the phase at ``tau``."""
        cf, Pu, Pw, M = ph
        if cf == 1:  # one sin, cos of the forcing for both (:func:`_free_derivs`)
            sw, cw = _lin_sc(Pu[6], tau)
            u, v = _lin_eval_with(Pu, tau, sw, cw)
            w, wd = _lin_eval_with(Pw, tau, sw, cw)
        else:
            Du, Dw = _modal_derivs(M[0], tau)
            u = Du[0]
            v = Du[1]
            w = Dw[0]
            wd = Dw[1]
        return u, v, w, wd

    @jit
    def _quintic_root(ends, lo, hi, x):
        """Root in ``(lo, hi)`` of the quintic Hermite interpolant of ``g, g', g''`` at the two
        ends (``ends`` as :func:`_cf_root`'s, ``g(lo) < 0 <= g(hi)``; its error is ``<= M6
        h^6 / 46080``, against the cubic's ``M4 h^4 / 384``): Newton steps on the polynomial
        (no transcendental function) from the start ``x``, at most ``_QUINTIC_ITER`` of them, to
        ``1e-10`` of the interval (a start: the Halley steps on the exact ``g`` follow). Returns
        ``x`` itself when a step leaves the polynomial's sign bracket."""
        flo, fhi, plo, phi, qlo, qhi = ends
        h = hi - lo
        dg = fhi - flo
        d0 = h * plo
        d1 = h * phi
        s0 = h * h * qlo
        s1 = h * h * qhi
        a3 = 10.0 * dg - 6.0 * d0 - 4.0 * d1 - 0.5 * (3.0 * s0 - s1)
        a4 = -15.0 * dg + 8.0 * d0 + 7.0 * d1 + 0.5 * (3.0 * s0 - 2.0 * s1)
        a5 = 6.0 * dg - 3.0 * d0 - 3.0 * d1 - 0.5 * (s0 - s1)
        a2 = 0.5 * s0
        lo_t = 0.0
        hi_t = 1.0
        t = (x - lo) / h
        for _ in range(_QUINTIC_ITER):
            p = flo + t * (d0 + t * (a2 + t * (a3 + t * (a4 + t * a5))))
            if p < 0.0:
                lo_t = t
            else:
                hi_t = t
            dp = d0 + t * (2.0 * a2 + t * (3.0 * a3 + t * (4.0 * a4 + t * 5.0 * a5)))
            tn = t - p / dp if dp != 0.0 else -1.0
            if not (lo_t < tn < hi_t):
                return x  # Newton leaves the bracket: the start as it was
            if abs(tn - t) <= 1e-10:
                t = tn
                break
            t = tn
        xn = lo + t * h
        return xn if lo < xn < hi else x

    @jit_inline
    def _cf_root(kind, sg, ph, gp, lo, hi, ends, t0):
        """Root in ``[lo, hi]`` of ``s g`` (event ``kind`` of the phase ``ph``), ``ends = (flo,
        fhi, plo, phi, qlo, qhi)``: ``s g``, its slope and its curvature at the ends, ``flo < 0
        <= fhi``. A Halley step from the nearer end, then safeguarded Halley steps on the closed
        form (cubic convergence), the bracket kept, to 4 ulp of the time ``t0 + tau`` or a step
        below ``1e-13`` of the bracket (converged: the next step is rounding noise). Returns
        ``(x, Du, Dw, at)``: the root and, when ``at``, the state there in the first two of
        the derivatives ``Du``, ``Dw`` of ``u`` and ``w`` (the last point evaluated is the root,
        or the root is a converged step from it: no evaluation for its state)."""
        flo, fhi, plo, phi, qlo, qhi = ends
        Du = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        Dw = Du
        if fhi == 0.0:
            return hi, Du, Dw, False
        tol = max(8.881784197001252e-16 * (abs(t0) + abs(hi)), 1e-13 * (hi - lo)) + 1e-300
        a = lo
        b = hi
        # start: a Halley step from the end nearer to the root (value, slope and curvature are
        # at hand), else the secant
        x = lo
        if -flo <= fhi and plo > 0.0:
            den = 2.0 * plo * plo - flo * qlo
            x = lo - 2.0 * flo * plo / den if den > 0.0 else lo - flo / plo
        elif phi > 0.0:
            den = 2.0 * phi * phi - fhi * qhi
            x = hi - 2.0 * fhi * phi / den if den > 0.0 else hi - fhi / phi
        if not (lo < x < hi):
            x = lo - flo * (hi - lo) / (fhi - flo)
        if not (lo < x < hi):
            x = 0.5 * (lo + hi)
        x = _quintic_root(ends, lo, hi, x)
        for _ in range(60):
            Du, Dw = _ph_derivs(ph, x)
            f = sg * _graw(kind, Du, Dw, gp, 0)
            if f == 0.0:
                return x, Du, Dw, True
            df = sg * _graw(kind, Du, Dw, gp, 1)
            ddf = sg * _graw(kind, Du, Dw, gp, 2)
            xn, a, b, done = _halley_step(x, f, df, ddf, a, b, tol, tol)
            if done:  # at round-off (a step out of the bracket here is noise)
                return xn, Du, Dw, xn == x
            # converged by this step when Halley's error (C2^2 - C3) e^3 (C_k = g^(k) / (k!
            # g')) of its size is well below the tolerance: the state there from the Taylor
            # series at x to the 5th derivative (the step below 1e-6 of the bracket, at most
            # 64 quarter periods of the fastest rate: a remainder below 1e-26 of the amplitude)
            st = xn - x
            halley = xn == x - 2.0 * f * df / (2.0 * df * df - f * ddf)
            if df != 0.0 and halley and abs(st) <= _TAYLOR_STEP * (hi - lo):
                c2 = ddf / (2.0 * df)
                c3 = sg * _graw(kind, Du, Dw, gp, 3) / (6.0 * df)
                if 4.0 * abs(c2 * c2 - c3) * abs(st) ** 3 <= tol:
                    return xn, _taylor(Du, st), _taylor(Dw, st), True
            x = xn
        return b, Du, Dw, False

    @jit
    def _taylor(D, s):
        """``(x, x')`` at ``tau + s`` from the derivatives ``D`` at ``tau`` (to the 5th), in
        place of the first two of ``D``."""
        s2 = s * s / 2.0
        s3 = s2 * s / 3.0
        s4 = s3 * s / 4.0
        s5 = s4 * s / 5.0
        x = D[0] + D[1] * s + D[2] * s2 + D[3] * s3 + D[4] * s4 + D[5] * s5
        v = D[1] + D[2] * s + D[3] * s2 + D[4] * s3 + D[5] * s4
        return tuple_setitem(tuple_setitem(D, 0, x), 1, v)

    @jit
    def _record_rise(kind, Da, Db, Bu, Bw, hh, gp):
        """A record (crest of ``u``, of ``|w|`` or of the Kelvin-Voigt force) at the two ends
        and the most it can rise over the interval: ``(ra, rb, rise)``."""
        d, _, K, C = gp
        if kind == E_CREST:
            return Da[0][0], Db[0][0], Bu[1] * hh
        if kind == E_WCREST:
            return abs(Da[1][0]), abs(Db[1][0]), Bw[1] * hh
        ra = K * (Da[0][0] - Da[1][0] - d) + C * (Da[0][1] - Da[1][1])
        rb = K * (Db[0][0] - Db[1][0] - d) + C * (Db[0][1] - Db[1][1])
        return ra, rb, (K * (Bu[1] + Bw[1]) + C * (Bu[2] + Bw[2])) * hh

    @jit
    def _record_cap(kind, sg, Da, Db, Bu, Bw, hh, gp):
        """``>=`` the largest value over the interval of the record a crest event ``kind``
        sets (``u``; ``-s w``: the crests of ``w`` of sign ``-s``; the Kelvin-Voigt force): the
        Hermite interpolant's :func:`_hermite_cap` plus its remainder ``M4 hh^4 / 384``."""
        r4 = hh * hh * hh * hh / 384.0
        if kind == E_CREST:
            ra, pa, rb, pb, M4 = Da[0][0], Da[0][1], Db[0][0], Db[0][1], Bu[4]
        elif kind == E_WCREST:
            ra, pa, rb, pb, M4 = (
                -sg * Da[1][0],
                -sg * Da[1][1],
                -sg * Db[1][0],
                -sg * Db[1][1],
                Bw[4],
            )
        else:
            ra = _graw(E_KVON, Da[0], Da[1], gp, 0)
            pa = _graw(E_KVON, Da[0], Da[1], gp, 1)
            rb = _graw(E_KVON, Db[0], Db[1], gp, 0)
            pb = _graw(E_KVON, Db[0], Db[1], gp, 1)
            M4 = _braw(E_KVON, Bu, Bw, gp, 4)
        return _hermite_cap(ra, pa, rb, pb, hh) + M4 * r4

    @jit
    def _record_bar(kind, rec, early):
        """What a crest of ``kind`` must reach to count: the record ``rec = (u_max, t_max,
        w_max, P_max)`` (``u``: itself, its time kept for the first crest that sets it; ``w``
        and the force: plus its ``_REC`` resolution); ``-inf`` for ``u`` with the early stop
        (its crests after the pulse can end the case). ``rec``: a tuple (no array handed over)."""
        if kind == E_CREST:
            return -math.inf if early else rec[0]
        if kind == E_WCREST:
            return (1.0 + _REC) * rec[2]
        return (1.0 + _REC) * rec[3]

    @jit
    def _start(kd, sg, Da, Bp, Bu, Bw, gp, h):
        """One-sided start of ``s g`` from ``g(0) = 0`` (a body starting at rest on a crest):
        1 when it leaves upward (an up-crossing at 0), 0 when it provably stays below over
        ``(0, h]``, 2 when ``h`` is too long to tell. The side is the sign of the first
        derivative above rounding noise (``_NOISE`` of its bound at the point ``Bp``); the
        proof: its Taylor term against the terms of the other sign and the ``M4`` remainder."""
        k = 0
        gk = 0.0
        for n in range(1, 4):
            gn = sg * _graw(kd, Da[0], Da[1], gp, n)
            if abs(gn) > _NOISE * _braw(kd, Bp[0], Bp[1], gp, n):
                k = n
                gk = gn
                break
        if k == 0:  # no derivative above noise: at rest for good, or too long to tell
            return 0 if _braw(kd, Bu, Bw, gp, 1) == 0.0 else 2
        if gk > 0.0:
            return 1
        fact = 1.0
        for n in range(2, k + 1):
            fact *= n
        lead = -gk / fact
        rest = 0.0
        fj = fact
        for n in range(k + 1, 4):
            fj *= n
            gn = sg * _graw(kd, Da[0], Da[1], gp, n)
            if gn > 0.0:
                rest += gn / fj * h ** (n - k)
        rest += _braw(kd, Bu, Bw, gp, 4) / 24.0 * h ** (4 - k)
        return 0 if lead > rest else 2

    @jit_inline
    def _cf_search(par, q, code, vm, ph, ts, t_end, ctl, cw, nev, te, ip, hist):
        """A closed-form phase from ``ts`` to the first terminal event or ``t_end``, events
        proven.

        ``ph`` is the two free bodies or the pressed pair (:func:`_ph_derivs`); every event
        is an up-crossing of ``s g`` for one of the functions of :func:`_graw`. Each search
        interval is ruled out, or holds one proven crossing, or is halved (:func:`_classify`,
        the derivative bounds of :func:`_ph_bounds`, summed over the two bodies for ``delta``);
        the roots of the crossings proven are solved (:func:`_cf_root`) once no event splits
        the interval. A record (crests of ``u``, ``w``, the force) is not searched for where
        its Hermite bound (:func:`_record_cap`) cannot beat the record (:func:`_record_bar`),
        and one whose possible rise over an interval is below ``_REC`` of its value is taken at
        the larger end (a settled transient would otherwise split to the floor on the crests of
        rounding noise). The gap is ruled out where the mass's Hermite bound stays below ``d``
        less the electrode's amplitude (:func:`_wpeak`). ``hcap`` caps the intervals while an
        event of the fast body is searched (``_HGROW`` of it otherwise). ``ctl = (early,
        pulse_end, we, hcap, hmin, inside, fresh, h0, once_u, once_w)``; ``fresh``: the phase
        starts on the loading surface (a root there within ``hmin`` is that event again);
        ``h0``: the first search interval; ``once_u``, ``once_w``: the body is free and
        unforced (a damped oscillation about its rest), so its first crest is the largest of
        the phase and the crests after it are not searched for. ``par``, ``q``: the parameter
        rows as tuples; ``cw``: the work array (the ``_CW_*`` columns: the ``nev`` events, the
        roots, the pending crossings, the records). Returns ``(t_stop, fired, ip, y)``, ``y`` the
        state ``(u, u', w, w')`` at ``t_stop``; the records ``(u_max, t_max, w_max, P_max)`` in
        ``cw[_CW_REC]`` are updated with those found."""
        early, pulse_end, we, hcap, hmin, inside, fresh, h0, once_u, once_w = ctl
        done_u = False
        done_w = False
        gp = (par[_D], par[_LPOS], par[_KKV], par[_CKV])
        d = gp[0]
        tend = t_end - ts
        Da = _ph_derivs(ph, 0.0)
        rr = _CW_REC
        if ph[0] == 2:  # pressed from the start: its force there (delta may round to <= 0)
            cw[rr, 3] = max(cw[rr, 3], _graw(E_KVON, Da[0], Da[1], gp, 0))
        a = 0.0
        h = h0
        nte = te.shape[0]
        z14 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        Bp = (z14, z14)  # the bounds at the start, when a start needs them
        have_bp = False
        wf = _wpeak_form(ph)
        # two undamped free bodies off resonance (the plain branch of their closed form): their
        # bounds do not decay and hold no secular term, so the bound over the whole phase is
        # that of each interval (the same numbers), computed once
        fixb = ph[0] == 1 and ph[1][0] == 0.0 and ph[2][0] == 0.0
        fixb = fixb and ph[1][10] < 0.5 and ph[2][10] < 0.5
        Bfix = _ph_bounds(ph, 0.0, tend) if fixb else Bp
        wsearch = False
        for i in range(nev):
            wsearch = wsearch or int(cw[i, _CW_EK]) == E_WCREST
        while a < tend:
            # the electrode's crests over the rest of the phase cannot beat the record (to
            # its resolution): they are not searched, and the intervals grow
            if wsearch and not done_w and _wpeak(wf, a, tend) <= (1.0 + _REC) * cw[rr, 2]:
                done_w = True
            b = min(a + h, tend)
            hh = b - a
            Db = _ph_derivs(ph, b)
            Bu, Bw = Bfix if fixb else _ph_bounds(ph, a, b)
            split = False
            nr = 0
            npd = 0
            fast = False  # an event of the fast body searched on this interval
            rec = (cw[rr, 0], cw[rr, 1], cw[rr, 2], cw[rr, 3])
            for i in range(nev):
                kd = int(cw[i, _CW_EK])
                sg = cw[i, _CW_ES]
                if (kd == E_CREST and done_u) or (kd == E_WCREST and done_w):
                    continue
                if kd == E_CREST or kd == E_WCREST or kd == E_PCREST:
                    # no crest here can beat the record (u: strictly, its time is kept)
                    if _record_cap(kd, sg, Da, Db, Bu, Bw, hh, gp) < _record_bar(kd, rec, early):
                        continue
                    ra, rb, rise = _record_rise(kd, Da, Db, Bu, Bw, hh, gp)
                    if rise <= _REC * max(abs(ra), abs(rb)):
                        De = Da if ra >= rb else Db
                        tr = ts + (a if ra >= rb else b)
                        nr = _cf_insert(cw, nr, tr, kd + 100, De)
                        continue
                if kd == E_GAP and sg > 0.0:
                    # the gap closing: ruled out while the slow body's Hermite bound stays
                    # below the gap less the fast body's amplitude (no resolution of w needed)
                    ucap = _hermite_cap(Da[0][0], Da[0][1], Db[0][0], Db[0][1], hh)
                    r4 = Bu[4] * (hh * hh * hh * hh / 384.0)
                    if ucap + r4 + _wpeak(wf, a, b) - d - EPS_GAP * d < 0.0:
                        continue
                fast = fast or not (kd == E_CREST or kd == E_STOP or kd == E_ARRIVE or kd == E_LAND)
                ga = sg * _graw(kd, Da[0], Da[1], gp, 0)
                pa = sg * _graw(kd, Da[0], Da[1], gp, 1)
                if a == 0.0 and kd == E_GAPIN and ga >= 0.0:
                    # unloaded within rounding of the separation (no contact damping: the
                    # force falls to zero at delta = 0, eps away): the contact ends here
                    nr = _cf_insert(cw, nr, ts, kd, Da)
                    continue
                if a == 0.0 and ga == 0.0:  # on the event's surface at the start (at rest)
                    if not have_bp:
                        Bp = _ph_bounds(ph, 0.0, 0.0)
                        have_bp = True
                    c = _start(kd, sg, Da, Bp, Bu, Bw, gp, hh)
                    if c == 1:
                        nr = _cf_insert(cw, nr, ts, kd, Da)
                    elif c == 2 and hh > hmin:
                        split = True
                        break
                    continue
                gb = sg * _graw(kd, Db[0], Db[1], gp, 0)
                pb = sg * _graw(kd, Db[0], Db[1], gp, 1)
                qa = sg * _graw(kd, Da[0], Da[1], gp, 2)
                qb = sg * _graw(kd, Db[0], Db[1], gp, 2)
                M4 = _braw(kd, Bu, Bw, gp, 4)
                c = _classify(ga, pa, qa, gb, pb, qb, M4, _braw(kd, Bu, Bw, gp, 5), hh)
                if c == 2 and hh > hmin:
                    split = True
                    break
                if c == 0:
                    continue
                if c == 2 and not (ga < 0.0 and gb >= 0.0):
                    continue  # at the splitting floor: a touch within rounding counts
                # a proven crossing: its root once no other event splits the interval
                row = (float(kd), sg, ga, gb, pa, pb, qa, qb)
                for j in range(8):
                    cw[npd, _CW_PD + j] = row[j]
                npd += 1
            if split:
                h = 0.5 * hh
                continue
            for j in range(npd):
                pd = _CW_PD
                kd = int(cw[j, pd])
                ends = (cw[j, pd + 2], cw[j, pd + 3], cw[j, pd + 4], cw[j, pd + 5])
                ends = ends + (cw[j, pd + 6], cw[j, pd + 7])
                x, Du, Dw, at = _cf_root(kd, cw[j, pd + 1], ph, gp, a, b, ends, ts)
                if not at:
                    Du, Dw = Db if x == b else _ph_derivs(ph, x)
                nr = _cf_insert(cw, nr, ts + x, kd, (Du, Dw))
            t_stop = ts + b
            fired = _FNONE
            yend = (0.0, 0.0, 0.0, 0.0)
            for r in range(nr):
                kd = int(cw[r, _CW_RK])
                tr = cw[r, _CW_RT]
                ys = (cw[r, 0], cw[r, 1], cw[r, 2], cw[r, 3])
                rkd = kd - 100 if kd >= 100 else kd
                if rkd == E_CREST:
                    done_u = once_u
                    if ys[0] > cw[rr, 0]:
                        cw[rr, 0] = ys[0]
                        cw[rr, 1] = tr
                    if early and kd < 100 and tr >= pulse_end:
                        if ys[0] - d + math.hypot(ys[2], ys[3] / we) < 0.0:
                            t_stop = tr
                            fired = _FCREST
                            yend = ys
                            break
                elif rkd == E_WCREST:
                    done_w = once_w
                    cw[rr, 2] = max(cw[rr, 2], abs(ys[2]))
                elif rkd == E_PCREST:  # pressed: the force is K delta + C delta' > 0
                    pk = gp[2] * (ys[0] - d - ys[2]) + gp[3] * (ys[1] - ys[3])
                    cw[rr, 3] = max(cw[rr, 3], pk)
                else:
                    if fresh and tr - ts <= hmin and (kd == E_KVON or kd == E_KVOFF):
                        continue  # the surface the phase starts on
                    if kd == E_KVON and not ys[0] - d - ys[2] > 0.0:
                        continue  # the force would rise while apart: not a contact
                    t_stop = tr
                    fired = _FIRED[kd]
                    yend = ys
                    break
            while ip < nte and te[ip] < t_stop:
                if te[ip] >= ts:
                    ys = _ph_state(ph, te[ip] - ts)
                    P = 0.0
                    if inside:
                        P = _pforce(par, q, code, vm, ys[0], ys[1], ys[2], ys[3])
                    _sample(hist, ip, ys, P)
                ip += 1
            if fired != _FNONE:  # the state at the root (set above)
                return t_stop, fired, ip, yend
            a = b
            Da = Db
            # the quarter period caps the interval while the electrode's crests are searched
            # (or the gap within its amplitude); after them, or where no event of the fast
            # body is searched, the events left (the gap, the slow body's crest, the stop) are
            # proven or split on intervals of any length (the bounds hold on any interval)
            h = min(2.0 * hh, hcap if fast and not done_w else _HGROW * hcap)
        return t_end, _FNONE, ip, _ph_state(ph, tend)

    @jit_inline
    def _push(cw, nev, kind, sign):
        """Append event ``kind`` (an up-crossing of ``sign g``) to the closed-form list (in the
        work array ``cw``, :data:`_CW_EK`)."""
        cw[nev, _CW_EK] = kind
        cw[nev, _CW_ES] = sign
        return nev + 1

    @jit_inline
    def _sample(hist, ip, ys, P):
        """History sample ``ip``: rows ``u, u', P, w, w'``."""
        hist[0, ip] = ys[0]
        hist[1, ip] = ys[1]
        hist[2, ip] = P
        hist[3, ip] = ys[2]
        hist[4, ip] = ys[3]

    @jit_inline
    def _insert(rt, rk, nr, tr, kind):
        """Insert the root ``tr`` of event ``kind`` into the ``nr`` roots sorted by time."""
        pos = nr
        while pos > 0 and rt[pos - 1] > tr:
            rt[pos] = rt[pos - 1]
            rk[pos] = rk[pos - 1]
            pos -= 1
        rt[pos] = tr
        rk[pos] = kind
        return nr + 1

    @jit_inline
    def _cf_insert(cw, nr, tr, kind, D):
        """Insert the root ``tr`` of event ``kind`` into the ``nr`` roots of the closed-form
        search sorted by time (the rows of ``cw``, :data:`_CW_RT`), with the state ``(u, u',
        w, w')`` there from the derivatives ``D = (Du, Dw)`` (the place :func:`_insert`
        gives it)."""
        pos = nr
        while pos > 0 and cw[pos - 1, _CW_RT] > tr:
            for kk in range(4):
                cw[pos, kk] = cw[pos - 1, kk]
            cw[pos, _CW_RT] = cw[pos - 1, _CW_RT]
            cw[pos, _CW_RK] = cw[pos - 1, _CW_RK]
            pos -= 1
        cw[pos, 0] = D[0][0]
        cw[pos, 1] = D[0][1]
        cw[pos, 2] = D[1][0]
        cw[pos, 3] = D[1][1]
        cw[pos, _CW_RT] = tr
        cw[pos, _CW_RK] = kind
        return nr + 1

    @jit_inline
    def _root8(x):
        """``x^(1/8)`` for ``x > 0`` as three square roots (each correctly rounded: within ~2
        ulp of ``x ** 0.125``, a third of a ``pow`` on the step loop's chain): the step
        control's factor ``err^(-1/8)``, DOP853's order 8."""
        return math.sqrt(math.sqrt(math.sqrt(x)))

    @jit
    def _rms(x, scale):
        s = 0.0
        for k in range(4):
            z = x[k] / scale[k]
            s += z * z
        return math.sqrt(s / 4.0)

    @jit
    def _first_step(
        par, sq, q, code, vm, held, fi, t0, y0, f0, t_bound, max_step, rtol, atol, tmp, ftmp
    ):
        """scipy's ``select_initial_step`` (Hairer, Norsett & Wanner, section II.4)."""
        length = abs(t_bound - t0)
        if length == 0.0:
            return 0.0
        scale = (
            atol[0] + abs(y0[0]) * rtol,
            atol[1] + abs(y0[1]) * rtol,
            atol[2] + abs(y0[2]) * rtol,
            atol[3] + abs(y0[3]) * rtol,
        )
        d0 = _rms(y0, scale)
        d1 = _rms(f0, scale)
        h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h0 = min(h0, length)
        for k in range(4):
            tmp[k] = y0[k] + h0 * f0[k]
        _rhs(par, sq, q, code, vm, held, fi, t0 + h0, tmp, ftmp)
        for k in range(4):
            tmp[k] = ftmp[k] - f0[k]
        d2 = _rms(tmp, scale) / h0
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
        return min(100.0 * h0, h1, length, max_step)

    @jit_inline
    def _step(
        par,
        sq,
        q,
        code,
        vm,
        held,
        fi,
        t,
        y,
        f,
        h_abs,
        t_bound,
        max_step,
        rtol,
        atol,
        K,
        y_new,
        f_new,
        ytmp,
    ):
        """One accepted DOP853 step (scipy's step control); returns ``(ok, t_new, h_next)``.

        The stages in scalars (:func:`_rhs4`; ``K`` keeps them for the dense output), the
        tableau's zeros skipped; with no electrode ``w = w' = 0`` throughout and only ``u, u'``
        are summed (the same numbers: the skipped terms are exact zeros). The last stage is the
        derivative at the new state (``A[12] = B``, ``c[12] = 1``: first same as last)."""
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        rejected = False
        two = par[_HAS_E] == 0.0
        y0 = y[0]
        y1 = y[1]
        y2 = y[2]
        y3 = y[3]
        sr = _step_ref(par, fi, t, y0)  # the stages' references (:func:`_rhs_near`)
        while True:
            if h_abs < min_step:
                return False, t, h_abs
            t_new = t + h_abs
            if t_new > t_bound:
                t_new = t_bound
            h = t_new - t
            h_abs = abs(h)
            hv = h * y1
            hw = h * y3
            hh = h * h
            K[0, 0] = f[0]
            K[0, 1] = f[1]
            K[0, 2] = f[2]
            K[0, 3] = f[3]
            for st in range(1, _N_ST + 1):
                a0 = 0.0
                a1 = 0.0
                a2 = 0.0
                a3 = 0.0
                # fused multiply-adds (:mod:`gswitch.fma`), the tableau's zeros not tested (0 k
                # adds exactly nothing). Not held, a stage's displacement in Nystrom form, ``c h
                # v + h^2 sum (A A)_j a_j`` (``sum_j A_j = c``; the same as ``h sum A_j v_j`` in
                # exact arithmetic): it depends on the accelerations before the last stage's
                # only, so the film's coefficient and the law's force at this stage's position
                # overlap the last stage's velocity
                if held:
                    for j in range(st):
                        c = _A[st, j]
                        a0 = _fma(K[j, 0], c, a0)
                        a1 = _fma(K[j, 1], c, a1)
                        a2 = _fma(K[j, 2], c, a2)
                        a3 = _fma(K[j, 3], c, a3)
                    n0 = _fma(a0, h, y0)
                    n2 = _fma(a2, h, y2)
                else:
                    for j in range(st - 1):
                        c = _A[st, j]
                        cc = _AA[st, j]
                        a0 = _fma(K[j, 1], cc, a0)
                        a1 = _fma(K[j, 1], c, a1)
                        if not two:
                            a2 = _fma(K[j, 3], cc, a2)
                            a3 = _fma(K[j, 3], c, a3)
                    c = _A[st, st - 1]
                    a1 = _fma(K[st - 1, 1], c, a1)
                    n0 = y0 + _fma(_CC[st], hv, hh * a0)
                    n2 = y2
                    if not two:
                        a3 = _fma(K[st - 1, 3], c, a3)
                        n2 = y2 + _fma(_CC[st], hw, hh * a2)
                n1 = _fma(a1, h, y1)
                n3 = _fma(a3, h, y3)
                r = _rhs_near(par, sq, q, code, vm, held, fi, sr, _CC[st] * h, n0, n1, n2, n3)
                K[st, 0] = r[0]
                K[st, 1] = r[1]
                K[st, 2] = r[2]
                K[st, 3] = r[3]
            e5 = 0.0
            e3 = 0.0
            for k in range(2 if two else 4):
                yk = (y0, y1, y2, y3)[k]
                nk = (n0, n1, n2, n3)[k]
                sc = atol[k] + max(abs(yk), abs(nk)) * rtol
                a5 = 0.0
                a3 = 0.0
                for j in range(_N_ST + 1):
                    a5 = _fma(K[j, k], _E5[j], a5)
                    a3 = _fma(K[j, k], _E3[j], a3)
                a5 /= sc
                a3 /= sc
                e5 += a5 * a5
                e3 += a3 * a3
            if e5 == 0.0 and e3 == 0.0:
                err = 0.0
            else:
                err = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * 4.0)
            if err < 1.0:
                if err == 0.0:
                    factor = 10.0
                else:
                    factor = min(10.0, 0.9 / _root8(err))
                if rejected:
                    factor = min(1.0, factor)
                y_new[0] = n0
                y_new[1] = n1
                y_new[2] = n2
                y_new[3] = n3
                f_new[0] = r[0]
                f_new[1] = r[1]
                f_new[2] = r[2]
                f_new[3] = r[3]
                return True, t_new, h_abs * factor
            h_abs *= max(0.2, 0.9 / _root8(err))
            rejected = True

    @jit
    def _piece(edges, t):
        """Index of the forcing piece holding ``t`` (-1 before, ``p`` after) and its end."""
        ne = edges.shape[0]
        j = np.searchsorted(edges, t, side="right") - 1
        nxt = edges[j + 1] if j + 1 < ne else np.inf
        if j >= ne - 1:
            j = ne - 1
        return j, nxt

    @jit
    def _work():
        """The work arrays of :func:`_case`, allocated once a batch (thread) and reused by each
        of its cases: ``atol``, the state ``y``, the piece ``fc``, the stages ``K``, the dense
        output ``F``, ``f, y_new, f_new, ytmp, tmp, ys``, the events ``g_old, g_new,
        active``, the roots ``rt, rk``, :func:`_cf_search`'s work array ``cw`` (the
        ``_CW_*`` columns), :func:`_brent`'s scratch and a perforated film's table ``sq``
        (:func:`_sq_build`)."""
        v4 = (np.empty(4), np.zeros(4), np.zeros(6), np.empty((16, 4)), np.empty((7, 4)))
        v4 = v4 + (np.empty(4), np.empty(4), np.empty(4), np.empty(4), np.empty(4), np.empty(4))
        v4 = v4 + (np.empty(_NEVI), np.empty(_NEVI), np.zeros(_NEVI, np.bool_), np.empty(16))
        sq = np.zeros((_SQ_NI + 1, _SQ_N + 1))  # a perforated film's table (:func:`_sq_build`)
        return v4 + (np.empty(16, np.int64), np.zeros((_CW_REC + 1, 16)), np.empty(8), sq)

    @jit_inline
    def _views(w):
        """The work arrays ``w`` (:func:`_work`'s first 18) as :func:`_unowned` views."""
        return (
            _unowned(w[0]),
            _unowned(w[1]),
            _unowned(w[2]),
            _unowned(w[3]),
            _unowned(w[4]),
            _unowned(w[5]),
            _unowned(w[6]),
            _unowned(w[7]),
            _unowned(w[8]),
            _unowned(w[9]),
            _unowned(w[10]),
            _unowned(w[11]),
            _unowned(w[12]),
            _unowned(w[13]),
            _unowned(w[14]),
            _unowned(w[15]),
            _unowned(w[16]),
            _unowned(w[17]),
        )

    @jit
    def _case(idx, P, Q, E, CF, cfg, lam, V, Vi, TE, OF, OI, CON, COFF, HIST, wa):
        """The cases ``idx`` of a batch, one after the other (rows ``row`` of the outputs ``OF, OI,
        CON, COFF``): the segment loop of :mod:`.extended`, compiled, one call a batch (no
        arrays handed over, so none reference-counted, at each case); ``cfg = (law code, early
        stop, rtol, event budget, step budget)``, ``MD`` a case's eigenpairs of the pressed
        pair (:func:`_modal_phase`; used when ``par[_MODAL]``), ``wa`` the work arrays
        (:func:`_work`, allocated once a batch). A case's contact intervals beyond the
        ``CON``/``COFF`` row go to the batch's overflow store (grown by doubling), returned as
        rows ``(row, on, off)``: every interval is kept in one pass."""
        record = TE.shape[0] > 0
        empty = np.zeros(0)
        empty2 = np.zeros((5, 0))
        ov = np.full((OVERFLOW, 3), np.nan)
        nov = 0
        for row in range(idx.shape[0]):
            ic = idx[row]
            # the case's rows as views that are not reference-counted (:func:`_unowned`; the
            # batch's arrays own them)
            par = _unowned(P[ic])
            q = _unowned(Q[ic])
            edges = _unowned(E[ic])
            coef = _unowned(CF[ic])
            te = _unowned(TE[ic] if record else empty)
            hist = _unowned(HIST[ic] if record else empty2)
            of = _unowned(OF[row])
            oi = _unowned(OI[row])
            con = _unowned(CON[row])
            coff = _unowned(COFF[row])
            L = _unowned(lam[ic])
            R = _unowned(Vi[ic])
            MD = (
                (L[0], L[1], L[2], L[3]),
                (V[ic, 0, 0], V[ic, 0, 1], V[ic, 0, 2], V[ic, 0, 3]),
                (V[ic, 2, 0], V[ic, 2, 1], V[ic, 2, 2], V[ic, 2, 3]),
                (R[0, 0], R[0, 1], R[0, 2], R[0, 3]),
                (R[1, 0], R[1, 1], R[1, 2], R[1, 3]),
                (R[2, 0], R[2, 1], R[2, 2], R[2, 3]),
                (R[3, 0], R[3, 1], R[3, 2], R[3, 3]),
            )
            code, early, rtol, max_events, max_steps = cfg
            # the parameter rows as values for the integrated path (no reference counting of
            # arrays in its stages)
            pt = to_fixed_tuple(par, _NPAR)
            qt = to_fixed_tuple(q, NPACK)
            slots = con.shape[0]
            nte = te.shape[0]
            ip = 0
            npc = edges.shape[0] - 1
            pulse_end = edges[npc]
            m = par[_M]
            k = par[_K]
            d = par[_D]
            wn = math.sqrt(k / m)
            has_e = par[_HAS_E] != 0.0
            we = math.sqrt(par[_KE] / par[_ME]) if has_e else 1.0
            has_l = par[_HAS_L] != 0.0
            has_b = par[_HAS_B] != 0.0
            back_stop = par[_STOP] != 0.0
            hz = par[_HZ]
            if early or not math.isfinite(hz):
                hz = min(hz, pulse_end + 2.0 * (2.0 * math.pi / wn))
            # the work arrays as views that are not reference-counted (the batch's tuple owns
            # them): the step loop hands them to its helpers at every step, and each reference
            # count is an atomic operation
            work = _views(wa)
            atol, y, fc, K, F, f, y_new, f_new, ytmp, tmp, ys, g_old, g_new = work[:13]
            active, rt, rk, cw, bw = work[13:]
            sqt = wa[18]
            _sq_key(par, sqt)
            sq = sqt.ctypes.data  # the table's address (:func:`_csq`)
            # reference scales: the fastest rate of the case
            wref = wn
            if has_e:
                wref = max(wref, we)
            if code == 1:
                wref = max(wref, math.sqrt(q[0] / min(m, par[_ME] if has_e else m)))
            for jj in range(npc):
                wref = max(wref, coef[4, jj])
            atol[0] = par[_ATOL]
            atol[1] = par[_ATOL] * wref
            atol[2] = par[_ATOL]
            atol[3] = par[_ATOL] * wref
            # state
            t = 0.0
            for kk in range(4):
                y[kk] = 0.0
            held = 0  # 0 free, 1 stop, 2 latch
            inside = False
            vm = 0.0
            closure = np.nan
            umax = 0.0
            tmax = 0.0
            pmax = 0.0
            wmax = 0.0
            nc = 0
            cdur = 0.0
            first = 0.0
            on_t = 0.0
            status = 0
            steps = 0
            events = 0
            done = False
            horizon = hz
            armed = has_l
            engaged = False
            latch_time = np.nan
            pulled_in = False
            pull_in_time = np.nan
            h_fl = 0.0  # the first accepted step of the last integrated flight (0: none yet)
            dummy = _lin_make(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # unused phase
            z4 = (0j, 0j, 0j, 0j)
            r4 = (0.0, 0.0, 0.0, 0.0)
            z2 = (0j, 0j)  # the unused pair
            mdummy = ((z4, z4, z4, r4, r4, 0.0, (False, z2, z2)), ((r4, r4, r4, r4, r4), 0.0, r4))
            modal = par[_MODAL] != 0.0 and code == 1
            pstate = -1  # inside a Kelvin-Voigt contact: 1 pressed, 0 unloaded, -1 not known
            fresh = False
            wfast = max(wn, we if has_e else 0.0)
            for jj in range(npc):
                wfast = max(wfast, coef[4, jj])
            hcap = _HCAP * 2.0 * math.pi / wfast
            # the pressed pair: its fastest mode
            lmax = max(max(abs(MD[0][0]), abs(MD[0][1])), max(abs(MD[0][2]), abs(MD[0][3])))
            hcap_m = _HCAP * 2.0 * math.pi / max(wfast, lmax) if modal else hcap
            hmin = _HMIN * 2.0 * math.pi / (max(wfast, lmax) if modal else wfast)
            eg = EPS_GAP * d
            # start
            u0 = par[_U0]
            if par[_NOEQ] != 0.0:  # no static equilibrium under the bias: pulled in at once
                pulled_in = True
                pull_in_time = 0.0
                closure = 0.0
                done = True
                horizon = 0.0 if early else hz
            else:
                y[0] = u0
                umax = max(umax, u0)
                if back_stop and u0 <= 0.0:
                    held = 1
                if has_l and u0 >= par[_LPOS]:
                    engaged = True
                    armed = False
                    latch_time = 0.0
            while not done:
                if t >= hz:
                    done = True
                    break
                after = t >= pulse_end - 1e-15
                if held != 0 and early and after:
                    break
                j, nxt = _piece(edges, t)
                t_end = min(nxt, hz)
                if 0 <= j < npc:
                    fc[0] = edges[j]
                    for kk in range(5):
                        fc[1 + kk] = coef[kk, j]
                else:
                    for kk in range(6):
                        fc[kk] = 0.0
                fi = _forcing(fc)
                uh = y[0]
                is_held = held != 0
                if is_held:  # release at once when the net force already points away
                    if (
                        _event(E_RELEASE, pt, sq, qt, code, vm, inside, uh, True, fi, t, y, tmp)
                        > 0.0
                    ):
                        held = 0
                        continue
                    if held == 2 and math.isfinite(par[_LREL]):
                        if (
                            _event(E_PULL, pt, sq, qt, code, vm, inside, uh, True, fi, t, y, tmp)
                            < 0.0
                        ):
                            held = 0
                            engaged = False
                            armed = par[_LRESET] != 0.0
                            y[0] = par[_LPOS]
                            continue
                    if after and not has_e:  # nothing varies any more: rest to the end
                        while ip < nte and te[ip] < t_end:
                            if te[ip] >= 0.0:
                                _sample(
                                    hist, ip, y, _pforce(par, q, code, vm, y[0], y[1], y[2], y[3])
                                )
                            ip += 1
                        t = t_end
                        break
                # the active events of this segment
                for e in range(_NEVI):
                    active[e] = False
                active[E_GAP] = True
                if not is_held:
                    active[E_CREST] = True
                    if back_stop:
                        active[E_STOP] = True
                    if has_l:
                        if armed:
                            active[E_ARRIVE] = True
                        elif engaged:
                            active[E_LAND] = True
                    if has_b:
                        active[E_SNAP] = True
                    if has_e and not inside:
                        active[E_DCREST] = True
                else:
                    active[E_RELEASE] = True
                    if held == 2 and math.isfinite(par[_LREL]):
                        active[E_PULL] = True
                if has_e:
                    active[E_WCREST] = True
                if code != 0 and inside:
                    active[E_PDOT] = True
                crest_terminal = early and after and (not inside) and (not has_e)
                max_step = np.inf
                if is_held and not after:
                    wf = fc[5]
                    span = max(t_end - t, 0.0)
                    if wf > 0.0:
                        span = min(span, 2.0 * math.pi / wf)
                    max_step = span / SAMPLES_HELD if span > 0 else np.inf
                fired = _FNONE
                cf = has_e and par[_HAS_SQ] == 0.0 and not has_b and not is_held
                ph = (0, dummy, dummy, mdummy)
                nev = 0
                h0 = hcap
                unforced = fc[2] == 0.0 and fc[3] == 0.0 and fc[4] == 0.0
                # the piece and the state as values for the phase builders (no arrays handed in)
                fct = (fc[0], fc[1], fc[2], fc[3], fc[4], fc[5])
                yt = (y[0], y[1], y[2], y[3])
                if cf and not inside:  # both bodies free and linear: closed form, events proven
                    Pu, Pw = _free_phase(pt, fct, t, yt)
                    ph = (1, Pu, Pw, mdummy)
                    nev = _push(cw, nev, E_GAP, 1.0)
                    if nc > 0:  # a flight after a contact: a bounce, often short
                        h0 = _HBOUNCE * hcap
                elif cf and modal:  # inside a Kelvin-Voigt contact: linear too
                    if pstate < 0:
                        dl = y[0] - d - y[2]
                        pstate = (
                            1 if dl > 0.0 and par[_KKV] * dl + par[_CKV] * (y[1] - y[3]) > 0 else 0
                        )
                    if pstate == 1:
                        ok, M = _modal_phase(MD, pt, fct, t, yt)
                        if ok:
                            h0 = hcap_m
                            ph = (2, dummy, dummy, M)
                            nev = _push(cw, nev, E_KVOFF, 1.0)
                            nev = _push(cw, nev, E_PCREST, -1.0)
                    else:
                        Pu, Pw = _free_phase(pt, fct, t, yt)
                        ph = (1, Pu, Pw, mdummy)
                        nev = _push(cw, nev, E_GAPIN, -1.0)
                        dv = y[1] - y[3]
                        if dv < 0.0:  # first guess: the time to separate at this rate
                            h0 = min(hcap, max(2.0 * (y[0] - d - y[2] + eg) / -dv, hmin))
                        nev = _push(cw, nev, E_KVON, 1.0)
                        nev = _push(cw, nev, E_DUP, 1.0)
                if nev > 0:
                    nev = _push(cw, nev, E_CREST, -1.0)
                    nev = _push(cw, nev, E_WCREST, -1.0)
                    nev = _push(cw, nev, E_WCREST, 1.0)
                    if back_stop:
                        nev = _push(cw, nev, E_STOP, -1.0)
                    if has_l and armed:
                        nev = _push(cw, nev, E_ARRIVE, 1.0)
                    elif has_l and engaged:
                        nev = _push(cw, nev, E_LAND, -1.0)
                    cw[_CW_REC, 0] = umax
                    cw[_CW_REC, 1] = tmax
                    cw[_CW_REC, 2] = max(wmax, abs(y[2]))
                    cw[_CW_REC, 3] = pmax
                    free = ph[0] == 1
                    once_u = free and (unforced or par[_GAIN] == 0.0) and not (early and not inside)
                    once_w = free and (unforced or par[_GE] == 0.0)
                    hc = hcap_m if ph[0] == 2 else hcap
                    ctl = (early and not inside, pulse_end, we, hc, hmin, inside, fresh, h0)
                    ctl = ctl + (once_u, once_w)
                    t, fired, ip, yn = _cf_search(
                        pt, qt, code, vm, ph, t, t_end, ctl, cw, nev, te, ip, hist
                    )
                    for kk in range(4):
                        y[kk] = yn[kk]
                    fresh = False
                    umax = cw[_CW_REC, 0]
                    tmax = cw[_CW_REC, 1]
                    wmax = max(cw[_CW_REC, 2], abs(y[2]))
                    pmax = cw[_CW_REC, 3]
                    if code != 0 and inside:
                        pmax = max(pmax, _pforce(par, q, code, vm, y[0], y[1], y[2], y[3]))
                else:
                    # integrate the segment on one branch of the force (``cb``, :func:`_pforce`):
                    # none in flight, the Kelvin-Voigt force unclamped while pressed and none while
                    # unloaded inside; the surface, the clamp's zero (E_KVOFF / E_KVON) are events
                    cb = code if inside else 0
                    if inside and code == 1:
                        if pstate < 0:
                            dl = y[0] - d - y[2]
                            kvf = par[_KKV] * dl + par[_CKV] * (y[1] - y[3])
                            pstate = 1 if dl > 0.0 and kvf > 0.0 else 0
                        if pstate == 1:
                            cb = -1
                            if par[_CKV] > 0.0:  # undamped: the force's zero is the surface's
                                active[E_KVOFF] = True
                        else:
                            cb = 0
                            active[E_KVON] = True
                    _rhs(pt, sq, qt, cb, vm, is_held, fi, t, y, f)
                    h_abs = _first_step(
                        pt,
                        sq,
                        qt,
                        cb,
                        vm,
                        is_held,
                        fi,
                        t,
                        y,
                        f,
                        t_end,
                        max_step,
                        rtol,
                        atol,
                        ytmp,
                        tmp,
                    )
                    # the first step: Hairer's estimate (its 8th root of the tolerance is far too
                    # long against a contact's or the film's time scale), or a scale of the branch
                    if cb == -1:  # pressed: no longer than a fraction of the contact's period
                        kv_w = par[_KKV] / m + (par[_KKV] / par[_ME] if has_e else 0.0)
                        kv_r = par[_CKV] / m + (par[_CKV] / par[_ME] if has_e else 0.0)
                        h_abs = min(h_abs, _HKV / max(math.sqrt(kv_w), kv_r))
                    elif (
                        inside
                    ):  # unloaded inside: the time to part at this rate (as the closed form)
                        dv = y[1] - y[3]
                        if dv < 0.0:
                            h_abs = min(h_abs, max(2.0 * (y[0] - d - y[2] + eg) / -dv, 0.0))
                    elif h_fl > 0.0:  # a flight: the first step of the last one
                        h_abs = min(h_fl, max_step)
                    h_first = not inside
                    for e in range(_NEVI):
                        if active[e]:
                            g_old[e] = _event(
                                e, pt, sq, qt, cb, vm, inside, uh, is_held, fi, t, y, tmp
                            )
                    if code != 0 and inside:
                        pmax = max(pmax, _pforce(pt, qt, code, vm, y[0], y[1], y[2], y[3]))
                    if has_e:
                        wmax = max(wmax, abs(y[2]))
                    fired = _FNONE
                    t_stop = t
                    while t < t_end:
                        if steps >= max_steps:
                            status = 3
                            break
                        ok, t_new, h_next = _step(
                            pt,
                            sq,
                            qt,
                            cb,
                            vm,
                            is_held,
                            fi,
                            t,
                            y,
                            f,
                            h_abs,
                            t_end,
                            max_step,
                            rtol,
                            atol,
                            K,
                            y_new,
                            f_new,
                            ytmp,
                        )
                        if not ok:
                            status = 2
                            break
                        steps += 1
                        h = t_new - t
                        if h_first:
                            if t_new < t_end:
                                h_fl = h
                            h_first = False
                        have_dense = False
                        n0 = y_new[0]
                        n1 = y_new[1]
                        n2 = y_new[2]
                        n3 = y_new[3]
                        for e in range(_NEVI):
                            if not active[e]:
                                continue
                            if e == E_PDOT:  # from the step's last stage, f_new
                                g_new[e] = _pdot(
                                    pt,
                                    qt,
                                    cb,
                                    vm,
                                    n0,
                                    n1,
                                    n2,
                                    n3,
                                    f_new[0],
                                    f_new[1],
                                    f_new[2],
                                    f_new[3],
                                )
                            elif e == E_KVON or e == E_KVOFF:
                                g_new[e] = _gkv(e, pt, n0, n1, n2, n3)
                            elif e == E_RELEASE or e == E_PULL or e >= _NEV:
                                g_new[e] = _event(
                                    e,
                                    pt,
                                    sq,
                                    qt,
                                    cb,
                                    vm,
                                    inside,
                                    uh,
                                    is_held,
                                    fi,
                                    t_new,
                                    y_new,
                                    tmp,
                                )
                            else:
                                g_new[e] = _gstate(e, pt, inside, n0, n1, n2, n3)
                        # roots in this step
                        nr = 0
                        for e in range(_NEVI):
                            if not active[e]:
                                continue
                            ga = g_old[e]
                            gb = g_new[e]
                            up = ga <= 0.0 and gb >= 0.0
                            down = ga >= 0.0 and gb <= 0.0
                            dr = _DIR[e]
                            if e == E_GAP:
                                dr = -1.0 if inside else 1.0
                            if (up and dr > 0) or (down and dr < 0) or ((up or down) and dr == 0):
                                if not have_dense:
                                    _dense_build(
                                        pt,
                                        sq,
                                        qt,
                                        cb,
                                        vm,
                                        is_held,
                                        fi,
                                        t,
                                        h,
                                        y,
                                        y_new,
                                        f_new,
                                        K,
                                        F,
                                        ytmp,
                                    )
                                    have_dense = True
                                ctx = (pt, sq, qt, cb, vm, inside, uh, is_held, fi)
                                dense = (F, y, t, h, bw)
                                tr = _brent(e, ctx, dense, t, t_new, ga, gb)
                                nr = _insert(rt, rk, nr, tr, e)
                        # the first terminal root ends the segment
                        t_stop = t_new
                        fired = _FNONE
                        for r in range(nr):
                            e = rk[r]
                            term = _TERM[e] or (e == E_CREST and crest_terminal)
                            if term:
                                t_stop = rt[r]
                                fired = _FIRED[e]
                                nr = r + 1
                                break
                        # a crest past the gap or the armed latch that no sign change showed
                        if not is_held:
                            for r in range(nr):
                                e = rk[r]
                                if e != E_CREST and e != E_DCREST:
                                    continue
                                tq = rt[r]
                                if tq > t_stop:
                                    break
                                _dense_eval(F, y, t, h, tq, ys)
                                hit = -1
                                if not inside and ys[0] - d - ys[2] >= 0.0:
                                    hit = E_GAP
                                elif armed and ys[0] - par[_LPOS] - EPS_GAP * par[_LPOS] >= 0.0:
                                    hit = E_ARRIVE
                                if hit < 0:
                                    continue
                                ffire = _FGAP if hit == E_GAP else _FARRIVE
                                if tq == t_stop and fired == ffire:
                                    break
                                ga = _event(
                                    hit, pt, sq, qt, cb, vm, inside, uh, False, fi, t, y, tmp
                                )
                                if ga < 0.0:
                                    gb = _event(
                                        hit, pt, sq, qt, cb, vm, inside, uh, False, fi, tq, ys, tmp
                                    )
                                    ctx = (pt, sq, qt, cb, vm, inside, uh, False, fi)
                                    dense = (F, y, t, h, bw)
                                    tr = _brent(hit, ctx, dense, t, tq, ga, gb)
                                else:
                                    tr = t
                                if tr <= t_stop:
                                    t_stop = tr
                                    fired = ffire
                                break
                        # unloaded inside a Kelvin-Voigt contact: a trough of delta below the gap
                        # inside the step (the bodies part and meet again within it: no sign change
                        # of the gap at its ends; the trough of the reference path)
                        if cb == 0 and inside and y[1] - y[3] < 0.0 and n1 - n3 >= 0.0:
                            if not have_dense:
                                _dense_build(
                                    pt,
                                    sq,
                                    qt,
                                    cb,
                                    vm,
                                    is_held,
                                    fi,
                                    t,
                                    h,
                                    y,
                                    y_new,
                                    f_new,
                                    K,
                                    F,
                                    ytmp,
                                )
                                have_dense = True
                            ctx = (pt, sq, qt, cb, vm, inside, uh, is_held, fi)
                            dense = (F, y, t, h, bw)
                            tq = _brent(E_DCREST, ctx, dense, t, t_new, y[1] - y[3], n1 - n3)
                            if tq < t_stop:
                                gq = _ev_at(E_GAP, ctx, dense, tq, ys, tmp)
                                if gq < 0.0:
                                    t_stop = _brent(E_GAP, ctx, dense, t, tq, g_old[E_GAP], gq)
                                    fired = _FGAP
                        # early stop at a crest after the pulse the electrode can no longer reach
                        if early and not inside and has_e and not is_held:
                            for r in range(nr):
                                if rk[r] != E_CREST:
                                    continue
                                tq = rt[r]
                                if tq > t_stop:
                                    break
                                if tq >= pulse_end:
                                    _dense_eval(F, y, t, h, tq, ys)
                                    if ys[0] - d + math.hypot(ys[2], ys[3] / we) < 0.0:
                                        t_stop = tq
                                        fired = _FCREST
                                        break
                        # non-terminal records up to t_stop
                        for r in range(nr):
                            tq = rt[r]
                            if tq > t_stop:
                                continue
                            e = rk[r]
                            if e == E_CREST or e == E_WCREST or e == E_PDOT:
                                _dense_eval(F, y, t, h, tq, ys)
                                if e == E_CREST:
                                    if ys[0] > umax:
                                        umax = ys[0]
                                        tmax = tq
                                elif e == E_WCREST:
                                    wmax = max(wmax, abs(ys[2]))
                                else:
                                    pmax = max(
                                        pmax, _pforce(pt, qt, code, vm, ys[0], ys[1], ys[2], ys[3])
                                    )
                        # history samples in [t, t_stop)
                        if ip < nte and te[ip] < t_stop:
                            if not have_dense:
                                _dense_build(
                                    pt,
                                    sq,
                                    qt,
                                    cb,
                                    vm,
                                    is_held,
                                    fi,
                                    t,
                                    h,
                                    y,
                                    y_new,
                                    f_new,
                                    K,
                                    F,
                                    ytmp,
                                )
                                have_dense = True
                            while ip < nte and te[ip] < t_stop:
                                if te[ip] >= t:
                                    _dense_eval(F, y, t, h, te[ip], ys)
                                    _sample(
                                        hist,
                                        ip,
                                        ys,
                                        _pforce(pt, qt, code, vm, ys[0], ys[1], ys[2], ys[3]),
                                    )
                                ip += 1
                        if t_stop < t_new:
                            _dense_eval(F, y, t, h, t_stop, ys)
                            for kk in range(4):
                                y[kk] = ys[kk]
                            t = t_stop
                            if fired == _FGAP:
                                # on the side the contact enters or leaves to: the dense output's
                                # delta at its root is within the step's error of u (a long step
                                # of a flight inside the contact), not within the gap's EPS_GAP
                                if inside:
                                    y[0] = min(y[0], d + y[2] - eg)
                                else:
                                    y[0] = max(y[0], d + y[2] + eg)
                        else:
                            for kk in range(4):
                                y[kk] = y_new[kk]
                                f[kk] = f_new[kk]
                            t = t_new
                        if has_e:
                            wmax = max(wmax, abs(y[2]))
                        if code != 0 and inside:
                            pmax = max(pmax, _pforce(pt, qt, code, vm, y[0], y[1], y[2], y[3]))
                        if fired != _FNONE:
                            break
                        for e in range(_NEVI):
                            g_old[e] = g_new[e]
                        h_abs = h_next
                events += 1
                if status != 0:
                    break
                # state change at the terminal event
                if fired == _FGAP:
                    if inside:
                        if nc <= slots:
                            coff[nc - 1] = t
                        else:
                            ov[nov - 1, 2] = t
                        dt = t - on_t
                        cdur += dt
                        if nc == 1:
                            first = dt
                        inside = False
                        pstate = -1
                    else:
                        if nc < slots:
                            con[nc] = t
                        else:  # beyond the row's slots: the overflow store (row, on, off)
                            ov = _overflow_room(ov, nov)
                            ov[nov, 0] = row
                            ov[nov, 1] = t
                            nov += 1
                        nc += 1
                        on_t = t
                        pstate = 1  # delta rises through the gap: the force rises from zero
                        vm = y[1] - y[3]
                        if math.isnan(closure):
                            closure = t
                        inside = True
                        if code != 0:
                            pmax = max(pmax, _pforce(par, q, code, vm, y[0], y[1], y[2], y[3]))
                elif fired == _FCREST:
                    if y[0] > umax:
                        umax = y[0]
                        tmax = t
                    break
                elif fired == _FSTOP:
                    y[0] = 0.0
                    y[1] = 0.0
                    held = 1
                elif fired == _FARRIVE:
                    engaged = True
                    armed = False
                    if math.isnan(latch_time):
                        latch_time = t
                elif fired == _FLAND:
                    y[0] = par[_LPOS]
                    y[1] = 0.0
                    held = 2
                elif fired == _FSNAP:
                    pulled_in = True
                    pull_in_time = t
                    if math.isnan(closure):
                        closure = t
                    break
                elif fired == _FRELEASE:
                    held = 0
                elif fired == _FKVOFF:
                    pstate = 0
                    fresh = True
                elif fired == _FKVON:
                    pstate = 1
                    fresh = True
                elif fired == _FPULL:
                    held = 0
                    engaged = False
                    armed = par[_LRESET] != 0.0
                    y[0] = par[_LPOS]
                if events >= max_events:
                    status = 1
                    break
            # finish
            if nte > 0:
                while ip < nte and te[ip] <= t:
                    if te[ip] >= 0.0:
                        _sample(hist, ip, y, _pforce(par, q, code, vm, y[0], y[1], y[2], y[3]))
                    ip += 1
            if y[0] > umax:
                umax = y[0]
                tmax = t
            wmax = max(wmax, abs(y[2]))
            if inside:
                if nc <= slots:
                    coff[nc - 1] = t
                else:
                    ov[nov - 1, 2] = t
                dt = t - on_t
                cdur += dt
                if nc == 1:
                    first = dt
            horizon = t if early else min(t, hz)
            if par[_NOEQ] != 0.0:
                horizon = 0.0 if early else hz
            of[0] = closure
            of[1] = umax
            of[2] = tmax
            of[3] = cdur
            of[4] = first
            of[5] = pmax
            of[6] = horizon
            of[7] = wmax
            of[8] = latch_time
            of[9] = pull_in_time
            oi[0] = nc
            oi[1] = status
            oi[2] = steps
            oi[3] = 1 if (engaged and has_l) else 0
            oi[4] = 1 if pulled_in else 0
        return ov[:nov]

    @jit
    def _batch(idx, par, Q, edges, coef, cfg, lam, V, Vi, te, of, oi, con, coff, hist):
        """The cases ``idx`` of the batch (rows of the outputs): :func:`_case` on one set of
        work arrays; returns the contact intervals beyond the rows' slots, ``(row, on, off)``
        in the order they occurred."""
        return _case(
            idx, par, Q, edges, coef, cfg, lam, V, Vi, te, of, oi, con, coff, hist, _work()
        )


def _threads(n: int) -> int:
    """Worker threads: ``GSWITCH_THREADS`` or the cores, and no more than ``n / 16``."""
    env = os.environ.get("GSWITCH_THREADS")
    if env:
        cores = int(env)
    elif hasattr(os, "sched_getaffinity"):
        cores = len(os.sched_getaffinity(0))
    else:  # pragma: no cover
        cores = os.cpu_count() or 1
    return max(1, min(cores, n // 16))


def _params(inp: ExtendedInput, atol: float) -> np.ndarray:
    """The parameter rows (n, _NPAR) of a batch."""
    b = inp.base
    n = b.mass.shape[0]
    base = (b.mass, b.stiffness, b.damping, b.gap, b.preload, b.gain, b.back_stop)
    cols = dict(zip((_M, _K, _C, _D, _F0, _GAIN, _STOP), base, strict=True))
    cols.update({_ME: 1.0, _BG: np.inf, _USNAP: np.inf, _LPOS: np.inf, _LREL: np.inf})
    cols.update({_HZ: b.horizon, _ATOL: atol, _IM: 1.0 / b.mass, _IME: 1.0})
    e = inp.electrode
    if e is not None:
        keys = ("mass", "stiffness", "damping", "gain")
        cols.update(zip((_ME, _KE, _CE, _GE), (e[k] for k in keys), strict=True))
        cols[_IME] = 1.0 / e["mass"]
        cols[_HAS_E] = 1.0
    s = inp.squeeze
    if s is not None:
        keys = ("thickness", "viscosity", "mean_free_path")
        cols.update(zip((_H0, _MU, _LAMBDA), (s[k] for k in keys), strict=True))
        cols.update({_HAS_SQ: 1.0, _RAREFIED: float(s["rarefaction"])})
        cols[_VB] = veijola_scale(s["mean_free_path"])
        if s["geometry"] == "perforated":
            cell, hole = perforated_cell(s["hole_radius"], s["pitch"], s["plate_thickness"])
            cols.update({_PSHORT: np.minimum(s["length"], s["width"]), _PPITCH: s["pitch"]})
            cols.update({_PLONG: np.maximum(s["length"], s["width"]), _PCELL: cell, _PHOLE: hole})
        else:
            cols[_G] = s["factor"]
    bb = inp.bias
    if bb is not None:
        from ..electrostatic import static_equilibrium
        from .extended import PULL_IN_FRACTION

        cols.update({_HAS_B: 1.0, _BQ: bb["q"], _BG: bb["gap"]})
        cols[_USNAP] = bb["gap"] * (1.0 - PULL_IN_FRACTION)
        if bb["start"] == "equilibrium":
            u0 = np.array(
                [
                    static_equilibrium(
                        float(b.stiffness[i]),
                        float(bb["gap"][i]),
                        1.0,
                        1.0,
                        permittivity=2.0 * float(bb["q"][i]),
                        preload=float(b.preload[i]),
                        back_stop=bool(b.back_stop[i]),
                    )
                    for i in range(n)
                ]
            )
            cols.update({_NOEQ: np.isnan(u0), _U0: np.where(np.isnan(u0), 0.0, u0)})
    la = inp.latch
    if la is not None:
        cols.update({_HAS_L: 1.0, _LPOS: la["position"], _LREL: la["release_force"]})
        cols[_LRESET] = float(la["reset"])
    par = np.zeros((n, _NPAR))
    for j, value in cols.items():
        par[:, j] = value
    return par


def _modes(inp: ExtendedInput, par: np.ndarray, Q: np.ndarray, code: int):
    """Eigenpairs of the pair pressed by a Kelvin-Voigt contact, for the modal closed form.

    ``A = V diag(lam) V^-1`` (:func:`gswitch.electrode.pair_matrix`), one batched
    ``numpy.linalg.eig`` for the batch. A case uses them (``par[_MODAL] = 1``) when its
    eigenvectors are well conditioned (``cond V <= _MODAL_COND`` in the state scaled to one
    rate: a near-defective pair, such as critical damping, would lose ``cond V`` ulps) and
    its modes are not too far apart (slowest over fastest ``>= _MODAL_SPREAD``: a nearly
    immovable electrode, whose particular and free parts cancel); else its contacts are
    integrated. Returns ``(lam, V,
    Vi)``, complex, (n, 4), (n, 4, 4), (n, 4, 4); sets ``par[:, _MODAL]``.
    """
    from ..electrode import pair_matrix

    n = par.shape[0]
    lam = np.zeros((n, 4), complex)
    V = np.zeros((n, 4, 4), complex)
    Vi = np.zeros((n, 4, 4), complex)
    if inp.electrode is None or code != 1:
        return lam, V, Vi
    p = par.T
    A = pair_matrix(p[_M], p[_K], p[_C], p[_ME], p[_KE], p[_CE], Q[:, 0], Q[:, 1])
    good = np.isfinite(A).all(axis=(1, 2))
    if not good.any():
        return lam, V, Vi
    Ag = A[good]
    if (Ag == Ag[:1]).all():  # one mechanics for the batch (a pulse sweep): one decomposition
        rows, inv = Ag[:1], np.zeros(Ag.shape[0], np.int64)
    else:
        rows, inv = Ag, np.arange(Ag.shape[0])
    lg, Vg = np.linalg.eig(rows)
    with np.errstate(all="ignore"):
        Vig = np.linalg.inv(Vg)
        am = np.abs(lg)
        spread = am.min(axis=1) / am.max(axis=1)
        # the condition of the eigenvectors in the state scaled to one rate (u, u'/s, w, w'/s),
        # in the Frobenius norm (an upper bound of the 2-norm's)
        sc = np.sqrt(am.min(axis=1) * am.max(axis=1))
        D = np.stack([np.ones_like(sc), sc, np.ones_like(sc), sc], 1)[..., None]
        cond = np.linalg.norm(Vg / D, axis=(1, 2)) * np.linalg.norm(
            Vig * np.swapaxes(D, 1, 2), axis=(1, 2)
        )
    ok = (np.isfinite(cond) & (cond <= _MODAL_COND) & (spread >= _MODAL_SPREAD))[inv.ravel()]
    idx = np.flatnonzero(good)[ok]
    sel = inv.ravel()[ok]
    lam[idx] = lg[sel]
    V[idx] = Vg[sel]
    Vi[idx] = Vig[sel]
    par[idx, _MODAL] = 1.0
    return lam, V, Vi


def _launch(idx, args_pre, t_eval, hist):
    """Run the cases ``idx``: the summary rows and every contact interval [s].

    Returns ``of, oi, c_on, c_off``; ``c_on``/``c_off`` (r, k) hold each case's intervals, ``k``
    the most any case had (at least 1), NaN-padded. The first ``_SLOTS`` of a case are written
    into its row by the kernel, the rest come from the slices' overflow stores.
    """
    r = idx.size
    of = np.zeros((r, 10))
    oi = np.zeros((r, 5), np.int64)
    con = np.full((r, _SLOTS), np.nan)
    coff = np.full((r, _SLOTS), np.nan)

    def go(lo, hi):
        ov = _batch(
            idx[lo:hi], *args_pre, t_eval, of[lo:hi], oi[lo:hi], con[lo:hi], coff[lo:hi], hist
        )
        return lo, ov

    nt = _threads(r)
    if nt == 1:
        parts = [go(0, r)]
    else:  # the kernel releases the GIL; interleaved slices keep the loads even
        cuts = np.linspace(0, r, 4 * nt + 1).astype(int)
        with ThreadPoolExecutor(nt) as pool:
            parts = list(pool.map(lambda j: go(cuts[j], cuts[j + 1]), range(4 * nt)))
    nc = oi[:, 0]
    kmax = max(1, int(nc.max(initial=0)))
    if kmax <= _SLOTS:
        return of, oi, con[:, :kmax].copy(), coff[:, :kmax].copy()
    c_on = np.full((r, kmax), np.nan)
    c_off = np.full((r, kmax), np.nan)
    c_on[:, :_SLOTS] = con
    c_off[:, :_SLOTS] = coff
    ov = np.concatenate([p[1] for p in parts if p[1].shape[0]])
    rows = np.concatenate([p[1][:, 0].astype(np.int64) + p[0] for p in parts if p[1].shape[0]])
    # the intervals of a row are stored in order: the j-th of a row is its contact _SLOTS + j
    order = np.argsort(rows, kind="stable")
    rows, ov = rows[order], ov[order]
    start = np.searchsorted(rows, rows, side="left")
    col = _SLOTS + np.arange(rows.size) - start
    c_on[rows, col] = ov[:, 1]
    c_off[rows, col] = ov[:, 2]
    return of, oi, c_on, c_off


def run(inp: ExtendedInput, *, atol: float = 1e-18) -> dict[str, np.ndarray]:
    """Run an extended batch through the compiled kernel.

    Parameters
    ----------
    inp : ExtendedInput
        The batch (:func:`gswitch.engine.extended.prepare`); the integrator's relative
        tolerance is ``inp.base.rtol`` [-], histories are recorded at ``inp.t_eval`` (n, m) [s].
    atol : float
        Absolute tolerance on the displacements [m] (velocities: times the fastest rate).

    Returns
    -------
    dict
        The keys of :func:`gswitch.engine.extended.run` (``closed``, ``closure_time`` [s],
        ``max_displacement`` [m], ``time_of_max`` [s], ``contact_duration`` [s],
        ``first_contact_duration`` [s], ``bounces``, ``n_contacts``, ``peak_contact_force``
        [N], ``contact_on``/``contact_off`` (n, k) [s], ``status``, ``horizon`` [s], ``steps``,
        ``max_electrode_deflection`` [m], ``latched``, ``latch_time`` [s], ``pulled_in``,
        ``pull_in_time`` [s]); with ``t_eval`` also ``displacement``, ``velocity``,
        ``contact_force``, ``electrode_deflection``, ``electrode_velocity``.
    """
    b = inp.base
    n = b.mass.shape[0]
    kind = b.contact_kind
    code = 0 if kind is None else int(kind.code)
    Q = np.zeros((n, 4)) if kind is None else kind.pack(b.contact, n)
    fo = b.forcing
    c = np.ascontiguousarray
    par = _params(inp, atol)
    t_eval = np.zeros((0, 0)) if inp.t_eval is None else c(inp.t_eval, float)
    n_t = t_eval.shape[1] if t_eval.shape[0] else 0
    hist = np.full((t_eval.shape[0], 5, n_t), np.nan)
    hist[:, 2] = 0.0
    cfg = (code, bool(b.early_stop), float(b.rtol), int(b.max_events), int(b.max_steps))
    coef = np.stack([fo.c0, fo.c1, fo.s, fo.c, fo.w], axis=1)
    if code == 1:
        par[:, _KKV] = Q[:, 0]
        par[:, _CKV] = Q[:, 1]
    lam, V, Vi = _modes(inp, par, Q, code)
    args_pre = (c(par), c(Q, float), c(fo.edges, float), c(coef, float), cfg, lam, V, Vi)
    idx = np.arange(n, dtype=np.int64)
    of, oi, c_on, c_off = _launch(idx, args_pre, t_eval, hist)
    out = case_outputs(of, oi, oi[:, 0])
    out.update(
        contact_on=c_on,
        contact_off=c_off,
        max_electrode_deflection=of[:, 7],
        latched=oi[:, 3].astype(bool),
        latch_time=of[:, 8],
        pulled_in=oi[:, 4].astype(bool),
        pull_in_time=of[:, 9],
    )
    if inp.t_eval is not None:
        out.update(
            displacement=hist[:, 0],
            velocity=hist[:, 1],
            contact_force=hist[:, 2],
            electrode_deflection=hist[:, 3],
            electrode_velocity=hist[:, 4],
        )
    return out
