"""The compiled extended-model kernel against the scipy path, the rigid engine and exact laws."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import gswitch
from gswitch.electrode import Electrode
from gswitch.electrostatic import EPSILON_0, ElectrostaticBias
from gswitch.engine import extended, jit, jit_extended
from gswitch.latch import Latch
from gswitch.simulate import prepare
from gswitch.squeeze import SqueezeFilm

pytestmark = pytest.mark.skipif(not jit_extended.HAVE_NUMBA, reason="numba not installed")
G = gswitch.G
PF1 = dict(mass=1e-5, stiffness=100.0, gap=1e-4)  # 10 mg, 100 N/m, 0.1 mm (about 500 Hz)
MEMS = dict(mass=1e-9, stiffness=1.0, gap=5e-6)  # 1 ug, 1 N/m, 5 um (about 5 kHz)
HC = gswitch.HuntCrossley(1e9, exponent=1.5, restitution=0.7)


def _corpus():
    """Generated cases per family: (family, switch, pulse, duration)."""
    rng = np.random.default_rng(8)
    out = []
    laws = [
        gswitch.HuntCrossley(1e8, restitution=0.7),
        gswitch.KelvinVoigt(1e5, 0.5),
        gswitch.KelvinVoigt(1e5),
        gswitch.Impact(),
        gswitch.LankaraniNikravesh(1e8, restitution=0.5),
        gswitch.Flores(1e8, restitution=0.6),
    ]
    # electrode: stiff / soft (k_e / k = 10 .. 1e4), heavy / light (m_e / m = 0.01 .. 1),
    # damped / undamped, every law, bouncing
    for i in range(6):
        m_e = PF1["mass"] * 10 ** rng.uniform(-2, 0)
        if isinstance(laws[i], gswitch.Impact):
            # the Adams damping (1e4 N s/m) on a light electrode (m_e = 0.0035 m here: c/m_e ~
            # 4e10 1/s) took the scipy reference 52 s; at m_e >= m it takes ~4 s. The light
            # extreme is covered by the other laws.
            m_e = max(m_e, PF1["mass"])
        e = Electrode(
            mass=m_e,
            stiffness=PF1["stiffness"] * 10 ** rng.uniform(1, 4),
            damping_ratio=(0.0, 0.05)[i % 2],
        )
        sw = gswitch.Switch(**PF1, contact=laws[i], electrode=e)
        pulse = gswitch.HalfSine(rng.uniform(1000, 3000) * G, rng.uniform(0.5e-3, 1.5e-3))
        # 1 ms: the closure and the first 1-6 contacts (the scipy reference of a stiff law on
        # a light electrode costs ~10 s a ms)
        out.append(("electrode", sw, pulse, 1e-3))
    # squeeze film: rectangle / disc, rarefied or not, 1 kPa .. 100 kPa, MEMS scale
    for i in range(6):
        kw = dict(
            thickness=MEMS["gap"] + rng.uniform(0.5e-6, 3e-6),
            pressure=10 ** rng.uniform(3, 5),
            rarefaction=i % 2 == 0,
        )
        if i % 3 == 2:
            film = SqueezeFilm.disc(radius=rng.uniform(40e-6, 80e-6), **kw)
        else:
            film = SqueezeFilm.rectangle(
                length=rng.uniform(50e-6, 150e-6), width=rng.uniform(50e-6, 150e-6), **kw
            )
        law = HC if i % 3 == 1 else None
        sw = gswitch.Switch(**MEMS, squeeze_film=film, contact=law)
        pulse = gswitch.HalfSine(rng.uniform(300, 1500) * G, rng.uniform(0.2e-3, 1e-3))
        out.append(("squeeze", sw, pulse, None if i % 2 else 2e-3))
    # latch: engages or not, with and without release, reset
    for i in range(4):
        rel = None if i % 2 == 0 else rng.uniform(0.5, 5) * PF1["mass"] * G
        la = Latch(position=PF1["gap"] * rng.uniform(0.4, 0.9), release_force=rel, reset=i > 1)
        sw = gswitch.Switch(**PF1, latch=la, contact=gswitch.KelvinVoigt(1e5, 0.5))
        pulse = gswitch.HalfSine(rng.uniform(200, 1500) * G, rng.uniform(0.5e-3, 2e-3))
        out.append(("latch", sw, pulse, 5e-3))
    # bias: well below and near static pull-in, start at equilibrium or by a step
    area = 1e-8
    vpi = math.sqrt(8 * MEMS["stiffness"] * MEMS["gap"] ** 3 / (27 * EPSILON_0 * area))
    for i, frac in enumerate((0.3, 0.6, 0.9, 0.97)):
        b = ElectrostaticBias(area=area, voltage=frac * vpi, start=("equilibrium", "step")[i % 2])
        sw = gswitch.Switch(**MEMS, bias=b, damping_ratio=0.05, contact=HC)
        pulse = gswitch.HalfSine(rng.uniform(20, 150) * G, rng.uniform(0.2e-3, 1e-3))
        out.append(("bias", sw, pulse, 2e-3))
    # combinations at MEMS scale: electrode + film (+ latch) (+ bias)
    for i in range(3):
        film = SqueezeFilm.rectangle(length=100e-6, width=100e-6, thickness=MEMS["gap"] + 1e-6)
        e = Electrode(
            mass=MEMS["mass"] * rng.uniform(0.05, 0.5),
            stiffness=MEMS["stiffness"] * 10 ** rng.uniform(2, 3.5),
            damping_ratio=0.02,
        )
        la = Latch(position=MEMS["gap"] * rng.uniform(0.6, 0.95)) if i != 1 else None
        b = ElectrostaticBias(area=1e-9, voltage=1.5, gap=2 * MEMS["gap"]) if i > 0 else None
        sw = gswitch.Switch(**MEMS, squeeze_film=film, electrode=e, latch=la, bias=b, contact=HC)
        pulse = gswitch.HalfSine(rng.uniform(500, 1500) * G, rng.uniform(0.3e-3, 1e-3))
        out.append(("combo", sw, pulse, 2e-3))
    return out


CORPUS = (
    _corpus()
    + [
        # a stiff, heavily damped electrode under a Kelvin-Voigt contact over the whole response:
        # Brent's interpolation met a zero denominator here (a ZeroDivisionError in the compiled
        # kernel before the fix); and its soft counterpart, which bounces three times
        (
            f"electrode-kv-{ke:g}",
            gswitch.Switch(
                mass=6.7e-5,
                stiffness=400.0,
                gap=0.53e-3,
                damping_ratio=0.05,
                contact=gswitch.KelvinVoigt(1e6, 5.0),
                electrode=Electrode(mass=6.7e-6, stiffness=ke, damping_ratio=0.5),
            ),
            gswitch.HalfSine(600 * G, 1e-3),
            None,
        )
        for ke in (1e6, 1e3)
    ]
    + [
        # perforated films (compiled gswitch.squeeze.perforated_film): the benchmark's vented
        # plate under Kelvin-Voigt contact (it bounces: the holes take most of the damping), a
        # non-square plate at 20 kPa without rarefaction under Hunt-Crossley, a large plate
        # with wide holes (L/l ~ 30) and no contact law, and the vented plate bouncing 32 times
        # (the integrated Kelvin-Voigt branches: each release leaves the bodies unloaded inside
        # the contact for ~1e-9 s; an exit located on a long step's interpolant once started
        # the flight inside the gap, and the next contact was missed)
        (
            f"perforated-{i}",
            gswitch.Switch(**MEMS, squeeze_film=film, contact=law),
            gswitch.HalfSine(peak * G, width),
            duration,
        )
        for i, (film, law, peak, width, duration) in enumerate(
            (
                (
                    SqueezeFilm.perforated(100e-6, 100e-6, 5e-6, 20e-6, 2e-6, thickness=6e-6),
                    gswitch.KelvinVoigt(1e3, 1e-6),
                    1000,
                    0.5e-3,
                    None,
                ),
                (
                    SqueezeFilm.perforated(
                        130e-6,
                        90e-6,
                        2e-6,
                        20e-6,
                        3e-6,
                        thickness=6.5e-6,
                        pressure=2e4,
                        rarefaction=False,
                    ),
                    HC,
                    1000,
                    0.5e-3,
                    2e-3,
                ),
                (
                    SqueezeFilm.perforated(400e-6, 300e-6, 8e-6, 20e-6, 3e-6, thickness=5.5e-6),
                    None,
                    1500,
                    0.3e-3,
                    2e-3,
                ),
                (
                    SqueezeFilm.perforated(100e-6, 100e-6, 5e-6, 20e-6, 2e-6, thickness=6e-6),
                    gswitch.KelvinVoigt(1e3, 1e-6),
                    923.57,
                    0.92722e-3,
                    None,
                ),
            )
        )
    ]
    + [
        # the pressed pair in modal closed form (no integration step): the benchmark's PF-1 with
        # a light, stiff, undamped electrode (under-damped contact modes, release and re-contact,
        # several bounces), a heavily damped contact (over-damped modes), and a sustained step
        # that leaves the mass settling pressed on the electrode
        (
            f"modal-{name}",
            gswitch.Switch(
                mass=6.7e-5,
                stiffness=48.0,
                gap=0.53e-3,
                damping_ratio=zeta,
                contact=law,
                electrode=Electrode(mass=6.7e-6, stiffness=4800.0, damping_ratio=zeta / 2),
            ),
            pulse,
            3e-3,
        )
        for name, law, zeta, pulse in (
            ("bounce", gswitch.KelvinVoigt(1e5, 0.01), 0.0, gswitch.HalfSine(300 * G, 4e-4)),
            ("overdamped", gswitch.KelvinVoigt(1e5, 2.0), 0.1, gswitch.HalfSine(400 * G, 1e-3)),
            ("settle", gswitch.KelvinVoigt(1e5, 0.05), 0.2, gswitch.Rectangular(200 * G, 3e-3)),
        )
    ]
)


@pytest.mark.parametrize(
    "family, sw, pulse, duration", CORPUS, ids=[f"{c[0]}{i}" for i, c in enumerate(CORPUS)]
)
def test_fast_extended_engine_matches_the_scipy_path_on_a_generated_corpus(
    family, sw, pulse, duration
):
    inp, _ = extended.prepare(sw, pulse, duration)
    ref = extended.run(inp)  # DOP853 rtol 1e-12, solve_ivp events: the independent check
    inp.base.rtol = 1e-10  # simulate's default
    fast = jit_extended.run(inp)
    tn = 2 * math.pi * math.sqrt(PF1["mass"] / PF1["stiffness"])
    if sw.mass == MEMS["mass"]:
        tn = 2 * math.pi * math.sqrt(MEMS["mass"] / MEMS["stiffness"])
    # event structure exact: equal counts and flags, the same status
    for key in ("n_contacts", "closed", "latched", "pulled_in", "status"):
        assert fast[key][0] == ref[key][0], key
    # closure, latch and pull-in times: 1e-9 Tn (both integrators reach 1e-10 relative;
    # measured < 3e-11 Tn)
    for key in ("closure_time", "latch_time", "pull_in_time"):
        if np.isfinite(ref[key][0]):
            assert abs(fast[key][0] - ref[key][0]) < 1e-9 * tn, key
        else:
            assert np.isnan(fast[key][0]), key
    # maximum displacement: 1e-7 relative (a crest on the interpolant, error ~ rtol)
    assert_allclose(fast["max_displacement"], ref["max_displacement"], rtol=1e-7)
    # contact intervals: 1e-6 Tn (each edge is an event on the interpolant; measured 1e-9)
    n = int(ref["n_contacts"][0])
    for key in ("contact_on", "contact_off"):
        assert np.max(np.abs(fast[key][0, :n] - ref[key][0, :n]), initial=0.0) < 1e-6 * tn
    # peak force and electrode deflection: 1e-5 relative (the peak-force tolerance;
    # both are maxima found on the interpolants)
    assert_allclose(fast["peak_contact_force"], ref["peak_contact_force"], rtol=1e-5)
    assert_allclose(
        fast["max_electrode_deflection"], ref["max_electrode_deflection"], rtol=1e-5, atol=0
    )
    if family.startswith("modal"):  # every phase in closed form: no integration step at all
        assert fast["steps"][0] == 0 and fast["n_contacts"][0] >= 1
    assert abs(fast["horizon"][0] - ref["horizon"][0]) < 1e-6 * tn


@pytest.mark.parametrize(
    "law",
    [gswitch.KelvinVoigt(1e5, 0.5), gswitch.HuntCrossley(1e8, restitution=0.7), gswitch.Impact()],
    ids=["kv", "hunt-crossley", "impact"],
)
def test_an_immovable_electrode_reproduces_the_rigid_fast_engine(law):
    # m_e -> inf with gamma_e = 0: the electrode cannot move (|w| <= P t^2 / m_e ~ 1e-30 m), so
    # the compiled extended kernel must give the rigid compiled engine's answers
    sw = gswitch.Switch(**PF1, contact=law)
    pulse = gswitch.HalfSine(np.array([800.0, 1500.0, 3000.0]) * G, 1e-3)
    base, _ = prepare(sw, pulse, 4e-3)
    base.rtol = 1e-12
    rigid = jit.run(base)
    e = Electrode(mass=1e30, stiffness=1.0, gain=0.0)
    inp, _ = extended.prepare(sw.replace(electrode=e), pulse, 4e-3)
    inp.base.rtol = 1e-12
    fast = jit_extended.run(inp)
    tn = 2 * math.pi * math.sqrt(PF1["mass"] / PF1["stiffness"])
    assert (fast["n_contacts"] == rigid["n_contacts"]).all()
    # closure and contact times to 1e-9 Tn: closed form and DP5 (rigid) against DOP853, both
    # at rtol 1e-12
    assert np.max(np.abs(fast["closure_time"] - rigid["closure_time"])) < 1e-9 * tn
    on, off = gswitch.engine.padded(rigid)
    n = on.shape[1]
    assert np.nanmax(np.abs(fast["contact_on"][:, :n] - on)) < 1e-9 * tn
    assert np.nanmax(np.abs(fast["contact_off"][:, :n] - off)) < 1e-9 * tn
    assert_allclose(fast["max_displacement"], rigid["max_displacement"], rtol=1e-9)
    assert_allclose(fast["peak_contact_force"], rigid["peak_contact_force"], rtol=1e-9)
    assert np.max(fast["max_electrode_deflection"]) < 1e-25


def test_undamped_two_body_energy_is_conserved_across_contact():
    # no damping anywhere and an elastic Kelvin-Voigt contact: after the pulse the total energy
    # 1/2 (m u'^2 + k u^2 + m_e w'^2 + k_e w^2 + K delta_+^2) is constant through every impact
    K = 1e5
    sw = gswitch.Switch(
        **PF1, contact=gswitch.KelvinVoigt(K), electrode=Electrode(mass=2e-6, stiffness=1e4)
    )
    pulse = gswitch.HalfSine(2000 * G, 0.4e-3)
    inp, _ = extended.prepare(sw, pulse, 4e-3)
    inp.base.rtol = 1e-12
    inp.t_eval = np.linspace(0.0, 4e-3, 4001)[None, :]
    r = jit_extended.run(inp)
    u, v = r["displacement"][0], r["velocity"][0]
    w, wd = r["electrode_deflection"][0], r["electrode_velocity"][0]
    delta = np.maximum(u - PF1["gap"] - w, 0.0)
    energy = 0.5 * (
        PF1["mass"] * v**2 + PF1["stiffness"] * u**2 + 2e-6 * wd**2 + 1e4 * w**2 + K * delta**2
    )
    after = inp.t_eval[0] > 0.4e-3
    assert r["n_contacts"][0] >= 2  # several impacts after the pulse
    e = energy[after]
    # DOP853 at rtol 1e-12 over ~10 contacts: the energy drifts by < 1e-8 of itself
    assert np.max(np.abs(e / e[0] - 1.0)) < 1e-8


def test_array_valued_extension_fields_run_as_one_batch_and_equal_each_case_alone(monkeypatch):
    film = SqueezeFilm.rectangle(100e-6, 100e-6, thickness=6e-6, pressure=[1e3, 1e4, 1e5])
    sw = gswitch.Switch(
        **MEMS,
        squeeze_film=film,
        contact=HC,
        electrode=Electrode(mass=1e-10, stiffness=[300.0, 1000.0, 3000.0]),
        latch=Latch(position=[3e-6, 4e-6, 6e-6]),
    )
    pulse = gswitch.HalfSine(1000 * G, 0.5e-3)
    monkeypatch.setenv("GSWITCH_THREADS", "2")
    batch = gswitch.simulate(sw, pulse, 2e-3)
    assert batch.shape == (3,)
    for i in range(3):
        one = gswitch.simulate(
            sw.replace(
                squeeze_film=SqueezeFilm.rectangle(
                    100e-6, 100e-6, thickness=6e-6, pressure=[1e3, 1e4, 1e5][i]
                ),
                electrode=Electrode(mass=1e-10, stiffness=[300.0, 1000.0, 3000.0][i]),
                latch=Latch(position=[3e-6, 4e-6, 6e-6][i]),
            ),
            pulse,
            2e-3,
        )
        # each case is computed alone in the kernel: batching and threads change no bit
        assert batch.closure_time[i] == one.closure_time
        assert batch.max_electrode_deflection[i] == one.max_electrode_deflection
        assert batch.latched[i] == one.latched
        np.testing.assert_array_equal(batch.contacts[i], one.contacts)


def test_simulate_routes_extended_switches_by_method():
    sw = gswitch.Switch(**MEMS, contact=HC, electrode=Electrode(mass=1e-10, stiffness=1e2))
    pulse = gswitch.HalfSine(1000 * G, 0.5e-3)
    # a window 1 us past the closure (91.08 us): the stiff contact on the light electrode
    # costs the scipy path ~5 s a 0.1 ms
    fast = gswitch.simulate(sw, pulse, 9.2e-5)
    ref = gswitch.simulate(sw, pulse, 9.2e-5, method="reference")
    inp, _ = extended.prepare(sw, pulse, 9.2e-5)
    inp.base.rtol = 1e-10
    # the default is the compiled kernel (bit for bit), reference the scipy path
    assert fast.closure_time == jit_extended.run(inp)["closure_time"][0]
    assert ref.closure_time == extended.run(inp)["closure_time"][0]
    assert fast.closure_time != ref.closure_time  # two integrators, two tolerances
    # a perforated film is compiled too
    perf = sw.replace(
        squeeze_film=SqueezeFilm.perforated(130e-6, 130e-6, 2e-6, 20e-6, 3e-6, thickness=6e-6)
    )
    inp_p, _ = extended.prepare(perf, pulse, 9.2e-5)
    assert jit_extended.supports(inp_p)
    inp_p.base.rtol = 1e-10
    fast_p = gswitch.simulate(perf, pulse, 9.2e-5)
    assert fast_p.max_displacement == jit_extended.run(inp_p)["max_displacement"][0]


def test_compiled_perforated_film_is_the_squeeze_module_function():
    # one home: the kernel compiles gswitch.squeeze.perforated_film as it is (plain math on
    # floats); compiled, it gives the interpreter's numbers to rounding (measured: within 2
    # ulp, a fifth of them not bit-equal -- LLVM's code for the powers and products)
    from gswitch.squeeze import perforated_cell, perforated_film

    rng = np.random.default_rng(3)
    for _ in range(200):
        short, long_ = sorted(10 ** rng.uniform(-4.7, -2.5, 2))
        r0 = rng.uniform(0.05, 0.5) * 20e-6
        cell, hole = perforated_cell(r0, 20e-6, rng.uniform(1e-6, 5e-6))
        args = (10 ** rng.uniform(-7.3, -4.7), 1.2e-5, 1.8e-5, short, long_, 20e-6, cell, hole)
        assert_allclose(jit_extended._perforated(*args), perforated_film(*args), rtol=1e-15)


def _perforated_par(film, gap):
    """The kernel's parameter row of a MEMS switch over ``film`` (gap ``gap`` [m])."""
    sw = gswitch.Switch(mass=1e-9, stiffness=1.0, gap=gap, squeeze_film=film)
    inp, _ = extended.prepare(sw, gswitch.HalfSine(100 * G, 1e-3), 1e-3)
    return jit_extended._params(inp, 1e-18)[0]


