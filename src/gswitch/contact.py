"""Contact laws of the electrode: force ``P(delta, delta')`` once the moving contact meets it.

``delta = u - d`` is the penetration [m] and ``delta'`` its rate [m/s]; ``v_minus`` is the
approach speed at the start of the current contact [m/s]. Every law is clamped at zero: an
electrode pushes, it never pulls.

Each law is written once, here: a class (validated SI fields, docs) and a scalar force function
``P(q, delta, delta', v-)`` of its packed parameter row ``q`` (:meth:`ContactLaw.pack`), compiled
with numba on first use (:func:`compiled`). The compiled engine calls it through
:func:`law_force` (dispatch on the class's ``code``), and the numpy :meth:`ContactLaw.kernel`
used by the reference path loops the same function over arrays. Adding a law means adding its
class, its force function and one line of :func:`law_force`, all in this module.

Sources
-------
- MSC Software, *Adams Solver help: IMPACT function* and *Adams View help: Contact Parameters*
  (default stiffness 1e5 N/mm, exponent 2.2, damping 10 N s/mm, penetration depth 0.1 mm).
- K. H. Hunt, F. R. E. Crossley, "Coefficient of restitution interpreted as damping in
  vibroimpact", J. Appl. Mech. 42 (1975) 440, doi:10.1115/1.3423596.
- H. M. Lankarani, P. E. Nikravesh, "A contact force model with hysteresis damping for impact
  analysis of multibody systems", J. Mech. Des. 112 (1990) 369, doi:10.1115/1.2912617.
- P. Flores, M. Machado, M. T. Silva, J. M. Martins, "On the continuous contact force models for
  soft materials in multibody dynamics", Multibody Syst. Dyn. 25 (2011) 357,
  doi:10.1007/s11044-010-9237-4.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np

from .errors import InputError, check_array
from .fma import fma
from .fma import register as register_fma

__all__ = [
    "ContactLaw",
    "Impact",
    "HuntCrossley",
    "LankaraniNikravesh",
    "Flores",
    "KelvinVoigt",
    "step",
    "law_force",
    "law_force_raw",
    "compiled",
    "NPACK",
    "LAWS",
    "get_law",
]

ADAMS_DEFAULT_STIFFNESS = 1.0e5 * 1000.0**2.2  # 1e5 N/mm^2.2 in N/m^2.2 [Adams View help]
ADAMS_DEFAULT_DAMPING = 1.0e4  # 10 N s/mm = 1e4 N s/m [Adams View help]
ADAMS_DEFAULT_PENETRATION = 1.0e-4  # 0.1 mm [Adams View help]

#: Length of a packed parameter row ``q`` (see :meth:`ContactLaw.pack`).
NPACK = 4


def step(x, x0: float, h0, x1, h1):
    """Adams STEP function: cubic blend from ``h0`` at ``x0`` to ``h1`` at ``x1``.

    .. math:: \\mathrm{STEP} = h_0 + (h_1 - h_0) D^2 (3 - 2D), \\quad
              D = \\mathrm{clip}((x - x_0)/(x_1 - x_0), 0, 1)

    Parameters
    ----------
    x : array_like
        Argument.
    x0, x1 : float or array_like
        Start and end of the blend, ``x1 > x0``.
    h0, h1 : float or array_like
        Values before ``x0`` and after ``x1``.

    Returns
    -------
    ndarray
        The blended value.

    Examples
    --------
    >>> float(step(0.5, 0.0, 0.0, 1.0, 1.0))
    0.5
    """
    d = np.clip((np.asarray(x, dtype=float) - x0) / (np.asarray(x1) - x0), 0.0, 1.0)
    return h0 + (np.asarray(h1) - h0) * d * d * (3.0 - 2.0 * d)


# ----------------------------------------------------------------------------- force functions
# One scalar function per law, P(q, delta, delta', v-) [N], q the packed row of the law, before
# the clamp at zero (the max(0, ...) of each formula below is applied once, in law_force).
def _power(pen, e):
    # pen^e for pen > 0 as exp(e ln pen): relative error below ~|e ln pen| ulp (5e-15 at
    # pen ~ 1e-9 m, e = 2.2), far below any integration tolerance, and about twice as fast as
    # the C library's correctly rounded pow in the compiled kernels (Impact: ~7 % a case)
    return math.exp(e * math.log(pen))


def power_series(e):
    """The binomial series of ``(1 + x)^e`` to degree 10 and its radius, for
    :func:`power_near`: ``(X, c_1, ..., c_10)``, ``c_n = binom(e, n)`` [-].

    On ``|x| <= X`` the truncated tail is below half an ulp of the sum (``2^-54``): for
    ``-1 <= e <= 23`` the coefficients' ratios ``|c_{n+1} / c_n| = |e - n| / (n + 1)`` are at
    most 1 from ``n = 11`` on, so the tail is at most ``|c_11| X^11 / (1 - X)``, and ``X`` is
    where that bound is ``2^-54`` (at most 1/8, so ``1 - X >= 7/8``). ``X = 0`` (never the
    series) for an exponent outside that range."""
    c1 = e
    c2 = c1 * (e - 1.0) / 2.0
    c3 = c2 * (e - 2.0) / 3.0
    c4 = c3 * (e - 3.0) / 4.0
    c5 = c4 * (e - 4.0) / 5.0
    c6 = c5 * (e - 5.0) / 6.0
    c7 = c6 * (e - 6.0) / 7.0
    c8 = c7 * (e - 7.0) / 8.0
    c9 = c8 * (e - 8.0) / 9.0
    c10 = c9 * (e - 9.0) / 10.0
    c11 = abs(c10 * (e - 10.0) / 11.0)
    X = 0.125
    if not -1.0 <= e <= 23.0:
        X = 0.0
    elif c11 > 0.0:
        X = min(X, (2.0**-54 * 0.875 / c11) ** (1.0 / 11.0))
    return (X, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10)


def power_ref(pen0, cs):
    """The reference of :func:`power_near` at the penetration ``pen0`` [m] (``cs``:
    :func:`power_series` of the exponent ``e``): ``(1 / pen0, pen0^e, pen0^e c_1, ...,
    pen0^e c_10)`` (the series' coefficients scaled by the power there); at ``pen0 <= 0``
    ``1 / pen0`` is NaN (the series never used)."""
    if pen0 > 0.0:
        return power_ref_at(pen0, _power(pen0, cs[1]), cs)
    return power_ref_at(math.nan, 0.0, cs)


def power_ref_at(pen0, pe0, cs):
    """:func:`power_ref` with the power ``pe0 = pen0^e`` given (NaN ``pen0``: never used)."""
    return (
        1.0 / pen0,
        pe0,
        pe0 * cs[1],
        pe0 * cs[2],
        pe0 * cs[3],
        pe0 * cs[4],
        pe0 * cs[5],
        pe0 * cs[6],
        pe0 * cs[7],
        pe0 * cs[8],
        pe0 * cs[9],
        pe0 * cs[10],
    )


def _estrin10(c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, x):
    # c0 + c1 x + ... + c10 x^10 by Estrin's scheme in fused multiply-adds (a latency of ~4):
    # the one evaluation of the binomial series (power_near's scaled coefficients, power_far's)
    x2 = x * x
    x4 = x2 * x2
    a0 = fma(c1, x, c0)
    a1 = fma(c3, x, c2)
    a2 = fma(c5, x, c4)
    a3 = fma(c7, x, c6)
    a4 = fma(c9, x, c8)
    b0 = fma(a1, x2, a0)
    b1 = fma(a3, x2, a2)
    b2 = fma(c10, x2, a4)
    return fma(b2, x4 * x4, fma(b1, x4, b0))


def power_near(pen, x, ref, cs, T, o, exact):
    """``pen^e`` [m^e] for ``pen > 0`` near the reference ``ref = power_ref(pen0, cs)``:
    ``pen0^e (1 + x)^e``, ``x = (pen - pen0) / pen0`` [-] (the caller's, from the increment
    ``pen - pen0`` times ``1 / pen0``: within ~2 ulp of itself), by the series ``cs =
    power_series(e)`` where ``|x| <= X`` (Estrin's scheme: a latency of ~4 fused
    multiply-adds, against the ``log`` and ``exp`` of :func:`_power`), else by the anchors'
    table ``T[o:]`` (:func:`power_far` of ``1 + x``: no ``log, exp`` either) where the ratio
    ``1 + x`` lies in its range, else :func:`_power` if ``exact``, NaN if not (a caller that
    has the series only: no call of ``log, exp`` in its code, so none of its registers saved
    around one).

    Its multiply-adds are fused (:func:`gswitch.fma.fma`, rounded once). Error for
    ``|x| <= X <= 1/8``: ``x``'s own ~2 ulp move ``(1 + x)^e`` by ``< e |x| 2^-51 / (1 - X)``
    relative (0.3 ulp at ``e = 2.2``, ``X = 0.069``); the truncation is below half an ulp
    (:func:`power_series`); the sum's roundings (its terms past the first are at most ``|e x|
    + ...`` of it) and the scaled coefficients' are a few ulp: within a few ulp of ``pen0^e
    (pen / pen0)^e``, with the reference's own error (``_power``: ``|e ln pen0|`` ulp). The
    table's error: :func:`power_far`, with the rounding of ``1 + x`` (``e / 2`` ulp)."""
    if abs(x) <= cs[0]:
        return _estrin10(
            ref[1],
            ref[2],
            ref[3],
            ref[4],
            ref[5],
            ref[6],
            ref[7],
            ref[8],
            ref[9],
            ref[10],
            ref[11],
            x,
        )
    pf = power_far(1.0 + x, ref[1], cs, T, o)
    if pf == pf:
        return pf
    if exact:
        return _power(pen, cs[1])
    return math.nan


