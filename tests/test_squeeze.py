"""Squeeze-film coefficients against their source formulas (Blech 1983, Veijola 1995, Bao 2003)."""

import itertools
import math

import mpmath as mp
import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad, solve_bvp

import gswitch
from gswitch.squeeze import (
    SqueezeFilm,
    air_viscosity,
    blech_double_series,
    blech_factor,
    disc_factor,
    effective_viscosity,
    effective_viscosity_of_power,
    hole_cell_factor,
    mean_free_path,
    perforated_cell,
    perforated_coefficient,
    perforated_film,
    veijola_scale,
    veijola_viscosity,
)


def test_blech_square_plate_equals_the_quoted_04217():
    # the classical value 0.4217 mu L W^3 / h^3 is quoted to 4 digits
    assert_allclose(blech_factor(1.0, 1.0), 0.4217, atol=5e-5)
    # the check value of a 1 x 1 mm plate at h = 5 um, mu = 1.85e-5 Pa s (0.0624 N s/m, 3 digits)
    f = SqueezeFilm.rectangle(1e-3, 1e-3, viscosity=1.85e-5, rarefaction=False)
    assert_allclose(f.coefficient(5e-6), 0.0624, atol=5e-5)


def test_blech_double_series_converges_to_the_closed_inner_sum():
    # truncating both odd indices at N leaves an error falling as N^-3 (the m^-2 n^-2 (m^2+n^2)^-1
    # tail); the closed form sums one index exactly
    for L, W in [(1.0, 1.0), (2.0, 1.0), (1.0, 5.0)]:
        exact = blech_factor(L, W)
        e = [abs(blech_double_series(L, W, n) / exact - 1.0) for n in (50, 100, 200, 400)]
        assert e[-1] < 1e-8  # 400 x 400 terms
        ratios = np.array(e[:-1]) / np.array(e[1:])
        assert_allclose(ratios, 8.0, rtol=0.1)  # cubic convergence, asymptotically exact


def test_blech_long_strip_tends_to_mu_l_w3_over_h3():
    # infinite strip: p = 6 mu v (W^2/4 - y^2) / h^3 integrates to mu L W^3 v / h^3; the first
    # end correction is -(192/pi^5) (31/32) zeta(5) W/L = -0.6302 W/L
    zeta5 = 1.0369277551433699
    for ratio in (10.0, 100.0, 1000.0):
        g = blech_factor(ratio, 1.0) / ratio
        assert_allclose(g, 1.0 - 192.0 / math.pi**5 * 31.0 / 32.0 * zeta5 / ratio, rtol=1e-12)
    assert blech_factor(3.0, 1.0) == blech_factor(1.0, 3.0)  # the series is symmetric


def test_disc_factor_equals_the_integrated_reynolds_pressure():
    # axisymmetric Reynolds: p(r) = 3 mu v (R^2 - r^2) / h^3; force = int p 2 pi r dr
    R, mu, h = 0.3e-3, 1.8e-5, 4e-6
    force, _ = quad(lambda r: 3 * mu * (R * R - r * r) / h**3 * 2 * math.pi * r, 0.0, R)
    assert_allclose(disc_factor(R) * mu / h**3, force, rtol=1e-12)  # quad on a polynomial
    f = SqueezeFilm.disc(R, viscosity=mu, rarefaction=False)
    assert_allclose(f.coefficient(h), 3 * math.pi * mu * R**4 / (2 * h**3), rtol=1e-14)


