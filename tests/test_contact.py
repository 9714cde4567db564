"""Tests of gswitch.contact: each law's formula, the zero clamp, STEP, Adams defaults, errors."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gswitch.contact import (
    ADAMS_DEFAULT_DAMPING,
    ADAMS_DEFAULT_PENETRATION,
    ADAMS_DEFAULT_STIFFNESS,
    Flores,
    HuntCrossley,
    Impact,
    KelvinVoigt,
    LankaraniNikravesh,
    get_law,
    step,
)
from gswitch.errors import InputError

# every hand-computed value below is exact in a few roundings
RT = 1e-13


def test_adams_step_values():
    # STEP(x, 0, 0, 1, 1): 0 before, 0.5 at the middle, 1 after (Adams Solver help, STEP)
    assert float(step(-1.0, 0.0, 0.0, 1.0, 1.0)) == 0.0
    assert float(step(0.0, 0.0, 0.0, 1.0, 1.0)) == 0.0
    assert float(step(0.5, 0.0, 0.0, 1.0, 1.0)) == 0.5
    assert float(step(1.0, 0.0, 0.0, 1.0, 1.0)) == 1.0
    assert float(step(2.0, 0.0, 0.0, 1.0, 1.0)) == 1.0
    # D = 0.25: h0 + (h1-h0) D^2 (3 - 2D) = 2 + 8 * 0.0625 * 2.5 = 3.25
    assert_allclose(step(1.5, 1.0, 2.0, 3.0, 10.0), 3.25, rtol=RT)


def test_adams_default_stiffness_is_1e5_n_per_mm_2p2_in_si():
    # 1e5 N/mm^2.2 = 1e5 * 1000^2.2 N/m^2.2 = 3.98e11 N/m^2.2 (Adams View help defaults)
    assert_allclose(ADAMS_DEFAULT_STIFFNESS, 1e5 * 1e3**2.2, rtol=RT)
    assert_allclose(ADAMS_DEFAULT_STIFFNESS, 3.981e11, rtol=1e-3)  # 4 significant digits
    law = Impact()
    assert law.stiffness == ADAMS_DEFAULT_STIFFNESS
    assert law.exponent == 2.2
    assert law.damping == ADAMS_DEFAULT_DAMPING == 1e4  # 10 N s/mm
    assert law.penetration == ADAMS_DEFAULT_PENETRATION == 1e-4  # 0.1 mm


def test_impact_formula_at_points():
    law = Impact(stiffness=2.0, exponent=2.0, damping=4.0, penetration=1.0)
    # delta = 0.5: K d^e = 0.5; STEP(0.5, 0, 0, 1, 4) = 2; force = 0.5 + 2 * 0.3
    assert_allclose(law.force(0.5, 0.3), 1.1, rtol=RT)
    # beyond the penetration depth the full damping acts: 2 * 4 + 4 * 1
    assert_allclose(law.force(2.0, 1.0), 12.0, rtol=RT)
    # zero damping at first touch: the force starts at 0 whatever the speed
    assert law.force(0.0, 5.0) == 0.0


def test_hunt_crossley_lankarani_flores_formulas_at_points():
    K, n, e, vm = 1e9, 1.5, 0.8, 2.0
    d, dd = 1e-6, 1.0
    base = K * d**n  # 1.0 N
    hc = HuntCrossley(K, e, n).force(d, dd, vm)
    ln = LankaraniNikravesh(K, e, n).force(d, dd, vm)
    fl = Flores(K, e, n).force(d, dd, vm)
    assert_allclose(hc, base * (1 + 1.5 * (1 - e) * dd / vm), rtol=RT)  # 1.15
    assert_allclose(ln, base * (1 + 0.75 * (1 - e * e) * dd / vm), rtol=RT)  # 1.135
    assert_allclose(fl, base * (1 + 1.6 * (1 - e) / e * dd / vm), rtol=RT)  # 1.2
    assert_allclose([hc, ln, fl], [1.15, 1.135, 1.2], rtol=1e-12)


def test_kelvin_voigt_formula_at_points():
    law = KelvinVoigt(stiffness=1e5, damping=0.01)
    assert_allclose(law.force(1e-6, 2.0), 1e5 * 1e-6 + 0.01 * 2.0, rtol=RT)  # 0.12 N


@pytest.mark.parametrize(
    "law",
    [
        Impact(),
        HuntCrossley(1e9, 0.5),
        LankaraniNikravesh(1e9, 0.5),
        Flores(1e9, 0.5),
        KelvinVoigt(1e5, 0.05),
    ],
    ids=lambda x: type(x).__name__,
)
def test_every_law_is_zero_without_penetration_and_clamped_at_zero(law):
    vm = np.full(3, 1.0)
    # no penetration: no force, whatever the rate
    assert np.all(law.force(np.array([-1e-3, 0.0, -1e-9]), np.array([5.0, -5.0, 1.0]), vm) == 0)
    # fast separation at small penetration: the raw formula is negative, the law returns 0
    f = law.force(np.array([1e-9]), np.array([-1e3]), np.array([1.0]))
    assert np.all(f == 0.0)
    # pressing in: strictly positive
    assert np.all(law.force(np.array([1e-6]), np.array([0.1]), np.array([1.0])) > 0)


def test_restitution_above_one_is_rejected():
    with pytest.raises(InputError, match=r"HuntCrossley.restitution must be in \(0, 1\]"):
        HuntCrossley(1e9, 1.2)
    with pytest.raises(InputError, match="Flores.restitution"):
        Flores(1e9, 1.01)


def test_negative_stiffness_is_rejected():
    with pytest.raises(InputError, match=r"KelvinVoigt.stiffness must be > 0"):
        KelvinVoigt(-1.0)
    with pytest.raises(InputError, match=r"Impact.stiffness must be > 0"):
        Impact(stiffness=-3.0)
    with pytest.raises(InputError, match=r"KelvinVoigt.damping must be >= 0"):
        KelvinVoigt(1.0, -0.1)


def test_get_law_names_and_unknown_name():
    assert get_law("Hunt_Crossley") is HuntCrossley
    assert get_law("impact") is Impact
    assert get_law(" Kelvin-Voigt ") is KelvinVoigt
    with pytest.raises(InputError, match="contact law 'spring' is unknown"):
        get_law("spring")


def test_replace_unknown_field_is_rejected():
    with pytest.raises(InputError, match="KelvinVoigt has no field 'stifness'"):
        KelvinVoigt(1.0).replace(stifness=2.0)
    assert KelvinVoigt(1.0).replace(damping=2.0).damping == 2.0


def test_flores_restitution_outside_its_validity_is_rejected():
    # issue 11: Flores(restitution=1e-100) passed through the electrode with status ok; the
    # damping factor 8 (1 - e) / (5 e) is 1.6e100 there
    with pytest.raises(InputError, match=r"Flores.restitution must be in \[0.01, 1\]; got 1e-100"):
        Flores(1e9, 1e-100)
    assert Flores(1e9, 0.01).restitution == 0.01


@pytest.mark.parametrize(
    "law",
    [
        Impact(),
        HuntCrossley(1e9, 0.7),
        LankaraniNikravesh(1e9, 0.6),
        Flores(1e9, 0.5),
        KelvinVoigt(1e5, 0.05),
    ],
    ids=lambda x: type(x).__name__,
)
def test_compiled_force_is_the_law_itself(law):
    # one definition: the engine's compiled law_force on the packed row equals the law's
    # force (the numpy kernel) at random points, bit for bit
    from gswitch.contact import compiled

    law_force = compiled()  # the numba function the engine calls
    rng = np.random.default_rng(1)
    pen = rng.uniform(-1e-6, 2e-5, 50)
    dv = rng.uniform(-2.0, 2.0, 50)
    vm = rng.uniform(0.1, 2.0, 50)
    q = type(law).pack(law.arrays(), 1)[0]
    direct = np.array(
        [law_force(law.code, q, x, y, z) for x, y, z in zip(pen, dv, vm, strict=True)]
    )
    np.testing.assert_array_equal(direct, law.force(pen, dv, vm))
    # and it is the formula: the elastic part at zero rate (pen^n as exp(n ln pen): within
    # |n ln pen| ulp, < 40 ulp at pen >= 1e-8 m, n <= 2.2)
    n = 1.0 if isinstance(law, KelvinVoigt) else law.exponent
    np.testing.assert_allclose(
        law.force(pen, 0.0 * pen, vm),
        np.where(pen > 0, law.stiffness * np.maximum(pen, 0) ** n, 0.0),
        rtol=1e-14,
    )


@pytest.mark.parametrize("e", [0.5, 1.0, 1.5, 2.2, 3.0, 10.0, 22.5])
def test_power_series_radius_bounds_the_truncation(e):
    # on |x| <= X the binomial series' tail past degree 10 is below half an ulp (2^-54),
    # summed exactly (mpmath, 60 digits) to degree 200
    import mpmath

    from gswitch.contact import power_series

    cs = power_series(e)
    X = cs[0]
    assert 0.0 < X <= 0.125
    mpmath.mp.dps = 60
    for n in range(1, 11):  # the coefficients are binom(e, n)
        assert abs(cs[n] - float(mpmath.binomial(e, n))) <= 4e-16 * abs(cs[n])
    for x in (X, -X):
        tail = mpmath.fsum(mpmath.binomial(e, n) * mpmath.mpf(x) ** n for n in range(11, 200))
        assert abs(tail) <= 2.0**-54


def test_power_series_outside_its_exponent_range_is_never_used():
    from gswitch.contact import power_series

    assert power_series(24.0)[0] == 0.0
    assert power_series(-1.5)[0] == 0.0


@pytest.mark.parametrize("e", [1.5, 2.2, 3.0, 0.5])
def test_power_near_is_within_a_few_ulp_of_the_power(e):
    # the compiled series (fused multiply-adds) about pen0, with x = (pen - pen0) / pen0 as
    # the engine forms it (the increment times 1 / pen0): within 4 ulp of pen0^e (pen/pen0)^e
    # (exact, mpmath) relative to the reference's own pen0^e; outside the radius the anchors'
    # table (within 5 ulp, the rounding of 1 + x included), outside its reach the exact power,
    # or NaN if asked for the series and the table only
    import mpmath

    from gswitch import contact

    contact.compiled()
    cs = contact.power_series(e)
    T = np.full(2 + contact.POWER_TABLE, np.nan)
    contact.power_table(e, cs, T, 2)
    X = cs[0]
    rng = np.random.default_rng(7)
    mpmath.mp.dps = 40
    worst = 0.0
    for _ in range(400):
        pen0 = 10.0 ** rng.uniform(-12.0, -3.0)
        ref = contact.power_ref(pen0, cs)
        pen = pen0 * (1.0 + rng.uniform(-X, X))
        du = pen - pen0  # exact (Sterbenz)
        x = du * ref[0]
        if abs(x) > X:
            continue
        pe = contact.power_near(pen, x, ref, cs, T, 2, True)
        exact = mpmath.mpf(ref[1]) * (mpmath.mpf(pen) / mpmath.mpf(pen0)) ** e
        worst = max(worst, float(abs(mpmath.mpf(pe) / exact - 1)))
    assert worst <= 4 * 2.0**-52
    worst = 0.0
    for _ in range(400):  # outside the radius: the anchors' table, ratios 2^-8 ... 2^8
        pen0 = 10.0 ** rng.uniform(-12.0, -3.0)
        ref = contact.power_ref(pen0, cs)
        pen = pen0 * 2.0 ** rng.uniform(-7.9, 7.9)
        x = (pen - pen0) * ref[0]
        if abs(x) <= X:
            continue
        pe = contact.power_near(pen, x, ref, cs, T, 2, False)
        exact = mpmath.mpf(ref[1]) * (1 + mpmath.mpf(x)) ** e
        worst = max(worst, float(abs(mpmath.mpf(pe) / exact - 1)))
    assert worst <= (3 + e / 2) * 2.0**-52
    # and the reference is the law's power (exp(e ln pen0)) within |e ln pen0| ulp
    pen0 = 3.7e-7
    ref = contact.power_ref(pen0, cs)
    assert abs(ref[1] / float(mpmath.mpf(pen0) ** e) - 1) <= abs(e * np.log(pen0)) * 2.0**-52
    pen = pen0 * 300.0  # beyond the table's reach
    x = (pen - pen0) * ref[0]
    assert contact.power_near(pen, x, ref, cs, T, 2, True) == contact._power(pen, e)
    assert np.isnan(contact.power_near(pen, x, ref, cs, T, 2, False))
    # no reference (pen0 <= 0): never the series nor the table
    ref0 = contact.power_ref(0.0, cs)
    assert contact.power_near(1e-7, 1e-7 * ref0[0], ref0, cs, T, 2, True) == contact._power(1e-7, e)


@pytest.mark.parametrize("e", [0.5, 1.2, 1.5, 2.2, 2.5, 3.0, 10.0])
def test_power_far_is_within_a_few_ulp_of_the_power(e):
    # the anchors' table: pe0 r^e within 3 ulp of the exact (mpmath) on ratios 2^-8 ... 2^8,
    # in Python and compiled the same bits; NaN outside (and for r <= 0, NaN, inf)
    import mpmath

    from gswitch import contact

    cs = contact.power_series(e)
    assert cs[0] >= 1.0 / 33.0  # the anchors' reach lies inside the series' radius
    T = np.full(contact.POWER_TABLE, np.nan)
    contact.power_table(e, cs, T, 0)
    assert T[0] == e
    rng = np.random.default_rng(11)
    mpmath.mp.dps = 40
    rs = np.concatenate(
        [2.0 ** rng.uniform(-8.0, 8.0, 300), [2.0**-8, 1.0, 1.0625, 2.0 - 2.0**-52]]
    )
    got = []
    for r in rs:
        pe0 = 10.0 ** rng.uniform(-30.0, -5.0)
        pe = contact.power_far(float(r), pe0, cs, T, 0)
        got.append(pe)
        exact = mpmath.mpf(pe0) * mpmath.mpf(float(r)) ** e
        assert abs(mpmath.mpf(pe) / exact - 1) <= 3 * 2.0**-52
    for r in (2.0**8, 2.0**-8 * (1 - 2.0**-53), 0.0, -1.0, np.inf, np.nan):
        assert np.isnan(contact.power_far(float(r), 1.0, cs, T, 0))
    contact.compiled()
    pe0 = 1e-20
    assert [contact.power_far(float(r), pe0, cs, T, 0) for r in rs[:20]] == [
        contact.power_far.py_func(float(r), pe0, cs, T, 0) for r in rs[:20]
    ]


def test_power_table_is_never_used_outside_the_series_radius():
    # an exponent whose series' radius is below the anchors' reach (1/33): NaN table
    from gswitch import contact

    cs = contact.power_series(15.0)
    assert cs[0] < 1.0 / 33.0
    T = np.zeros(contact.POWER_TABLE)
    contact.power_table(15.0, cs, T, 0)
    assert T[0] == 15.0 and np.isnan(T[1:]).all()
    assert np.isnan(contact.power_far(1.5, 1.0, cs, T, 0))


@pytest.mark.parametrize(
    "code, q, e",
    [
        (1, (1e5, 0.01, 0.0, 0.0), 1.0),  # Kelvin-Voigt (K, C), as the engine's 4-row
        (2, (3.98e11, 2.2, 1e4, 1e-4), 2.2),  # ADAMS IMPACT (K, e, C_max, d_max)
        (3, (1e9, 1.5, 0.45, 0.0), 1.5),  # Hunt-Crossley (K, n, alpha)
    ],
)
def test_the_stages_force_parts_make_the_laws_force(code, q, e):
    # the compiled engine's stages take each law as f0 + c1 pen' (contact.law_parts_near);
    # the events and records take law_force_raw_near. Both are the one law, written once as
    # its parts and put together in one place (contact._affine): on random penetrations,
    # rates and impact speeds the parts give the force bit for bit (the stages then fuse the
    # sum, within half an ulp of it)
    from gswitch import contact

    contact.compiled()
    cs = contact.power_series(e)
    T = np.full(2 + contact.POWER_TABLE, np.nan)
    contact.power_table(e, cs, T, 2)
    rng = np.random.default_rng(11)
    for _ in range(300):
        pen0 = 10.0 ** rng.uniform(-9.0, -4.0)
        ref = contact.power_ref(pen0, cs)
        pen = pen0 * (1.0 + rng.uniform(-0.05, 0.05))
        x = (pen - pen0) * ref[0]
        dv = rng.uniform(-2.0, 2.0)
        vm = rng.choice([0.0, rng.uniform(0.01, 3.0)])
        f0, c1 = contact.law_parts_near(code, q, pen, x, vm, ref, cs, T, 2, True)
        f = contact.law_force_raw_near(code, q, pen, x, dv, vm, ref, cs, T, 2, True)
        assert f0 + c1 * dv == f, (pen, dv, vm)
    assert contact.law_parts_near(code, q, -1e-9, 0.0, 1.0, ref, cs, T, 2, True) == (0.0, 0.0)