#: Entries of a power table (:func:`power_table`): the exponent, the powers of the anchors'
#: binary exponents ``2^E``, ``-8 <= E < 8``, and of their mantissas ``1 + (k + 1/2) / 16``.
POWER_TABLE = 33
# 1 / (1 + (k + 1/2) / 16): the anchors' mantissas' reciprocals (each rounded once)
_TAB_INV = np.array([32.0 / (33.0 + 2.0 * k) for k in range(16)])
# the anchors' reach: |y| <= (1/32) / (33/32) = 1/33, and fl(1/mid) adds at most an ulp
_TAB_REACH = (1.0 / 33.0) * (1.0 + 2.0**-52)


def power_table(e, cs, T, o):
    """Fill the anchors' table of :func:`power_far` for the exponent ``e`` [-] (``cs`` its
    :func:`power_series`) into ``T[o : o + POWER_TABLE]``: ``T[o] = e``, ``T[o + 1 + i] =
    (2^(i - 8))^e`` and ``T[o + 17 + k] = (1 + (k + 1/2) / 16)^e`` for ``i, k < 16``, each by
    the C library's ``pow`` (glibc: within 0.52 ulp). The anchors reach ``|y| <= 1/33``
    (:func:`power_far`); where the series' radius ``X`` is smaller (exponents outside about
    ``-0.7 ... 12``) the powers are NaN: the table is never used."""
    ok = cs[0] >= _TAB_REACH
    T[o] = e
    for i in range(16):
        T[o + 1 + i] = math.pow(2.0 ** (i - 8), e) if ok else math.nan
        T[o + 17 + i] = math.pow((33.0 + 2.0 * i) / 32.0, e) if ok else math.nan


