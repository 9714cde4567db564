"""The compiled kernel against the vectorised numpy engine (two independent implementations)."""

import numpy as np
import pytest

import gswitch
from gswitch.engine import core, jit
from gswitch.pulses import HalfSine, Haversine, Trapezoid
from gswitch.simulate import prepare

pytestmark = pytest.mark.skipif(not jit.HAVE_NUMBA, reason="numba not installed")
G = gswitch.G


def _batch(seed, contact, preload=False, n=300):
    rng = np.random.default_rng(seed)
    sw = gswitch.Switch(
        mass=rng.uniform(0.05e-3, 0.1e-3, n),
        stiffness=rng.uniform(20, 200, n),
        gap=rng.uniform(0.3e-3, 0.8e-3, n),
        damping_ratio=rng.choice([0.0, 0.05, 0.3], n),
        preload=rng.uniform(0.0, 0.1, n) if preload else 0.0,
        contact=contact,
    )
    shape = [HalfSine, Haversine][seed % 2]
    pulse = shape(rng.uniform(150, 500, n) * G, rng.uniform(100e-6, 1e-3, n))
    return sw, pulse


@pytest.mark.parametrize(
    ("seed", "contact", "preload", "duration"),
    [
        (0, None, False, 2e-3),
        (1, None, True, None),
        (2, gswitch.KelvinVoigt(1e5, 0.01), False, 2e-3),
        (3, gswitch.KelvinVoigt(1e6, 0.0), True, 2e-3),
        (4, gswitch.KelvinVoigt(3e4, 0.05), True, None),
    ],
)
def test_jit_kernel_agrees_with_numpy_engine(seed, contact, preload, duration):
    sw, pulse = _batch(seed, contact, preload)
    inp, _ = prepare(sw, pulse, duration)
    a = core.run(inp)
    b = jit.run(inp)
    np.testing.assert_array_equal(a["closed"], b["closed"])
    np.testing.assert_array_equal(a["n_contacts"], b["n_contacts"])
    # both root-find the same closed forms to ~1e-13 of a window: far below 1 ns
    np.testing.assert_allclose(a["closure_time"], b["closure_time"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(a["max_displacement"], b["max_displacement"], rtol=1e-11,
                               atol=1e-15)
    np.testing.assert_allclose(a["horizon"], b["horizon"], rtol=0, atol=1e-12)
    k = a["contact_on"].shape[1]
    np.testing.assert_allclose(a["contact_off"], b["contact_off"][:, :k], rtol=0, atol=1e-12)
    np.testing.assert_allclose(a["peak_contact_force"], b["peak_contact_force"], rtol=1e-9,
                               atol=1e-12)


def test_jit_records_the_same_history_as_numpy_engine():
    sw = gswitch.Switch(mass=0.067e-3, stiffness=48.0, gap=0.53e-3, preload=0.05,
                        contact=gswitch.KelvinVoigt(1e5, 0.01))
    pulse = Trapezoid(300 * G, 1e-3, 2e-4, 2e-4)
    inp, _ = prepare(sw, pulse, 2e-3)
    inp.t_eval = np.linspace(0, 2e-3, 501)[None, :]
    a = core.run(inp)
    b = jit.run(inp)
    assert np.isfinite(b["displacement"]).all()
    # the same closed form evaluated at the same times
    np.testing.assert_allclose(a["displacement"], b["displacement"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(a["contact_force"], b["contact_force"], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize(
    "law",
    [gswitch.Impact(), gswitch.HuntCrossley(1e9, 0.7), gswitch.LankaraniNikravesh(1e9, 0.9),
     gswitch.Flores(1e9, 0.5)],
    ids=["impact", "hunt-crossley", "lankarani-nikravesh", "flores"],
)
@pytest.mark.parametrize("duration", [2e-3, None], ids=["2ms", "whole"])
def test_jit_nonlinear_contact_agrees_with_numpy_engine(law, duration):
    rng = np.random.default_rng(7)
    n = 60
    sw = gswitch.Switch(mass=0.067e-3, stiffness=rng.uniform(40, 100, n), gap=0.53e-3,
                        preload=rng.uniform(0, 0.05, n), contact=law)
    pulse = HalfSine(rng.uniform(200, 400, n) * G, rng.uniform(1e-4, 1e-3, n))
    inp, _ = prepare(sw, pulse, duration)
    assert jit.supports(inp)
    a = core.run(inp)
    b = jit.run(inp)
    np.testing.assert_array_equal(a["closed"], b["closed"])
    np.testing.assert_array_equal(a["n_contacts"], b["n_contacts"])
    # the same Dormand-Prince steps and step control in both: agreement far below the
    # integration tolerance (measured ~1e-12 s, ~1e-18 m)
    k = a["contact_off"].shape[1]
    np.testing.assert_allclose(a["contact_off"], b["contact_off"][:, :k], rtol=0, atol=1e-10)
    np.testing.assert_allclose(a["max_displacement"], b["max_displacement"], rtol=0, atol=1e-14)
    # both sample the force at 8 points per step: peaks agree to the sampling (~1e-6)
    np.testing.assert_allclose(a["peak_contact_force"], b["peak_contact_force"], rtol=1e-4)
    assert (b["status"] == 0).all()