def test_hole_cell_factor_solves_the_annular_reynolds_equation():
    # (1/r)(r p')' = -12 mu v / h^3 on r0 < r < rc, p(r0) = 0, p'(rc) = 0, solved numerically
    # in x = r / rc and p / (q rc^2), q = 12 mu v / h^3: (1/x)(x P')' = -1
    mu, v, h, r0, rc = 1.8e-5, 1.0, 2e-6, 3e-6, 10e-6
    q = 12 * mu * v / h**3

    def ode(x, y):
        return np.vstack([y[1], -1.0 - y[1] / x])

    x = np.linspace(r0 / rc, 1.0, 200)
    sol = solve_bvp(
        ode,
        lambda a, b: np.array([a[0], b[1]]),
        x,
        np.zeros((2, x.size)),
        tol=1e-10,
        max_nodes=100000,
    )
    assert sol.success
    f1, _ = quad(lambda s: sol.sol(s)[0] * 2 * math.pi * s, r0 / rc, 1.0, epsabs=0, epsrel=1e-12)
    force = q * rc**4 * f1
    # solve_bvp's collocation is converged to 1e-10; the comparison allows 1e-7
    assert_allclose(hole_cell_factor(r0, rc) * mu * v / h**3, force, rtol=1e-7)
    assert hole_cell_factor(rc * (1 - 1e-9), rc) < 1e-12 * rc**4  # no annulus, no force


def _cell(mu, h, r0, pitch, H):
    rc = pitch / math.sqrt(math.pi)
    return (
        mu * hole_cell_factor(r0, rc) / h**3
        + 8 * math.pi * mu * H * rc**4 * (1 - (r0 / rc) ** 2) / r0**4
    )


def test_perforated_plate_tends_to_blech_as_the_holes_close():
    # the vent term p / l^2 vanishes as the hole resistance grows: error O((L/l)^2)
    mu, h, L, W = 1.8e-5, 2e-6, 200e-6, 100e-6
    plain = blech_factor(L, W) * mu / h**3
    for r0, tol in ((1e-8, 1e-8), (1e-9, 1e-10)):
        c = perforated_coefficient(h, mu, L, W, r0, 20e-6, 5e-6)
        assert abs(c / plain - 1) < tol


def test_large_perforated_plate_tends_to_the_hole_cell_model_with_its_border_correction():
    # far from the edges p = c_cell v / A_cell (the cell model); each edge loses a strip of
    # width l: c / (N c_cell) = 1 - 4 l / L + O((l/L)^2) for a square plate (the corners add
    # +5.09 (l/L)^2, measured)
    mu, h, r0, pitch, H = 1.8e-5, 2e-6, 4e-6, 20e-6, 5e-6
    cell = _cell(mu, h, r0, pitch, H)
    ell = math.sqrt(h**3 * cell / (12 * mu * pitch**2))
    for side in (1e-3, 1e-2):
        c = perforated_coefficient(h, mu, side, side, r0, pitch, H)
        n = side * side / pitch**2
        assert abs(c / (n * cell) - (1 - 4 * ell / side)) < 6 * (ell / side) ** 2
    film = SqueezeFilm.perforated(200e-6, 200e-6, 4e-6, 20e-6, 5e-6, rarefaction=False)
    plain = SqueezeFilm.rectangle(200e-6, 200e-6, rarefaction=False)
    assert 0 < film.coefficient(h) < 0.3 * plain.coefficient(h)  # the holes vent the film


def _modified_reynolds_fd(n, L, W, inv_l2, q):
    """Force per unit velocity of ``lap p - p / l^2 = -q``, ``p = 0`` on the edges, by second
    order finite differences on a (2n x n) interior grid and the trapezoid rule."""
    import scipy.sparse as sparse
    from scipy.sparse.linalg import spsolve

    nx, ny = 2 * n, n
    dx, dy = L / (nx + 1), W / (ny + 1)

    def d2(k, step):
        return sparse.diags([1.0, -2.0, 1.0], [-1, 0, 1], shape=(k, k), dtype=float) / step**2

    a = sparse.kron(sparse.identity(ny), d2(nx, dx)) + sparse.kron(d2(ny, dy), sparse.identity(nx))
    p = spsolve((a - inv_l2 * sparse.identity(nx * ny)).tocsc(), -q * np.ones(nx * ny))
    grid = np.zeros((ny + 2, nx + 2))
    grid[1:-1, 1:-1] = p.reshape(ny, nx)
    return np.trapezoid(np.trapezoid(grid, dx=dx, axis=1), dx=dy)