def power_far(r, pe0, cs, T, o):
    """``pe0 r^e`` for a ratio ``2^-8 <= r < 2^8`` [-] by the anchors' table ``T[o:]``
    (:func:`power_table` of the exponent ``e``, ``cs`` its :func:`power_series`), NaN outside
    (or where the table is NaN): no ``log, exp``.

    ``r = 2^E m``, ``1 <= m < 2`` (its bits: ``E`` and the leading 4 bits ``k`` of ``m`` name
    the anchor ``a = 2^E mid``, ``mid = 1 + (k + 1/2) / 16``); ``r^e = (2^E)^e mid^e (1 +
    y)^e``, ``y = (m - mid) / mid``: ``m - mid`` is exact (Sterbenz) and at most 1/32, so
    ``|y| <= 1/33`` (times ``1 + 2^-53`` from the rounded ``1 / mid``), inside the series'
    radius (``power_table`` checks ``X >= 1/33``): its truncation is below half an ulp
    (:func:`power_series`). Error: the two table powers (0.52 ulp each) and the products
    ``pe0 (2^E)^e mid^e`` (1 ulp), ``y``'s own rounding (``e |y|`` of an ulp), the series'
    sum (Estrin, fused: ~``|e y|`` of an ulp past its first term) and the last multiply-add:
    within ~3 ulp of ``pe0 r^e`` (tested against mpmath)."""
    b = np.float64(r).view(np.int64)
    j = (b >> 48) - ((1023 - 8) << 4)  # 16 (E + 8) + k, for 2^-8 <= r < 2^8 in [0, 256)
    if j < 0 or j >= 256:
        return math.nan
    k = j & 15
    m = np.int64((b & 0x000FFFFFFFFFFFFF) | 0x3FF0000000000000).view(np.float64)
    y = (m - (33.0 + 2.0 * k) * 0.03125) * _TAB_INV[k]
    p = pe0 * T[o + 1 + (j >> 4)] * T[o + 17 + k]
    # (1 + y)^e = 1 + y s, s = c_1 + c_2 y + ... + c_10 y^9 (no degree-10 term: fma(0, y^2, a4)
    # is a4 exactly)
    s = _estrin10(cs[1], cs[2], cs[3], cs[4], cs[5], cs[6], cs[7], cs[8], cs[9], cs[10], 0.0, y)
    return fma(p, y * s, p)