def test_perforated_film_table_is_the_summed_series_to_4e_15():
    # the kernel takes a perforated film's c(h) from a table of c h^3 (degree-10 interpolants
    # at Chebyshev points, 16 an octave of h, built from the summed series on first visit):
    # against the series itself at 1000 points a film, on random plates, holes, films,
    # pressures, rarefied or not, from 1e-3 to 30 times the film's rest thickness (measured
    # worst 2.9e-15, mean ~1.7 ulp: the series' own rounding; against the 30-digit sum the
    # table is as close as the series, tests/test_squeeze.py)
    rng = np.random.default_rng(11)
    J = jit_extended
    worst = 0.0
    for k in range(40):
        short, long_ = sorted(10 ** rng.uniform(-4.7, -2.5, 2))
        pitch = 10 ** rng.uniform(-5.5, -4.5)
        film = SqueezeFilm.perforated(
            short,
            long_,
            rng.uniform(0.05, 0.5) * pitch,
            pitch,
            rng.uniform(1e-6, 5e-6),
            thickness=10 ** rng.uniform(-7, -4.5),
            pressure=10 ** rng.uniform(2, 5.5),
            rarefaction=bool(k % 2),
        )
        par = _perforated_par(film, 0.8 * float(film.thickness))
        sq = np.zeros((J._SQ_NI + 1, J._SQ_N + 1))
        J._sq_key(par, sq)
        h0 = par[J._H0]
        for h in h0 * 10 ** rng.uniform(-3, 1.5, 1000):
            u = h0 - h
            c = J._csq(par, sq.ctypes.data, u)
            exact = J._csq_series(par, J._clamped(h0, u))
            worst = max(worst, abs(c / exact - 1.0))
        # every interval visited is tabulated (none left to the series on these films)
        assert np.all(sq[:-1, -1] >= 0.0)
    assert worst <= 4e-15