@pytest.mark.parametrize("r0", [1e-6, 3e-6])  # L / l = 5 (edges and holes vent) and 34 (holes)
def test_perforated_series_solves_the_modified_reynolds_equation(r0):
    # Bao et al. (2003) / Bao & Yang (2007): lap p - p / l^2 = -12 mu v / h^3 with p = 0 on the
    # plate edges; the double series (one sum closed) against an independent finite-difference
    # solution of the same boundary-value problem, Richardson-extrapolated in the grid step
    mu, h, L, W, pitch, H = 1.8e-5, 2e-6, 300e-6, 150e-6, 20e-6, 5e-6
    inv_l2 = 12 * mu * pitch**2 / (h**3 * _cell(mu, h, r0, pitch, H))
    q = 12 * mu / h**3
    coarse, fine = (_modified_reynolds_fd(n, L, W, inv_l2, q) for n in (100, 200))
    series = perforated_coefficient(h, mu, L, W, r0, pitch, H)
    assert_allclose((coarse - series) / (fine - series), 4.0, rtol=0.02)  # second order in dx
    # extrapolated: the O(dx^4) remainder, measured 2e-6 at L / l = 34 (steep edge layer)
    assert_allclose(fine + (fine - coarse) / 3, series, rtol=1e-5)


def _perforated_mpmath(h, mu, mu_h, L, W, r0, pitch, H):
    """Bao's series at 30 digits, in the plate's own orientation: the ``n`` sum in closed form
    (``(pi^2/8 - pi tanh(pi alpha/2)/(4 alpha)) / a``, ``a = pi^2 m^2/L^2 + 1/l^2``, ``alpha =
    sqrt(a) W / pi``), the ``m`` sum term by term to ``m = 79`` and by ``mpmath.nsum``'s
    Euler-Maclaurin past it; the cell from its formulas (Skvor 1967)."""
    with mp.workdps(30):
        h, mu, mu_h, L, W, r0, pitch, H = map(mp.mpf, (h, mu, mu_h, L, W, r0, pitch, H))
        rc = pitch / mp.sqrt(mp.pi)
        b = r0 / rc
        cell = mu * 1.5 * mp.pi * rc**4 * (4 * b**2 - b**4 - 4 * mp.log(b) - 3) / h**3
        cell += 8 * mp.pi * mu_h * H * rc**4 * (1 - b**2) / r0**4
        inv_l2 = 12 * mu * pitch**2 / (h**3 * cell)

        def term(k):
            m = 2 * k + 1
            a = mp.pi**2 * m**2 / L**2 + inv_l2
            alpha = mp.sqrt(a) * W / mp.pi
            return (mp.pi**2 / 8 - mp.pi * mp.tanh(mp.pi * alpha / 2) / (4 * alpha)) / a / m**2

        s = mp.fsum(term(k) for k in range(40)) + mp.nsum(term, [40, mp.inf], method="e")
        return float(768 * mu * L * W / (mp.pi**4 * h**3) * s)


def test_perforated_series_equals_its_30_digit_sum_on_a_grid_of_plates():
    # square, long and wide (both orientations: the fast sum swaps them) and large plates;
    # holes nearly closed (L/l ~ 1e-5) to wide open (L/l ~ 1400); films 0.05 to 20 um thick.
    # Tolerance 1e-13: the Euler-Maclaurin remainder of perforated_film is proven below
    # 3.5e-14 of c (next test), the rest is rounding (measured worst 1.6e-15; the direct
    # series this replaced, 2000 to 200000 terms, was off by up to 1.1e-9 on this grid)
    mu, mu_h, pitch, H = 1.2e-5, 1.8e-5, 20e-6, 3e-6
    plates = [(100e-6, 100e-6), (1e-3, 50e-6), (50e-6, 1e-3), (2e-3, 2e-3)]
    worst = 0.0
    for (L, W), r0, h in itertools.product(
        plates, [1e-8, 2e-6, 8e-6], [0.05e-6, 0.5e-6, 2e-6, 6e-6, 20e-6]
    ):
        exact = _perforated_mpmath(h, mu, mu_h, L, W, r0, pitch, H)
        c = perforated_coefficient(h, mu, L, W, r0, pitch, H, hole_viscosity=mu_h)
        worst = max(worst, abs(c / exact - 1))
    assert worst < 1e-13