def _impact_damping(q, pen):
    # q = (K, e, C_max, d_max): the damping coefficient STEP(pen, 0, 0, d_max, C_max) [N s/m]
    # (pen / d_max as a product with the reciprocal: a constant of the law, hoisted out of a
    # compiled loop; a division is ~3x the latency on the engine's stages' chain)
    x = min(pen * (1.0 / q[3]), 1.0)
    return q[2] * x * x * (3.0 - 2.0 * x)


def _impact_parts(q, pen, pe):
    # P = max(0, K pen^e + STEP(pen, 0, 0, d_max, C_max) pen'), pe = pen^e, pen > 0: the force
    # at zero rate and its slope in the rate (every law here is affine in pen': _affine)
    return q[0] * pe, _impact_damping(q, pen)


def _affine(f0, c1, dv):
    # a law's force from its parts (_impact_parts, ...): f0 + c1 pen', the one place the
    # parts are put together (the compiled stages fuse it: jit._stage8)
    return f0 + c1 * dv


def _impact_at(q, pen, dv, pe):
    f0, c1 = _impact_parts(q, pen, pe)
    return _affine(f0, c1, dv)


def _impact(q, pen, dv, vm):
    if pen <= 0.0:
        return 0.0
    return _impact_at(q, pen, dv, _power(pen, q[1]))


def _hertz_hysteresis_parts(q, vm, pe):
    # q = (K, n, alpha): P = max(0, K pen^n (1 + alpha pen'/v-)) = f0 + f0 (alpha / v-) pen',
    # f0 = K pen^n; v- <= 0: no damping term; pe = pen^n, pen > 0
    f0 = q[0] * pe
    return f0, (f0 * (q[2] / vm) if vm > 0.0 else 0.0)


def _hertz_hysteresis_at(q, pen, dv, vm, pe):
    f0, c1 = _hertz_hysteresis_parts(q, vm, pe)
    return _affine(f0, c1, dv)


def _hertz_hysteresis(q, pen, dv, vm):
    if pen <= 0.0:
        return 0.0
    return _hertz_hysteresis_at(q, pen, dv, vm, _power(pen, q[1]))


def _kelvin_voigt_parts(q, pen):
    # q = (K, C): P = max(0, K pen + C pen')
    return q[0] * pen, q[1]


def _kelvin_voigt(q, pen, dv, vm):
    if pen <= 0.0:
        return 0.0
    f0, c1 = _kelvin_voigt_parts(q, pen)
    return _affine(f0, c1, dv)


def law_force_raw(code, q, pen, dv, vm):
    """The law's force [N] before the clamp at zero: :func:`law_force` is its positive part.

    The same arguments as :func:`law_force`; 0 at ``pen <= 0`` and for code 0. Negative where a
    damping term outweighs the elastic one (the electrode would pull): the compiled engine
    integrates this smooth branch and locates its zero, where the clamp's kink lies."""
    if code == 1:
        return _kelvin_voigt(q, pen, dv, vm)
    if code == 2:
        return _impact(q, pen, dv, vm)
    if code == 3:
        return _hertz_hysteresis(q, pen, dv, vm)
    return 0.0


def law_force_raw_near(code, q, pen, x, dv, vm, ref, cs, T, o, exact):
    """:func:`law_force_raw` with the laws' power ``pen^e`` by :func:`power_near` about the
    reference ``ref`` (:func:`power_ref`; ``x = (pen - pen0) / pen0``; ``cs``:
    :func:`power_series` of the law's exponent, ``T[o:]`` its :func:`power_table`): the same
    force within a few ulp of the power, for the compiled engine's stages, whose penetrations
    lie near the step's start (``exact``: see :func:`power_near`)."""
    if pen <= 0.0:
        return 0.0
    if code == 2:
        return _impact_at(q, pen, dv, power_near(pen, x, ref, cs, T, o, exact))
    if code == 3:
        return _hertz_hysteresis_at(q, pen, dv, vm, power_near(pen, x, ref, cs, T, o, exact))
    return law_force_raw(code, q, pen, dv, vm)