def test_perforated_film_table_falls_back_to_the_series_outside_its_octaves():
    J = jit_extended
    film = SqueezeFilm.perforated(100e-6, 100e-6, 5e-6, 20e-6, 2e-6, thickness=6e-6)
    par = _perforated_par(film, 5e-6)
    sq = np.zeros((J._SQ_NI + 1, J._SQ_N + 1))
    J._sq_key(par, sq)
    for h in (0.07, 1.0, 1e-13):  # past the top octave, below the lowest
        u = par[J._H0] - h
        assert J._csq(par, sq.ctypes.data, u) == J._csq_series(par, J._clamped(par[J._H0], u))
    assert np.all(sq[:-1, -1] == 0.0)  # nothing built
    # an interval whose last Chebyshev coefficient is not at rounding level is summed: mark one
    i = 7 * J._SQ_S
    sq[i, -1] = -1.0
    m = 0.5 + 1.0 / (4 * J._SQ_S)
    h = math.ldexp(m, i // J._SQ_S + J._SQ_E0)
    u = par[J._H0] - h
    assert J._csq(par, sq.ctypes.data, u) == J._csq_series(par, J._clamped(par[J._H0], u))


def test_rarefied_film_coefficient_near_a_step_start_is_the_exact_formula_to_a_few_ulp():
    # a step's stages take a rarefied plain film's h^1.159 about the step's start instead of a
    # pow (contact.power_near: its binomial series inside the radius 0.061, the anchors' table
    # for ratios h / hs from 2^-8 to 2^8): against the kernel's exact c(h) (effective_viscosity's
    # mu / (1 + 9.638 Kn^1.159)) within a few ulp (both roundings; measured worst 3.5 ulp on the
    # series, 4 ulp on the table), random films 0.1-30 um at 1e2-1e5 Pa; past the table the
    # exact formula itself
    rng = np.random.default_rng(12)
    J = jit_extended
    worst = {"series": 0.0, "table": 0.0}
    for _ in range(30):
        film = SqueezeFilm.rectangle(
            100e-6, 200e-6, thickness=10 ** rng.uniform(-7, -4.5), pressure=10 ** rng.uniform(2, 5)
        )
        h0 = float(film.thickness)
        par = _perforated_par(film, 0.8 * h0)
        for hs in h0 * rng.uniform(0.01, 1.0, 20):
            us = h0 - hs
            start, ref = J._film_ref(par, us)
            assert start == J._clamped(h0, us)
            for kind, ratios in (
                ("series", 1.0 + rng.uniform(-0.06, 0.06, 25)),
                ("table", 2.0 ** rng.uniform(-7.9, 7.9, 25)),
            ):
                for r in ratios:
                    u = h0 - start * r
                    c = J._csq_near(par, 0, u, start, ref)
                    exact = J._csq(par, 0, u)
                    worst[kind] = max(worst[kind], abs(c / exact - 1.0))
            u = h0 - start * 300.0  # past the table: the exact formula
            assert J._csq_near(par, 0, u, start, ref) == J._csq(par, 0, u)
    eps = np.finfo(float).eps
    assert worst["series"] <= 6 * eps
    assert worst["table"] <= 8 * eps
    # a film without rarefaction, and no film, take the exact formula (no reference)
    plain = SqueezeFilm.rectangle(1e-4, 1e-4, thickness=6e-6, rarefaction=False)
    par = _perforated_par(plain, 5e-6)
    start, ref = J._film_ref(par, 1e-6)
    assert math.isnan(ref[0])
    assert J._csq_near(par, 0, 1.01e-6, start, ref) == J._csq(par, 0, 1.01e-6)


def test_perforated_films_of_a_batch_each_give_their_own_answers():
    # each case's table is its film's (a case with another film empties it): a batch of films
    # at three pressures equals each case alone, bit for bit
    sw = gswitch.Switch(
        **MEMS,
        contact=gswitch.KelvinVoigt(1e3, 1e-6),
        squeeze_film=SqueezeFilm.perforated(
            100e-6, 100e-6, 5e-6, 20e-6, 2e-6, thickness=6e-6, pressure=[1e5, 2e4, 1e5]
        ),
    )
    pulse = gswitch.HalfSine(1000 * G, 0.5e-3)
    batch = gswitch.simulate(sw, pulse, 1e-3)
    for i, p in enumerate((1e5, 2e4, 1e5)):
        one = gswitch.simulate(
            sw.replace(
                squeeze_film=SqueezeFilm.perforated(
                    100e-6, 100e-6, 5e-6, 20e-6, 2e-6, thickness=6e-6, pressure=p
                )
            ),
            pulse,
            1e-3,
        )
        assert batch.closure_time[i] == one.closure_time
        assert batch.max_displacement[i] == one.max_displacement
        np.testing.assert_array_equal(batch.contacts[i], one.contacts)


def test_recorded_history_follows_the_event_results():
    sw = gswitch.Switch(**PF1, contact=gswitch.KelvinVoigt(1e5, 0.5))
    sw = sw.replace(electrode=Electrode(mass=1e-6, stiffness=1e4, damping_ratio=0.05))
    r = gswitch.simulate(sw, gswitch.HalfSine(2000 * G, 1e-3), 3e-3, n_samples=30001)
    ref = gswitch.simulate(
        sw, gswitch.HalfSine(2000 * G, 1e-3), 3e-3, n_samples=3001, method="reference"
    )
    # the sampled history never exceeds the located maxima and comes within the sampling
    # error of them (30000 samples on ~10 natural periods: 1e-4 relative)
    assert np.max(r.displacement) <= r.max_displacement * (1 + 1e-12)
    assert np.max(r.displacement) > r.max_displacement * (1 - 1e-4)
    assert np.max(np.abs(r.electrode_deflection)) <= r.max_electrode_deflection * (1 + 1e-12)
    # the compiled history equals the scipy path's at common samples (1e-7 of the gap)
    assert_allclose(r.displacement[::10], ref.displacement, atol=1e-7 * PF1["gap"])
    assert_allclose(r.electrode_deflection[::10], ref.electrode_deflection, atol=1e-7 * 1e-4)


def _chattering():
    """A switch that chatters on its compliant electrode: 30-40 contacts under a long push."""
    return gswitch.Switch(
        mass=1e-5,
        stiffness=3000.0,
        gap=1e-4,
        contact=gswitch.KelvinVoigt(1e4),
        electrode=Electrode(mass=1e-5, stiffness=1e6),
    )


def test_contacts_beyond_the_first_pass_slots_are_stored_exactly():
    # 16 intervals a case are stored in its row; the rest go to the batch's overflow store
    sw = _chattering()
    peaks = np.array([2e4, 3e4])
    batch = gswitch.simulate(sw, gswitch.Rectangular(peaks, 10e-3), 10e-3)
    assert max(len(c) for c in batch.contacts) > 16
    for q, pk in enumerate(peaks):
        one = gswitch.simulate(sw, gswitch.Rectangular(pk, 10e-3), 10e-3)
        np.testing.assert_array_equal(batch.contacts[q], one.contacts)


def test_overflowing_contacts_of_many_cases_on_threads_land_in_their_own_rows(monkeypatch):
    # 40 cases on 2 threads (8 slices), each case with more intervals than its row holds:
    # the slices' overflow stores (grown past their first 64 entries) are put back per row
    monkeypatch.setenv("GSWITCH_THREADS", "2")
    sw = _chattering()
    peaks = np.linspace(2e4, 3e4, 40)
    batch = gswitch.simulate(sw, gswitch.Rectangular(peaks, 10e-3), 10e-3)
    counts = np.array([len(c) for c in batch.contacts])
    assert 5 * (counts.min() - 16) > 64  # 5 cases a slice: every slice's store grew
    np.testing.assert_array_equal(counts, batch.bounces + 1)
    for q in (0, 13, 26, 39):
        one = gswitch.simulate(sw, gswitch.Rectangular(peaks[q], 10e-3), 10e-3)
        np.testing.assert_array_equal(batch.contacts[q], one.contacts)
    # intervals in order, each closed before the next opens
    for c in batch.contacts:
        flat = np.asarray(c).ravel()
        assert np.all(np.diff(flat) >= 0.0)


def test_an_exhausted_event_budget_is_reported_as_max_events():
    sw = gswitch.Switch(**PF1, contact=gswitch.KelvinVoigt(1e5), latch=Latch(position=5e-5))
    inp, _ = extended.prepare(sw, gswitch.HalfSine(3000 * G, 2e-3), 5e-3)
    inp.base.max_events = 3
    r = jit_extended.run(inp)
    assert r["status"][0] == 1  # STATUS[1] == "max_events": the sequence was truncated
    inp.base.max_events = 20000
    assert jit_extended.run(inp)["status"][0] == 0


@pytest.mark.parametrize(
    "law",
    [gswitch.KelvinVoigt(1e5, 0.01), gswitch.KelvinVoigt(1e6, 5.0)],
    ids=["under-damped", "over-damped"],
)
def test_pressed_pair_phase_matches_the_matrix_exponential(law):
    # the modal closed form of the pressed pair (4x4 eigenpairs, each mode a first-order
    # response to the piece) against scipy's expm of the system augmented with the forcing's
    # generators (gswitch.electrode.linear_state): an independent computation
    from gswitch.electrode import linear_state

    m, k, c, me, ke, ce, d = 6.7e-5, 48.0, 1e-3, 6.7e-6, 4800.0, 2e-3, 0.53e-3
    sw = gswitch.Switch(
        mass=m,
        stiffness=k,
        damping=c,
        gap=d,
        contact=law,
        electrode=Electrode(mass=me, stiffness=ke, damping=ce),
    )
    inp, _ = extended.prepare(sw, gswitch.HalfSine(300 * G, 1e-3), 2e-3)
    par = jit_extended._params(inp, 1e-18)
    q = inp.base.contact_kind.pack(inp.base.contact, 1)
    par[:, jit_extended._KKV], par[:, jit_extended._CKV] = q[:, 0], q[:, 1]
    lam, V, Vi = jit_extended._modes(inp, par, q, 1)
    assert par[0, jit_extended._MODAL] == 1.0
    md = (tuple(lam[0]), tuple(V[0, 0]), tuple(V[0, 2])) + tuple(tuple(r) for r in Vi[0])
    fo = inp.base.forcing
    fc = np.array([fo.edges[0, 0], fo.c0[0, 0], fo.c1[0, 0], fo.s[0, 0], fo.c[0, 0], fo.w[0, 0]])
    ts, y0 = 6e-4, np.array([d + 1e-6, 0.5, 2e-7, 0.1])
    ok, phase = jit_extended._modal_phase(md, par[0], fc, ts, y0)
    assert ok
    wp = fc[5]
    acc = (0.0, 0.0, fc[3] * math.cos(wp * ts), fc[3] * math.sin(wp * ts), wp)
    kw = dict(mass=m, stiffness=k, damping=c, gap=d, e_mass=me, e_stiffness=ke, e_damping=ce)
    taus = np.array([0.0, 1e-7, 1e-6, 5e-6, 2e-5, 5e-5])
    ex = linear_state(taus, y0, contact_stiffness=law.stiffness, contact_damping=law.damping,
                      acc=acc, **kw)  # fmt: skip
    free = jit_extended._lin_make(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    got = np.array(
        [
            [du[0], du[1], dw[0], dw[1]]
            for du, dw in (jit_extended._ph_derivs((2, free, free, phase), t) for t in taus)
        ]
    )
    # round-off: both are exact. Displacements within 1e-13 of the gap (~500 ulps); velocities
    # within 1e-12 of the impact speed: the fast mode's rate (1.3e5 1/s, 4e5 1/s) times the
    # eigenvectors' condition (~1e2 in the scaled state) in ulps of the displacements
    # (measured against a 40-digit mpmath expm: 2e-18 m and 1.6e-13 m/s, scipy's 1e-19, 4e-14)
    assert_allclose(got[:, 0], ex[:, 0], rtol=0, atol=1e-13 * d)
    assert_allclose(got[:, 2], ex[:, 2], rtol=0, atol=1e-13 * d)
    assert_allclose(got[:, [1, 3]], ex[:, [1, 3]], rtol=0, atol=1e-12 * 0.5)
