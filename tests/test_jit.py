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


def test_jit_declines_nonlinear_contact():
    sw = gswitch.Switch(mass=1e-4, stiffness=50.0, gap=1e-3, contact=gswitch.Impact())
    inp, _ = prepare(sw, HalfSine(300 * G, 5e-4), 2e-3)
    assert not jit.supports(inp)