def law_parts_near(code, q, pen, x, vm, ref, cs, T, o, exact):
    """:func:`law_force_raw_near` in its two parts, the force at zero rate and its slope in the
    rate (``(f0, c1)`` [N, N s/m]: every law here is affine in ``pen'``, the force ``f0 + c1
    pen'``), for the compiled engine's stages: their rate is the last to be known, and the
    force then one fused multiply-add away. The same arguments as :func:`law_force_raw_near`
    (no rate); ``(0, 0)`` at ``pen <= 0``. Each law's parts are written once, in its
    ``_parts`` function, which the force functions also put together (:func:`_affine`)."""
    if pen <= 0.0:
        return 0.0, 0.0
    if code == 2:
        return _impact_parts(q, pen, power_near(pen, x, ref, cs, T, o, exact))
    if code == 3:
        return _hertz_hysteresis_parts(q, vm, power_near(pen, x, ref, cs, T, o, exact))
    if code == 1:
        return _kelvin_voigt_parts(q, pen)
    return 0.0, 0.0


def law_force_raw_pe(code, q, pen, dv, vm, pe):
    """:func:`law_force_raw` with the laws' power ``pe = pen^e`` given (from
    :func:`law_power`)."""
    if pen <= 0.0:
        return 0.0
    if code == 2:
        return _impact_at(q, pen, dv, pe)
    if code == 3:
        return _hertz_hysteresis_at(q, pen, dv, vm, pe)
    return law_force_raw(code, q, pen, dv, vm)


def law_power(code, q, pen):
    """The law's power ``pen^e`` (:func:`_power`; Impact and the Hertz hysteresis laws, ``pen >
    0``), else 0."""
    if pen > 0.0 and (code == 2 or code == 3):
        return _power(pen, q[1])
    return 0.0


def law_power_near(code, q, pen, x, ref, cs, T, o, exact):
    """:func:`law_power` by :func:`power_near` about the reference ``ref`` (``x = (pen -
    pen0) / pen0``, ``cs`` and ``T[o:]``: the law's :func:`power_series` and
    :func:`power_table`; not ``exact``: NaN outside their reach), else 0."""
    if pen > 0.0 and (code == 2 or code == 3):
        return power_near(pen, x, ref, cs, T, o, exact)
    return 0.0


def law_series(code, q):
    """:func:`power_series` of the law's exponent (the laws with a power: Impact and the
    Hertz hysteresis laws), else that of exponent 1 (unused)."""
    if code == 2 or code == 3:
        return power_series(q[1])
    return power_series(1.0)


def law_table(code, q, cs, T, o):
    """The anchors' table of the law's power (:func:`power_table`) in ``T[o:]``, filled unless
    it holds the law's exponent already (the laws with a power: Impact and the Hertz
    hysteresis laws; ``cs``: :func:`law_series`)."""
    if (code == 2 or code == 3) and not T[o] == q[1]:
        power_table(q[1], cs, T, o)


def law_force(code, q, pen, dv, vm):
    """Contact force [N] of the law with ``code`` (packed row ``q``) at penetration ``pen``
    [m], rate ``dv`` [m/s] and approach speed ``vm`` [m/s]; 0 for code 0 (no law).

    The positive part of :func:`law_force_raw` (an electrode pushes, it never pulls)."""
    f = law_force_raw(code, q, pen, dv, vm)
    return f if f > 0.0 else 0.0


def _apply(code, Q, delta, dd, vm, out):
    for i in range(out.shape[0]):
        out[i] = law_force(code, Q[i], delta[i], dd[i], vm[i])


#: The force functions above, callees first: compiled in this order by :func:`compiled`.
_FORCE_FUNCTIONS = (
    "_power",
    "power_series",
    "power_ref_at",
    "power_ref",
    "power_table",
    "_estrin10",
    "power_far",
    "power_near",
    "_affine",
    "_kelvin_voigt_parts",
    "_kelvin_voigt",
    "_impact_damping",
    "_impact_parts",
    "_impact_at",
    "_impact",
    "_hertz_hysteresis_parts",
    "_hertz_hysteresis_at",
    "_hertz_hysteresis",
    "law_force_raw",
    "law_force_raw_near",
    "law_parts_near",
    "law_force_raw_pe",
    "law_power",
    "law_power_near",
    "law_series",
    "law_table",
    "law_force",
    "_apply",
)
#: Inlined in numba's IR into their callers (the stages' law with its power): left to LLVM,
#: the law call with the anchors' table stayed a call (an array argument, reference-counted).
_INLINE = frozenset(
    (
        "_estrin10",
        "power_far",
        "power_near",
        "law_force_raw_near",
        "law_parts_near",
        "law_power_near",
    )
)
_COMPILED: list[bool] = [False]