def test_perforated_tail_remainder_is_proven_below_1e_13_of_c():
    # perforated_film's bound of its Euler-Maclaurin remainder (order P, from x = M):
    # zeta(2P) (2P)! (pi theta M)^-2P (1 - theta)^-5 int_M^inf f, theta = 2P/(2P + 5), scaled
    # by the tail's weight pi/(4r) in c, over r = W/L and g = L/(pi l) (square plate at
    # g = 45: 3.5e-14)
    from gswitch.squeeze import PERFORATED_HEAD as M
    from gswitch.squeeze import PERFORATED_ORDER as P

    theta = 2 * P / (2 * P + 5)
    k = float(mp.zeta(2 * P)) * math.factorial(2 * P)
    k *= (math.pi * theta * M) ** (-2 * P) * (1 - theta) ** -5
    worst = 0.0
    for r, g in itertools.product((1.0, 1.5, 4.0, 100.0), np.geomspace(1e-3, 1e5, 200)):
        R = math.hypot(M, g)
        integral = 1.0 / (R * M * (R + M) ** 2)
        c = perforated_film(1.0, 1.0, 1.0, 1.0, r, 1.0, 12.0 / (math.pi * g) ** 2, 0.0)
        bracket = c / (768 / math.pi**6 * r)  # the series in brackets, c = ... [ ]
        worst = max(worst, math.pi / (4 * r) * k * integral / bracket)
    assert worst < 1e-13


def test_perforated_film_is_continuous_across_its_branches():
    # F(g) by its power series below g = 1 and in closed form above; exp(-pi g) dropped past
    # g = 13 (g^2 = 12 pitch^2 L^2 / (pi^2 G_cell) with no hole term). Four points 2e-12
    # apart in g, the branch between the middle two: the step across it is the mean of the
    # steps on either side (c is smooth) to a few ulp, so no jump above 4e-16 of c
    def at(g, r):
        cell = 12.0 / (math.pi * g) ** 2
        return perforated_film(1.0, 1.0, 1.0, 1.0, r, 1.0, cell, 0.0)

    for g, r in itertools.product((1.0, 13.0), (1.0, 3.0)):
        a, b, c, d = (at(g * (1 + k * 1e-12), r) for k in (-3, -1, 1, 3))
        assert abs((c - b) - ((b - a) + (d - c)) / 2) < 4e-16 * b


def test_perforated_coefficient_takes_either_orientation_and_broadcasts():
    h = np.array([[1e-6], [3e-6], [6e-6]])
    c = perforated_coefficient(h, 1.8e-5, [100e-6, 300e-6], 150e-6, 4e-6, 20e-6, 2e-6)
    assert c.shape == (3, 2)
    swapped = perforated_coefficient(h, 1.8e-5, 150e-6, [100e-6, 300e-6], 4e-6, 20e-6, 2e-6)
    np.testing.assert_array_equal(c, swapped)
    one = perforated_coefficient(3e-6, 1.8e-5, 300e-6, 150e-6, 4e-6, 20e-6, 2e-6)
    assert isinstance(one, float) and one == c[1, 1]
    # the cell's hole term: Poiseuille through the hole over the cell's annulus
    cell, hole = perforated_cell(4e-6, 20e-6, 2e-6)
    rc = 20e-6 / math.sqrt(math.pi)
    assert_allclose(cell, hole_cell_factor(4e-6, rc), rtol=1e-15)
    assert_allclose(hole, 8 * math.pi * 2e-6 * rc**4 * (1 - (4e-6 / rc) ** 2) / 4e-6**4, rtol=1e-14)


def test_veijola_effective_viscosity_in_its_published_form():
    # Veijola et al. (1995): mu_eff = mu / (1 + 9.638 Kn^1.159)
    kn = np.array([0.0, 1e-3, 0.0136, 0.1, 1.0, 10.0, 880.0])
    assert_allclose(veijola_viscosity(1.85e-5, kn), 1.85e-5 / (1 + 9.638 * kn**1.159), rtol=1e-15)
    f = SqueezeFilm.rectangle(1e-3, 1e-3, viscosity=1.85e-5, pressure=[1e5, 1e3])
    plain = SqueezeFilm.rectangle(1e-3, 1e-3, viscosity=1.85e-5, rarefaction=False)
    kn = f.mean_free_path / 5e-6
    assert_allclose(
        f.coefficient(5e-6), plain.coefficient(5e-6) / (1 + 9.638 * kn**1.159), rtol=1e-14
    )


