"""Squeeze-film damping of a plate approaching a fixed substrate across a thin gas film.

The film of thickness ``h = h0 - u`` pushes back on the moving plate with

.. math::

    F = -c(h)\\,\\dot u, \\qquad c(h) = G\\,\\frac{\\mu_{eff}(h)}{h^3},
    \\qquad \\mu_{eff} = \\frac{\\mu}{1 + 9.638\\,\\mathrm{Kn}^{1.159}},
    \\quad \\mathrm{Kn} = \\lambda / h

where ``G`` [m^4] is a geometry factor from the incompressible Reynolds equation
``nabla^2 p = 12 mu_eff h'/h^3`` with ``p = 0`` at the vented edges:

- rectangle ``L x W`` (Blech 1983, limit of small squeeze number):
  ``G = (768 L W / pi^6) sum_{m,n odd} 1 / (m^2 n^2 (m^2/L^2 + n^2/W^2))``; a square plate gives
  ``G = 0.4217 L W^3``, an infinitely long strip ``G = L W^3``;
- disc of radius ``R``: ``G = 3 pi R^4 / 2`` (exact axisymmetric solution);
- perforated plate ``L x W`` with a square array of holes (Bao et al. 2003, reviewed by Bao &
  Yang 2007): the modified Reynolds equation ``nabla^2 p - p / l^2 = 12 mu_eff h'/h^3``, whose
  sink term vents the film through the holes, solved with ``p = 0`` on the edges by the same
  double series as Blech's with ``m^2/L^2 + n^2/W^2 -> m^2/L^2 + n^2/W^2 + 1/(pi l)^2``. The
  venting length ``l`` comes from one hole cell (Skvor 1967): equivalent radius ``r_c``, hole
  radius ``r_0``, plate thickness ``H``, ``c_cell = 3 pi mu_eff r_c^4 K(beta) / (2 h^3) +
  8 pi mu H r_c^4 (1 - beta^2) / r_0^4`` with ``K = 4 beta^2 - beta^4 - 4 ln(beta) - 3``,
  ``beta = r_0/r_c``, and ``l^2 = h^3 c_cell / (12 mu_eff A_cell)``. Tiny holes give back
  Blech's plate; a plate much larger than ``l`` gives ``N c_cell``. The series is summed in
  closed form but for ten terms and an Euler-Maclaurin tail (:func:`perforated_film`, to
  ``2e-15``; the compiled kernel's too, which tabulates it on the film thicknesses a case
  visits, :mod:`gswitch.engine.jit_extended`).

Validity: small squeeze number ``sigma = 12 mu_eff omega W^2 / (p h^2) << 1`` (the film is
incompressible: no spring force), parallel plates, film thin against the plate size, gas inertia
negligible (small Reynolds number), isothermal film. Veijola's fit holds for ``0 < Kn < 880``
(within 5 %). The mean free path is the hard-sphere value from the viscosity (Bird 1994) and the
viscosity of air follows Sutherland's law (White 2006) unless given.

Sources
-------
- J. J. Blech, "On isothermal squeeze films", J. Lubrication Technol. 105 (1983) 615,
  doi:10.1115/1.3254692.
- T. Veijola, H. Kuisma, J. Lahdenpera, T. Ryhanen, "Equivalent-circuit model of the squeezed gas
  film in a silicon accelerometer", Sens. Actuators A 48 (1995) 239,
  doi:10.1016/0924-4247(95)00995-7 (quoted by Karniadakis, Beskok & Aluru, *Microflows and
  Nanoflows*, Springer 2005, section 18.2.1).
- M. Bao, H. Yang, "Squeeze film air damping in MEMS", Sens. Actuators A 136 (2007) 3,
  doi:10.1016/j.sna.2007.01.008; M. Bao, H. Yang, Y. Sun, Y. Wang, "Modified Reynolds' equation and
  analytical analysis of squeeze-film air damping of perforated structures", J. Micromech.
  Microeng. 13 (2003) 795, doi:10.1088/0960-1317/13/6/301.
- G. A. Bird, *Molecular Gas Dynamics and the Direct Simulation of Gas Flows*, Oxford 1994,
  section 4.3 (hard-sphere mean free path from the viscosity).
- F. M. White, *Viscous Fluid Flow*, 3rd ed., McGraw-Hill 2006, Eq. (1-36) and Table 1-2
  (Sutherland's law for air).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np

from .errors import InputError, check_array

__all__ = [
    "SqueezeFilm",
    "blech_factor",
    "blech_double_series",
    "disc_factor",
    "hole_cell_factor",
    "perforated_cell",
    "perforated_coefficient",
    "perforated_film",
    "veijola_viscosity",
    "effective_viscosity",
    "mean_free_path",
    "air_viscosity",
    "ATMOSPHERE",
    "ROOM_TEMPERATURE",
]

ATMOSPHERE = 101325.0  # standard atmosphere [Pa]
ROOM_TEMPERATURE = 293.15  # 20 C [K]
GAS_CONSTANT = 8.314462618  # molar gas constant [J/(mol K)] (CODATA 2018)
AIR_MOLAR_MASS = 0.0289647  # dry air [kg/mol] (ISO 2533 standard atmosphere)
SUTHERLAND_AIR = (1.716e-5, 273.15, 110.4)  # mu_ref [Pa s], T_ref [K], S [K] (White 2006, T 1-2)
VEIJOLA = (9.638, 1.159)  # coefficients of the rarefaction fit (Veijola et al. 1995)


# ----------------------------------------------------------------------------- gas properties
def air_viscosity(temperature):
    """Dynamic viscosity of air [Pa s] by Sutherland's law.

    .. math:: \\mu = \\mu_0 (T/T_0)^{3/2} (T_0 + S)/(T + S)

    with ``mu0 = 1.716e-5 Pa s``, ``T0 = 273.15 K``, ``S = 110.4 K`` (White 2006, Table 1-2).

    Parameters
    ----------
    temperature : float or array_like
        Gas temperature [K].

    Returns
    -------
    float or ndarray
        Viscosity [Pa s].

    Examples
    --------
    >>> round(air_viscosity(293.15) * 1e5, 3)
    1.813
    """
    mu0, t0, s = SUTHERLAND_AIR
    t = np.asarray(temperature, dtype=float)
    out = mu0 * (t / t0) ** 1.5 * (t0 + s) / (t + s)
    return float(out) if out.ndim == 0 else out


def mean_free_path(pressure, temperature, viscosity=None, molar_mass: float = AIR_MOLAR_MASS):
    """Mean free path of gas molecules [m], hard-sphere value from the viscosity.

    .. math:: \\lambda = \\frac{16}{5} \\frac{\\mu}{p} \\sqrt{\\frac{R T}{2 \\pi M}}

    (Bird 1994, section 4.3, hard-sphere molecules). Air at 1 atm gives 66 nm at 20 C and
    68 nm at 25 C.

    Parameters
    ----------
    pressure : float or array_like
        Gas pressure ``p`` [Pa].
    temperature : float or array_like
        Temperature ``T`` [K].
    viscosity : float or array_like, optional
        Dynamic viscosity ``mu`` [Pa s]; default: air by :func:`air_viscosity`.
    molar_mass : float
        Molar mass ``M`` [kg/mol]; default dry air.

    Returns
    -------
    float or ndarray
        ``lambda`` [m].

    Examples
    --------
    >>> round(mean_free_path(101325.0, 298.15) * 1e9, 1)
    67.7
    """
    t = np.asarray(temperature, dtype=float)
    mu = air_viscosity(t) if viscosity is None else np.asarray(viscosity, dtype=float)
    out = (
        3.2
        * mu
        / np.asarray(pressure, float)
        * np.sqrt(GAS_CONSTANT * t / (2 * math.pi * molar_mass))
    )
    return float(out) if np.ndim(out) == 0 else out


def effective_viscosity(viscosity, knudsen):
    """Veijola's effective viscosity ``mu / (1 + 9.638 Kn^1.159)`` [Pa s]: the fit's one home.

    Plain arithmetic on floats or arrays, so the compiled kernel compiles it (numba) and the
    numpy path calls it as it is (:func:`veijola_viscosity`, Veijola et al. 1995).

    Parameters
    ----------
    viscosity : float or ndarray
        Continuum viscosity ``mu`` [Pa s].
    knudsen : float or ndarray
        Knudsen number ``Kn = lambda / h`` [-].

    Returns
    -------
    float or ndarray
        ``mu_eff`` [Pa s].
    """
    return viscosity / (1.0 + VEIJOLA[0] * knudsen ** VEIJOLA[1])


def veijola_scale(mean_free_path):
    """Veijola's fit on the film thickness itself: ``b = 9.638 lambda^1.159`` [m^1.159].

    With it :func:`effective_viscosity` reads ``mu_eff = mu h^e / (h^e + b)``, ``e = 1.159``
    (numerator and denominator times ``h^e``: the same fit), which the compiled kernel's stages
    evaluate from ``h^e`` near a step's start (:func:`effective_viscosity_of_power`).

    Parameters
    ----------
    mean_free_path : float or ndarray
        Mean free path ``lambda`` [m].

    Returns
    -------
    float or ndarray
        ``b`` [m^1.159].
    """
    return VEIJOLA[0] * mean_free_path ** VEIJOLA[1]


def effective_viscosity_of_power(viscosity, hpow, scale):
    """Veijola's effective viscosity from ``h^e``: ``mu h^e / (h^e + b)`` [Pa s].

    Equal to :func:`effective_viscosity` at ``Kn = lambda / h`` (to rounding) with ``hpow = h^e``,
    ``e = 1.159`` [m^1.159] and ``scale = b`` from :func:`veijola_scale` (Veijola et al. 1995).

    Parameters
    ----------
    viscosity : float
        Continuum viscosity ``mu`` [Pa s].
    hpow : float
        The film thickness to Veijola's exponent, ``h^1.159`` [m^1.159].
    scale : float
        ``b = 9.638 lambda^1.159`` [m^1.159].

    Returns
    -------
    float
        ``mu_eff`` [Pa s].
    """
    return viscosity * hpow / (hpow + scale)


def veijola_viscosity(viscosity, knudsen):
    """Effective viscosity of a rarefied squeezed film [Pa s] (Veijola et al. 1995).

    .. math:: \\mu_{eff} = \\frac{\\mu}{1 + 9.638\\,\\mathrm{Kn}^{1.159}}

    Valid for ``0 <= Kn <= 880`` (within 5 % of the Fukui-Kaneko solution of the linearised
    Boltzmann equation).

    Parameters
    ----------
    viscosity : float or array_like
        Continuum viscosity ``mu`` [Pa s].
    knudsen : float or array_like
        Knudsen number ``Kn = lambda / h`` [-].

    Returns
    -------
    float or ndarray
        ``mu_eff`` [Pa s].

    Examples
    --------
    >>> round(veijola_viscosity(1.0, 1.0), 4)
    0.094
    """
    out = effective_viscosity(np.asarray(viscosity, float), np.asarray(knudsen, float))
    return float(out) if np.ndim(out) == 0 else out


# ----------------------------------------------------------------------------- geometry
def blech_double_series(length, width, terms: int = 200) -> float:
    """Geometry factor ``G`` [m^4] of a rectangular plate by Blech's double series, truncated.

    .. math:: G = \\frac{768\\, L W}{\\pi^6} \\sum_{m,n\\ \\mathrm{odd}}^{\\le N}
              \\frac{1}{m^2 n^2 (m^2/L^2 + n^2/W^2)}

    (Blech 1983, low squeeze number limit, ``c = G mu / h^3``). Kept for the convergence check of
    :func:`blech_factor`; the truncation error falls as ``1/N^2``.

    Parameters
    ----------
    length, width : float
        Plate sides ``L``, ``W`` [m].
    terms : int
        Number of odd indices ``N`` in each direction.

    Returns
    -------
    float
        ``G`` [m^4].
    """
    k = 2.0 * np.arange(terms) + 1.0
    m, n = k[:, None], k[None, :]
    s = np.sum(1.0 / (m * m * n * n * (m * m / length**2 + n * n / width**2)))
    return float(768.0 * length * width / math.pi**6 * s)


def blech_factor(length, width, terms: int = 400):
    """Geometry factor ``G`` [m^4] of a rectangular plate: Blech's series, one sum in closed form.

    .. math::

        G = L W^3 \\left(1 - \\frac{192}{\\pi^5} \\frac{W}{L} \\sum_{m\\ \\mathrm{odd}}
            \\frac{\\tanh(m \\pi L / (2 W))}{m^5}\\right), \\qquad W \\le L

    Blech's double series (:func:`blech_double_series`, symmetric in ``L`` and ``W``) with the
    sum along the long side done exactly (``sum_{n odd} 1/n^2 = pi^2/8``, ``sum_{n odd}
    1/(n^2 + a^2) = pi tanh(pi a/2)/(4 a)``, then ``sum_{m odd} 1/m^4 = pi^4/96``); the terms
    left fall as ``m^-5`` (truncation ``< 1e-12`` relative at 400 terms). The damping is
    ``c = G mu_eff / h^3``: ``0.4217 mu L^4 / h^3`` for a square, ``mu L W^3 / h^3`` for
    ``L >> W``.

    Parameters
    ----------
    length, width : float or array_like
        Plate sides ``L``, ``W`` [m] (either order).
    terms : int
        Number of odd ``m``.

    Returns
    -------
    float or ndarray
        ``G`` [m^4].

    Examples
    --------
    >>> round(blech_factor(1.0, 1.0), 4)
    0.4217
    """
    a = np.asarray(length, float)
    b = np.asarray(width, float)
    L = np.maximum(a, b)[..., None]
    W = np.minimum(a, b)[..., None]
    m = 2.0 * np.arange(terms) + 1.0
    s = np.sum(np.tanh(m * math.pi * L / (2.0 * W)) / m**5, axis=-1)
    out = L[..., 0] * W[..., 0] ** 3 * (1.0 - 192.0 / math.pi**5 * (W[..., 0] / L[..., 0]) * s)
    return float(out) if out.ndim == 0 else out


def disc_factor(radius):
    """Geometry factor ``G = 3 pi R^4 / 2`` [m^4] of a disc (``c = G mu / h^3``).

    Exact solution of the axisymmetric incompressible Reynolds equation with ``p(R) = 0``.

    Parameters
    ----------
    radius : float or array_like
        Disc radius ``R`` [m].

    Returns
    -------
    float or ndarray
        ``G`` [m^4].
    """
    out = 1.5 * math.pi * np.asarray(radius, float) ** 4
    return float(out) if np.ndim(out) == 0 else out


def hole_cell_factor(hole_radius, cell_radius):
    """Gap factor ``G_cell = 3 pi r_c^4 K(beta) / 2`` [m^4] of one hole cell of a perforated plate.

    .. math:: K(\\beta) = 4\\beta^2 - \\beta^4 - 4\\ln\\beta - 3, \\qquad \\beta = r_0 / r_c

    The incompressible Reynolds equation on the annulus ``r_0 < r < r_c`` with the hole pressure at
    ``r_0`` and no flow through ``r_c`` (Skvor 1967; Bao et al. 2003, Bao & Yang 2007).

    Parameters
    ----------
    hole_radius : float or array_like
        Hole radius ``r_0`` [m].
    cell_radius : float or array_like
        Equivalent radius of the cell ``r_c`` [m] (``pitch / sqrt(pi)`` for a square array).

    Returns
    -------
    float or ndarray
        ``G_cell`` [m^4].
    """
    b = np.asarray(hole_radius, float) / np.asarray(cell_radius, float)
    k = 4.0 * b * b - b**4 - 4.0 * np.log(b) - 3.0
    out = 1.5 * math.pi * np.asarray(cell_radius, float) ** 4 * k
    return float(out) if np.ndim(out) == 0 else out


def perforated_cell(hole_radius, pitch, plate_thickness):
    """The hole cell of a perforated plate: gap factor [m^4] and hole term [m].

    .. math::

        c_{cell} = \\frac{\\mu\\, G_{cell} + \\mu_{hole}\\, P\\, h^3}{h^3}, \\qquad
        G_{cell} = \\tfrac{3}{2} \\pi r_c^4 K(\\beta), \\qquad
        P = \\frac{8 \\pi H r_c^4 (1 - \\beta^2)}{r_0^4}

    with ``r_c = pitch / sqrt(pi)``, ``beta = r_0 / r_c`` (:func:`hole_cell_factor`; the hole
    term is the Poiseuille resistance of the hole fed by the flow displaced over the whole cell,
    its pressure acting on the plate annulus -- the viscous shear on the hole walls, a further
    ``beta^2 / (1 - beta^2)`` of that term, is not counted). Neither depends on the film, so the
    compiled kernel takes them once a case.

    Parameters
    ----------
    hole_radius : float or array_like
        ``r_0`` [m].
    pitch : float or array_like
        Hole pitch of the square array [m].
    plate_thickness : float or array_like
        ``H`` [m], the hole length.

    Returns
    -------
    cell_factor : float or ndarray
        ``G_cell`` [m^4].
    hole_term : float or ndarray
        ``P`` [m].
    """
    r0 = np.asarray(hole_radius, float)
    rc = np.asarray(pitch, float) / math.sqrt(math.pi)
    hole = 8.0 * math.pi * np.asarray(plate_thickness, float) * rc**4 * (1.0 - (r0 / rc) ** 2)
    hole = hole / r0**4
    return hole_cell_factor(r0, rc), float(hole) if np.ndim(hole) == 0 else hole


def perforated_coefficient(
    h,
    viscosity,
    length,
    width,
    hole_radius,
    pitch,
    plate_thickness,
    hole_viscosity=None,
):
    """Damping ``c`` [N s/m] of a perforated plate by the modified Reynolds equation.

    .. math::

        \\nabla^2 p - \\frac{p}{l^2} = -\\frac{12 \\mu v}{h^3}, \\quad p = 0 \\text{ on the edges}
        \\;\\Rightarrow\\; c = \\frac{768\\, \\mu L W}{\\pi^4 h^3} \\sum_{m,n\\ \\mathrm{odd}}
        \\frac{1}{m^2 n^2 \\left(\\pi^2 m^2/L^2 + \\pi^2 n^2/W^2 + 1/l^2\\right)}

    with ``l^2 = h^3 c_cell / (12 mu A_cell)``, ``A_cell = pitch^2`` and the cell damping
    ``c_cell = (mu G_cell + mu_hole P h^3) / h^3`` (:func:`perforated_cell`). Summed by
    :func:`perforated_film` (one case at a time: the series is the compiled kernel's too).
    Source: Bao et al. (2003) (modified Reynolds equation of a hole plate), Bao & Yang (2007);
    Skvor (1967) (cell).

    Parameters
    ----------
    h : float or array_like
        Film thickness [m].
    viscosity : float or array_like
        Film viscosity ``mu`` [Pa s] (the effective one when rarefied).
    length, width : float or array_like
        Plate sides ``L``, ``W`` [m] (either order).
    hole_radius : float or array_like
        ``r_0`` [m].
    pitch : float or array_like
        Hole pitch of the square array [m].
    plate_thickness : float or array_like
        ``H`` [m], the hole length.
    hole_viscosity : float or array_like, optional
        Viscosity in the holes [Pa s] (default ``viscosity``; the continuum value when the holes
        are much wider than the mean free path).

    Returns
    -------
    float or ndarray
        ``c`` [N s/m].
    """
    mu_h = viscosity if hole_viscosity is None else hole_viscosity
    cell, hole = perforated_cell(hole_radius, pitch, plate_thickness)
    a = np.asarray(length, float)
    b = np.asarray(width, float)
    args = np.broadcast_arrays(
        *(
            np.asarray(x, float)
            for x in (h, viscosity, mu_h, np.minimum(a, b), np.maximum(a, b), pitch, cell, hole)
        )
    )
    rows = zip(*(x.ravel().tolist() for x in args), strict=True)
    out = np.array([perforated_film(*row) for row in rows], float).reshape(args[0].shape)
    return float(out) if np.ndim(out) == 0 else out


def _odd_power_sums(count: int) -> tuple[float, ...]:
    """``sum_{n >= 3 odd} n^-(2k+4)`` for ``k < count`` (the n = 1 term apart)."""
    out = [math.pi**4 / 96.0 - 1.0, math.pi**6 / 960.0 - 1.0]  # lambda(4), lambda(6) exactly
    for k in range(2, count):  # the terms past n = 1001 are below 1e-22 of the first
        out.append(math.fsum(float(n) ** -(2 * k + 4) for n in range(3, 1002, 2)))
    return tuple(out)


def _euler_maclaurin_polynomial(start: int, order: int) -> tuple[float, ...]:
    """Coefficients ``C_n`` of the tail ``sum_{x = M, M+2, ...} x^-2 w(x) = I/2 - rho^-3/2
    sum_n C_n rho^-n`` (``w = (x^2 + g^2)^-3/2``, ``rho = M^2 + g^2``, ``I`` the integral):
    Euler-Maclaurin at step 2 to ``B_{2 order}`` on ``f = x^-2 w``, the derivatives by Leibniz's
    rule with ``(x^-2)^(i) = (-1)^i (i+1)! x^-(2+i)`` and ``w^(j)`` as sums of ``x^a
    rho^-(3/2+n)``, at ``x = M``; exact rationals, rounded once."""
    from fractions import Fraction

    bernoulli = (1, 6), (-1, 30), (1, 42), (-1, 30), (5, 66), (-691, 2730), (7, 6), (-3617, 510)
    gamma = [Fraction(0)] * (2 * order)  # the weight of w^(j)(M)
    gamma[0] = Fraction(-1, 2 * start * start)  # the end term f(M) / 2
    for k in range(1, order + 1):
        d = 2 * k - 1
        ck = Fraction(*bernoulli[k - 1]) * 2 ** (2 * k - 1) / math.factorial(2 * k)
        for i in range(d + 1):
            u = Fraction((-1) ** i * math.factorial(i + 1), start ** (2 + i))
            gamma[d - i] += ck * math.comb(d, i) * u
    terms = {(0, 0): Fraction(1)}  # w^(j) = sum c x^a rho^-(3/2+n), keyed (a, n)
    coef = [Fraction(0)] * (2 * order)
    for j in range(2 * order):
        for (a, n), c in terms.items():
            coef[n] += gamma[j] * c * start**a
        nxt: dict[tuple[int, int], Fraction] = {}
        for (a, n), c in terms.items():  # d/dx x^a rho^-(3/2+n)
            if a:
                nxt[a - 1, n] = nxt.get((a - 1, n), 0) + a * c
            nxt[a + 1, n + 1] = nxt.get((a + 1, n + 1), 0) - (3 + 2 * n) * c
        terms = nxt
    return tuple(float(x) for x in coef)


#: The perforated plate's series: odd ``m`` below this summed term by term, the rest by
#: Euler-Maclaurin to ``B_14`` (:func:`perforated_film`).
PERFORATED_HEAD = 21
PERFORATED_ORDER = 7
_PERF_SMALL = _odd_power_sums(18)  # F(g) for g < 1: the terms fall as (g/3)^(2k)
_PERF_TAIL = _euler_maclaurin_polynomial(PERFORATED_HEAD, PERFORATED_ORDER)
# 1 - tanh(y/2) < 2 e^-y of the m-th term is dropped past y = 41.4 - 2 ln m: below 2.1e-18 m^2
# of the term, itself at most 1/m^2 of the first, so below 2.3e-18 of the sum
_PERF_VENT = tuple(41.4 - 2.0 * math.log(m) for m in range(1, PERFORATED_HEAD, 2))


def perforated_film(h, mu, mu_hole, short, long, pitch, cell_factor, hole_term):
    """Damping ``c`` [N s/m] of one perforated plate at one film thickness (floats).

    The series of :func:`perforated_coefficient` summed exactly and fast; the one home of it,
    compiled as it is by :mod:`gswitch.engine.jit_extended` (plain ``math`` on floats). With the
    long side ``W`` and the short side ``L`` (``r = W / L >= 1``) and ``g = L / (pi l)``, the sum
    over ``n`` in closed form and the part ``1/alpha^2`` of each ``m`` term summed over all odd
    ``m`` by partial fractions,

    .. math::

        c = \\frac{768\\, \\mu W L^3}{\\pi^6 h^3} \\left[\\frac{\\pi^2}{8} F(g)
            - \\frac{\\pi}{4 r} \\sum_{m\\ \\mathrm{odd}}
            \\frac{\\tanh(\\pi r R_m / 2)}{m^2 R_m^3}\\right], \\qquad
        R_m = \\sqrt{m^2 + g^2}, \\quad
        F(g) = \\sum_{n\\ \\mathrm{odd}} \\frac{1}{n^2 (n^2 + g^2)}
             = \\frac{\\pi^2/8 - \\pi \\tanh(\\pi g/2) / (4 g)}{g^2}

    (``F`` by its power series ``1/(1 + g^2) + sum_k (-g^2)^k sum_{n >= 3 odd} n^-(2k+4)`` below
    ``g = 1``, 18 terms, where the closed form cancels). The ``m`` sum: the odd ``m < 21`` term
    by term, ``tanh = 1 - 2 e / (1 + e)``, ``e = exp(-pi r R_m)``, the correction dropped where
    ``pi r R_m > 41.4 - 2 ln m`` (each below ``2.3e-18`` of the sum: the term is at most
    ``1/m^2`` of the first, itself at least ``tanh(pi/2)`` of the sum); from ``m = 21`` on
    ``tanh = 1`` to ``1e-28`` and the sum of ``f(x) = x^-2 (x^2 + g^2)^-3/2`` over ``x = M,
    M + 2, ...`` (``M = 21``) is Euler-Maclaurin's at step 2, ``int_M^inf f / 2 + f(M) / 2 -
    sum_{k <= 7} B_2k 2^(2k-1) f^(2k-1)(M) / (2k)!``, with ``int_M^inf f = 1 / (R M (R +
    M)^2)``, ``R = sqrt(M^2 + g^2)``. At fixed ``M`` the derivatives' sum is ``rho^-3/2`` times
    a polynomial of degree 13 in ``1/rho``, ``rho = M^2 + g^2``, its coefficients computed once
    in exact rationals (Leibniz's rule); it sums without cancellation (condition number below
    1.001 for every ``g``). The remainder is at most ``zeta(14) / pi^14 int_M^inf |f^(14)| <=
    zeta(14) 14! (pi theta M)^-14 (1 - theta)^-5 int_M^inf f = 1.7e-10 int_M^inf f`` (``theta =
    14/19``; Cauchy's estimate of ``f^(14)`` on discs of radius ``theta x``, on which ``|f| <=
    f(x) / (1 - theta)^5``): at most ``3.5e-14`` of ``c`` (a square plate at ``g = 45``, the
    worst over ``g`` and ``r``);
    ``1.6e-15`` measured against ``mpmath`` (``tests/test_squeeze.py``).

    Parameters
    ----------
    h : float
        Film thickness [m].
    mu : float
        Film viscosity [Pa s] (the effective one when rarefied).
    mu_hole : float
        Viscosity in the holes [Pa s].
    short, long : float
        Plate sides ``L <= W`` [m].
    pitch : float
        Hole pitch [m].
    cell_factor, hole_term : float
        ``G_cell`` [m^4] and ``P`` [m] of :func:`perforated_cell`.

    Returns
    -------
    float
        ``c`` [N s/m].
    """
    h3 = h * h * h
    # g^2 = L^2 / (pi l)^2, l^2 = (mu G_cell + mu_hole P h^3) / (12 mu pitch^2)
    g2 = 12.0 * mu * (pitch * short / math.pi) ** 2 / (mu * cell_factor + mu_hole * hole_term * h3)
    g = math.sqrt(g2)
    r = long / short
    if g < 1.0:
        s = 0.0
        for k in range(len(_PERF_SMALL) - 1, -1, -1):
            s = s * -g2 + _PERF_SMALL[k]
        f = 1.0 / (1.0 + g2) + s
    else:
        e = math.exp(-math.pi * g) if g < 13.0 else 0.0  # below 1.9e-18 past it
        f = (math.pi**2 / 8.0 - math.pi * (1.0 - e) / (4.0 * g * (1.0 + e))) / g2
    t = 0.0
    for m in range(1, PERFORATED_HEAD, 2):
        rho = m * m + g2
        R = math.sqrt(rho)
        a = 1.0 / (m * m * rho * R)
        y = math.pi * r * R
        if y < _PERF_VENT[m // 2]:
            e = math.exp(-y)
            a -= 2.0 * e / (1.0 + e) * a
        t += a
    x = float(PERFORATED_HEAD)
    rho = x * x + g2
    R = math.sqrt(rho)
    q = 1.0 / rho
    p = 0.0
    for k in range(len(_PERF_TAIL) - 1, -1, -1):
        p = p * q + _PERF_TAIL[k]
    tail = 0.5 / (R * x * (R + x) ** 2) - q / R * p
    b = math.pi**2 / 8.0 * f - math.pi / (4.0 * r) * (t + tail)
    return 768.0 / math.pi**6 * mu * long * short**3 / h3 * b


# ----------------------------------------------------------------------------- the model
_GEOMETRIES = ("rectangle", "disc", "perforated")


@dataclass(frozen=True)
class SqueezeFilm:
    """Squeeze-film damping ``F = -c(h) u'`` between the moving plate and the fixed substrate.

    Build one with :meth:`rectangle`, :meth:`disc` or :meth:`perforated`. Every numeric field may
    be an array (a pressure study is one batch).

    Parameters
    ----------
    geometry : {"rectangle", "disc", "perforated"}
        Plate shape.
    length, width : float, optional
        Plate sides ``L``, ``W`` [m] (rectangle, perforated).
    radius : float, optional
        Disc radius [m].
    hole_radius : float, optional
        Hole radius ``r_0`` [m] (perforated).
    pitch : float, optional
        Hole pitch of a square array [m] (perforated); cell radius ``pitch/sqrt(pi)``.
    plate_thickness : float, optional
        Plate thickness ``H`` = hole length [m] (perforated).
    thickness : float, optional
        Film thickness at rest ``h0`` [m]. None: the switch gap (then the film itself stops the
        plate short of the electrode: ``c -> inf`` as ``h -> 0``; give ``h0 > gap`` for a contact
        dimple).
    pressure : float
        Gas pressure [Pa], default 1 atm.
    temperature : float
        Gas temperature [K], default 293.15.
    viscosity : float, optional
        Gas viscosity [Pa s]; default air at ``temperature`` (Sutherland).
    rarefaction : bool
        Apply Veijola's effective viscosity (default True).

    Examples
    --------
    >>> f = SqueezeFilm.rectangle(1e-3, 1e-3, viscosity=1.85e-5, rarefaction=False)
    >>> round(float(f.coefficient(5e-6)), 4)
    0.0624
    """

    #: Unit of each numeric field [SI] (the one home of these units; files and the CLI
    #: parse quantities to them).
    UNITS: ClassVar[dict[str, str]] = {
        "length": "m",
        "width": "m",
        "radius": "m",
        "hole_radius": "m",
        "pitch": "m",
        "plate_thickness": "m",
        "thickness": "m",
        "pressure": "Pa",
        "temperature": "K",
        "viscosity": "Pa s",
    }

    geometry: str
    length: float | None = None
    width: float | None = None
    radius: float | None = None
    hole_radius: float | None = None
    pitch: float | None = None
    plate_thickness: float | None = None
    thickness: float | None = None
    pressure: float = ATMOSPHERE
    temperature: float = ROOM_TEMPERATURE
    viscosity: float | None = None
    rarefaction: bool = True

    _NEEDS = {
        "rectangle": ("length", "width"),
        "disc": ("radius",),
        "perforated": ("length", "width", "hole_radius", "pitch", "plate_thickness"),
    }

    def __post_init__(self) -> None:
        if self.geometry not in _GEOMETRIES:
            raise InputError(
                f"SqueezeFilm.geometry must be one of {list(_GEOMETRIES)}; got {self.geometry!r}"
            )
        needs = self._NEEDS[self.geometry]
        for name in (
            "length",
            "width",
            "radius",
            "hole_radius",
            "pitch",
            "plate_thickness",
            "thickness",
            "viscosity",
        ):
            value = getattr(self, name)
            if value is None:
                if name in needs:
                    raise InputError(f"SqueezeFilm.{name} is needed for a {self.geometry} [m]")
                continue
            if name not in needs and name not in ("thickness", "viscosity"):
                raise InputError(
                    f"SqueezeFilm.{name} does not apply to a {self.geometry}; it takes {needs}"
                )
            unit = "Pa s" if name == "viscosity" else "m"
            object.__setattr__(
                self, name, check_array(f"SqueezeFilm.{name}", value, unit=unit, positive=True)
            )
        object.__setattr__(
            self,
            "pressure",
            check_array("SqueezeFilm.pressure", self.pressure, unit="Pa", positive=True),
        )
        object.__setattr__(
            self,
            "temperature",
            check_array("SqueezeFilm.temperature", self.temperature, unit="K", positive=True),
        )
        if not isinstance(self.rarefaction, bool | np.bool_):
            raise InputError(
                f"SqueezeFilm.rarefaction must be True or False; got {self.rarefaction!r}"
            )
        if self.geometry == "perforated" and np.any(
            np.asarray(self.hole_radius) >= np.asarray(self.pitch) / math.sqrt(math.pi)
        ):
            raise InputError(
                f"SqueezeFilm.hole_radius must be < pitch/sqrt(pi) [m]; got {self.hole_radius!r}"
                f" with pitch {self.pitch!r}"
            )

    # ------------------------------------------------------------------ constructors
    @classmethod
    def rectangle(cls, length, width, **kw) -> SqueezeFilm:
        """Rectangular plate ``length x width`` [m] (Blech's series)."""
        return cls("rectangle", length=length, width=width, **kw)

    @classmethod
    def disc(cls, radius, **kw) -> SqueezeFilm:
        """Disc of ``radius`` [m]: ``c = 3 pi mu R^4 / (2 h^3)``."""
        return cls("disc", radius=radius, **kw)

    @classmethod
    def perforated(cls, length, width, hole_radius, pitch, plate_thickness, **kw) -> SqueezeFilm:
        """Perforated ``length x width`` [m] plate, square hole array (modified Reynolds)."""
        return cls(
            "perforated",
            length=length,
            width=width,
            hole_radius=hole_radius,
            pitch=pitch,
            plate_thickness=plate_thickness,
            **kw,
        )

    # ------------------------------------------------------------------ physics
    def arrays(self) -> dict[str, np.ndarray | float]:
        """Numeric fields given (name -> value)."""
        return {
            f.name: getattr(self, f.name)
            for f in fields(self)
            if f.name not in ("geometry", "rarefaction") and getattr(self, f.name) is not None
        }

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the numeric fields."""
        return np.broadcast_shapes(*(np.shape(v) for v in self.arrays().values()))

    @property
    def gas_viscosity(self):
        """Continuum gas viscosity ``mu`` [Pa s] (given, or air at the temperature)."""
        return air_viscosity(self.temperature) if self.viscosity is None else self.viscosity

    @property
    def mean_free_path(self):
        """Mean free path ``lambda`` [m] at the film's pressure and temperature."""
        return mean_free_path(self.pressure, self.temperature, self.gas_viscosity)

    @property
    def factor(self):
        """Geometry factor ``G`` [m^4] (``c = G mu_eff / h^3``) of a rectangle or a disc."""
        if self.geometry == "rectangle":
            return blech_factor(self.length, self.width)
        if self.geometry == "disc":
            return disc_factor(self.radius)
        raise InputError("a perforated plate has no constant geometry factor: use coefficient")

    def coefficient(self, h):
        """Damping coefficient ``c(h)`` [N s/m] at film thickness ``h`` [m].

        .. math:: c(h) = G \\mu_{eff}(h) / h^3

        (perforated plate: :func:`perforated_coefficient` with ``mu_eff`` in the film and the
        continuum ``mu`` in the holes).

        Parameters
        ----------
        h : float or array_like
            Film thickness [m], > 0.

        Returns
        -------
        float or ndarray
            ``c`` [N s/m].
        """
        h = np.asarray(h, float)
        mu = self.gas_viscosity
        mu_eff = veijola_viscosity(mu, self.mean_free_path / h) if self.rarefaction else mu
        if self.geometry == "perforated":
            return perforated_coefficient(
                h,
                mu_eff,
                self.length,
                self.width,
                self.hole_radius,
                self.pitch,
                self.plate_thickness,
                hole_viscosity=mu,
            )
        out = self.factor * mu_eff / h**3
        return float(out) if np.ndim(out) == 0 else out

    def squeeze_number(self, h, frequency):
        """Squeeze number ``sigma = 12 mu_eff omega l^2 / (p h^2)`` [-] (validity: ``<< 1``).

        Parameters
        ----------
        h : float or array_like
            Film thickness [m].
        frequency : float or array_like
            Angular frequency ``omega`` of the motion [rad/s].

        Returns
        -------
        float or ndarray
            ``sigma``; ``l`` is the width (rectangle, perforated: an upper bound) or the radius
            (disc).
        """
        size = self.radius if self.geometry == "disc" else self.width
        h = np.asarray(h, float)
        mu = self.gas_viscosity
        if self.rarefaction:
            mu = veijola_viscosity(mu, self.mean_free_path / h)
        return 12.0 * mu * np.asarray(frequency) * np.asarray(size) ** 2 / (self.pressure * h * h)