def compiled():
    """The compiled (numba) force dispatcher :func:`law_force`, compiled on first use.

    The force functions of this module are plain Python until this is called; it replaces them,
    in this module, by their numba-compiled versions (``cache=True``, ``nogil``), callees first so
    that the compiled :func:`law_force` calls compiled laws. Deferring it keeps ``import
    gswitch`` and the command line free of numba. Without numba the Python functions are kept.

    Returns
    -------
    callable
        ``law_force(code, q, pen, dv, vm)`` [N], callable from numba code.
    """
    if not _COMPILED[0]:
        try:
            from numba import njit
        except ImportError:  # pragma: no cover - numba is a dependency
            njit = None
        if njit is not None:
            register_fma()  # power_near's fused multiply-adds, compiled as llvm.fma
            space = globals()
            for name in _FORCE_FUNCTIONS:
                inline = "always" if name in _INLINE else "never"
                space[name] = njit(cache=True, nogil=True, inline=inline)(space[name])
        _COMPILED[0] = True
    return globals()["law_force"]


class ContactLaw:
    """Base of the contact laws. Subclasses are frozen dataclasses of SI floats or arrays.

    A subclass sets ``code`` (its branch of :func:`law_force`), ``linear`` and ``name``, and
    implements :meth:`packed`: its fields as the rows ``q`` its force function reads.
    """

    #: True when the law is linear in (delta, delta') so the engine can solve it in closed form.
    linear: bool = False
    #: Name used by the CLI and study files.
    name: str = ""
    #: Branch of :func:`law_force` that evaluates this law.
    code: int = 0
    #: Unit of each field [SI] (the one home of these units; files and the CLI parse quantities
    #: to them). ``N/m^e``: force per length to the law's ``exponent``.
    UNITS: ClassVar[dict[str, str]] = {}

    def force(self, delta, delta_dot, v_minus=None):
        """Contact force [N] for penetration ``delta`` [m], its rate [m/s] and approach speed.

        Parameters
        ----------
        delta : ndarray
            Penetration ``u - d`` [m]; the force is zero where it is <= 0.
        delta_dot : ndarray
            Penetration rate [m/s].
        v_minus : ndarray
            Approach speed at the start of the contact [m/s] (used by restitution laws).

        Returns
        -------
        ndarray
            Force [N], >= 0.
        """
        vm = 0.0 if v_minus is None else v_minus
        return self.kernel(self.arrays(), delta, delta_dot, vm)

    @classmethod
    def kernel(cls, p: dict, delta, delta_dot, v_minus):
        """Force [N] from a dict of the law's fields ``p`` (arrays broadcasting with delta).

        Evaluates the law's one force function (:func:`law_force`) element-wise.
        """
        arrs = [np.asarray(x, dtype=float) for x in (delta, delta_dot, v_minus)]
        shape = np.broadcast_shapes(*(a.shape for a in arrs), *(np.shape(v) for v in p.values()))
        n = int(np.prod(shape))
        Q = cls.pack(p, n, shape)
        flat = [np.ascontiguousarray(np.broadcast_to(a, shape)).ravel() for a in arrs]
        out = np.empty(n)
        compiled()
        globals()["_apply"](cls.code, Q, flat[0], flat[1], flat[2], out)
        return out.reshape(shape) if shape else out[0]

    @classmethod
    def pack(cls, p: dict, n: int, shape=None) -> np.ndarray:
        """Packed parameter rows ``q`` (shape ``(n, NPACK)``) of ``n`` cases from field arrays.

        Parameters
        ----------
        p : dict
            The law's fields (name -> float or array broadcasting to ``shape``).
        n : int
            Number of cases.
        shape : tuple, optional
            Batch shape (default ``(n,)``).
        """
        shape = (n,) if shape is None else shape
        cols = cls.packed(
            {k: np.broadcast_to(np.asarray(v, float), shape).ravel() for k, v in p.items()}
        )
        Q = np.zeros((n, NPACK))
        for j, col in enumerate(cols):
            Q[:, j] = col
        return Q

    @staticmethod
    def packed(p: dict) -> tuple:
        """The columns of ``q`` from the field arrays ``p`` (defined by each law)."""
        raise NotImplementedError

    def arrays(self) -> dict[str, np.ndarray | float]:
        """Numeric fields as a dict (name -> value)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}  # type: ignore[arg-type]

    def replace(self, **changes) -> ContactLaw:
        """A copy with some fields changed."""
        vals = self.arrays()
        unknown = set(changes) - set(vals)
        if unknown:
            raise InputError(
                f"{type(self).__name__} has no field {sorted(unknown)[0]!r}; "
                f"fields are {sorted(vals)}"
            )
        vals.update(changes)
        return type(self)(**vals)


@dataclass(frozen=True)
class Impact(ContactLaw):
    """ADAMS IMPACT contact law (the paper's "Impact" algorithm).

    .. math:: P = \\max\\left(0,\\; K \\delta^e + \\mathrm{STEP}(\\delta, 0, 0, d_{max},
              C_{max})\\, \\dot\\delta\\right), \\quad \\delta > 0

    Parameters
    ----------
    stiffness : float
        ``K`` [N/m^e]. Default: the Adams default 1e5 N/mm^2.2 = 3.98e11 N/m^2.2.
    exponent : float
        Force exponent ``e`` [-], default 2.2.
    damping : float
        Maximum damping ``C_max`` [N s/m], default 1e4 (10 N s/mm).
    penetration : float
        Penetration ``d_max`` [m] at which full damping applies, default 1e-4 (0.1 mm).

    Notes
    -----
    Adams writes it in the distance ``x`` between the bodies, ``k (x1 - x)^e -
    STEP(x, x1 - dmax, Cmax, x1, 0) x'``; with ``delta = x1 - x`` this is the form above.
    Source: MSC Adams Solver help, IMPACT; defaults from Adams View help, Contact Parameters.
    """

    stiffness: float = ADAMS_DEFAULT_STIFFNESS
    exponent: float = 2.2
    damping: float = ADAMS_DEFAULT_DAMPING
    penetration: float = ADAMS_DEFAULT_PENETRATION
    UNITS: ClassVar[dict[str, str]] = {
        "stiffness": "N/m^e",
        "exponent": "-",
        "damping": "N s/m",
        "penetration": "m",
    }
    name = "impact"
    code = 2

    def __post_init__(self) -> None:
        _validate(
            self,
            positive=("stiffness", "exponent", "penetration"),
            nonnegative=("damping",),
            units=dict(stiffness="N/m^e", exponent="-", damping="N s/m", penetration="m"),
        )

    @staticmethod
    def packed(p):
        return p["stiffness"], p["exponent"], p["damping"], p["penetration"]


_HERTZ_PARAMETERS = """Parameters
    ----------
    stiffness : float
        ``K`` [N/m^n].
    restitution : float
        Coefficient of restitution ``e`` in (0, 1] [-].
    exponent : float
        ``n`` [-], 3/2 for Hertz."""


@dataclass(frozen=True)
class _HertzHysteresis(ContactLaw):
    """Hertz-type law ``K delta^n (1 + alpha(e) delta'/v-)``; subclasses give ``alpha`` (and
    write ``{parameters}`` in their docstring for the shared parameter section)."""

    stiffness: float
    restitution: float = 0.8
    exponent: float = 1.5

    code = 3
    UNITS: ClassVar[dict[str, str]] = {"stiffness": "N/m^e", "restitution": "-", "exponent": "-"}
    #: Smallest coefficient of restitution inside the law's validity [-].
    restitution_min: ClassVar[float] = 0.0

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        if cls.__doc__ and "{parameters}" in cls.__doc__:
            cls.__doc__ = cls.__doc__.replace("{parameters}", _HERTZ_PARAMETERS)

    def __post_init__(self) -> None:
        _validate_restitution(self)

    @staticmethod
    def alpha(e):
        """Hysteresis damping factor ``alpha(e)`` [-]."""
        raise NotImplementedError

    @classmethod
    def packed(cls, p):
        return p["stiffness"], p["exponent"], cls.alpha(p["restitution"])


@dataclass(frozen=True)
class HuntCrossley(_HertzHysteresis):
    """Hunt-Crossley contact law.

    .. math:: P = K \\delta^n \\left(1 + \\tfrac{3}{2}(1 - e)\\,\\dot\\delta / v^-\\right)

    {parameters}

    Source: Hunt & Crossley (1975), doi:10.1115/1.3423596.
    """

    name = "hunt-crossley"

    @staticmethod
    def alpha(e):
        return 1.5 * (1.0 - e)


@dataclass(frozen=True)
class LankaraniNikravesh(_HertzHysteresis):
    """Lankarani-Nikravesh contact law.

    .. math:: P = K \\delta^n \\left(1 + \\tfrac{3 (1 - e^2)}{4}\\,\\dot\\delta / v^-\\right)

    {parameters}

    Source: Lankarani & Nikravesh (1990), doi:10.1115/1.2912617.
    """

    name = "lankarani-nikravesh"

    @staticmethod
    def alpha(e):
        return 0.75 * (1.0 - e * e)


@dataclass(frozen=True)
class Flores(_HertzHysteresis):
    """Flores et al. (2011) contact law.

    .. math:: P = K \\delta^n \\left(1 + \\tfrac{8 (1 - e)}{5 e}\\,\\dot\\delta / v^-\\right)

    Parameters
    ----------
    stiffness : float
        ``K`` [N/m^n].
    restitution : float
        Coefficient of restitution ``e`` in [0.01, 1] [-]. The damping factor grows as
        ``1/e``; below 0.01 (a factor above 160) the law is outside the range its authors
        validated (soft materials, e down to about 0.1) and a contact is a near-plastic
        stop that the integrator cannot resolve honestly, so it is refused.

    Source: Flores et al. (2011), doi:10.1007/s11044-010-9237-4.
    """

    name = "flores"
    restitution_min = 0.01

    @staticmethod
    def alpha(e):
        return 1.6 * (1.0 - e) / e


@dataclass(frozen=True)
class KelvinVoigt(ContactLaw):
    """Linear spring-dashpot (Kelvin-Voigt) contact, solved in closed form by the engine.

    .. math:: P = \\max(0,\\; K \\delta + C \\dot\\delta), \\quad \\delta > 0

    Parameters
    ----------
    stiffness : float
        ``K`` [N/m].
    damping : float
        ``C`` [N s/m], default 0 (elastic).
    """

    stiffness: float
    damping: float = 0.0
    UNITS: ClassVar[dict[str, str]] = {"stiffness": "N/m", "damping": "N s/m"}
    linear = True
    name = "kelvin-voigt"
    code = 1

    def __post_init__(self) -> None:
        _validate(
            self,
            positive=("stiffness",),
            nonnegative=("damping",),
            units=dict(stiffness="N/m", damping="N s/m"),
        )

    @staticmethod
    def packed(p):
        return p["stiffness"], p["damping"]


def _validate(obj, positive=(), nonnegative=(), units=None):
    units = units or {}
    cls = type(obj).__name__
    for names, bound in ((positive, "positive"), (nonnegative, "nonnegative")):
        for name in names:
            value = check_array(
                f"{cls}.{name}", getattr(obj, name), unit=units.get(name, "-"), **{bound: True}
            )
            object.__setattr__(obj, name, value)


def _validate_restitution(obj):
    _validate(
        obj,
        positive=("stiffness", "exponent", "restitution"),
        units=dict(stiffness="N/m^n", exponent="-", restitution="-"),
    )
    e = np.asarray(obj.restitution)
    lo = obj.restitution_min
    if (e > 1).any() or (e < lo).any():
        bad = float(e.max()) if (e > 1).any() else float(e.min())
        rng = f"[{lo:g}, 1]" if lo > 0 else "(0, 1]"
        raise InputError(f"{type(obj).__name__}.restitution must be in {rng}; got {bad:g}")


LAWS: dict[str, type[ContactLaw]] = {
    "impact": Impact,
    "hunt-crossley": HuntCrossley,
    "lankarani-nikravesh": LankaraniNikravesh,
    "flores": Flores,
    "kelvin-voigt": KelvinVoigt,
}


def get_law(name: str) -> type[ContactLaw]:
    """Contact-law class by its name (``impact``, ``hunt-crossley``, ``lankarani-nikravesh``,
    ``flores``, ``kelvin-voigt``; underscores and case are ignored)."""
    key = str(name).strip().lower().replace("_", "-")
    if key not in LAWS:
        raise InputError(f"contact law {name!r} is unknown; choose one of {sorted(LAWS)}")
    return LAWS[key]