def test_veijola_fit_on_the_film_thickness_is_the_same_fit():
    # mu h^e / (h^e + 9.638 lambda^e) is mu / (1 + 9.638 (lambda/h)^e) times h^e / h^e: equal to
    # rounding (a few ulp: the two evaluations round differently), Kn from 1e-4 to 880 (the
    # fit's range)
    rng = np.random.default_rng(5)
    lam = 10 ** rng.uniform(-8, -5, 2000)
    h = lam / 10 ** rng.uniform(-4, math.log10(880.0), 2000)
    mu = 1.8e-5
    a = effective_viscosity(mu, lam / h)
    b = effective_viscosity_of_power(mu, h**1.159, veijola_scale(lam))
    assert np.max(np.abs(b / a - 1.0)) <= 8 * np.finfo(float).eps


def test_mean_free_path_of_air_at_one_atmosphere_is_about_68_nm():
    # textbook value 68 nm at 1 atm, 20-25 C; hard-sphere models differ by a few percent
    assert_allclose(mean_free_path(101325.0, 298.15), 68e-9, rtol=0.02)
    assert_allclose(mean_free_path(101325.0, 293.15), 66e-9, rtol=0.02)
    # lambda ~ 1/p at fixed T (kinetic theory): exact in the formula
    assert_allclose(
        mean_free_path(1013.25, 298.15) / mean_free_path(101325.0, 298.15), 100.0, rtol=1e-14
    )
    # Sutherland's law reproduces its reference point and the handbook 1.81e-5 Pa s at 20 C
    assert_allclose(air_viscosity(273.15), 1.716e-5, rtol=1e-15)
    assert_allclose(air_viscosity(293.15), 1.81e-5, rtol=0.005)


def test_damping_falls_with_pressure_and_rises_as_the_film_thins():
    f = SqueezeFilm.rectangle(1e-3, 1e-3, pressure=np.array([1e2, 1e3, 1e4, 1e5]))
    c = f.coefficient(5e-6)
    assert np.all(np.diff(c) > 0)  # more gas, less rarefaction, more damping
    g = SqueezeFilm.disc(1e-3)
    assert g.coefficient(1e-6) > g.coefficient(2e-6) * 4  # ~ 1/h^3 slowed by rarefaction


def test_squeeze_number_of_a_typical_mems_plate_is_small():
    f = SqueezeFilm.rectangle(200e-6, 200e-6)
    sigma = f.squeeze_number(5e-6, 2 * math.pi * 1e3)
    mu = veijola_viscosity(air_viscosity(293.15), f.mean_free_path / 5e-6)
    assert_allclose(sigma, 12 * mu * 2 * math.pi * 1e3 * 200e-6**2 / (101325 * 25e-12), rtol=1e-14)
    assert sigma < 0.03  # 1 kHz on a 200 um plate: incompressible film


def test_squeeze_film_bad_input_names_the_field():
    with pytest.raises(gswitch.InputError, match="SqueezeFilm.width is needed"):
        SqueezeFilm("rectangle", length=1e-3)
    with pytest.raises(gswitch.InputError, match="SqueezeFilm.pressure must be > 0"):
        SqueezeFilm.disc(1e-3, pressure=0.0)
    with pytest.raises(gswitch.InputError, match="SqueezeFilm.geometry"):
        SqueezeFilm("hexagon")
    with pytest.raises(gswitch.InputError, match="does not apply"):
        SqueezeFilm("disc", radius=1e-3, length=1e-3)
    with pytest.raises(gswitch.InputError, match="hole_radius must be < pitch"):
        SqueezeFilm.perforated(1e-3, 1e-3, hole_radius=20e-6, pitch=20e-6, plate_thickness=5e-6)
