"""The compiled kernel's own machinery: threads, contact storage, the event bounds, settling."""

import math

import mpmath
import numpy as np
import pytest

import closed_form
import gswitch
import kernel_warmup
from gswitch.engine import jit
from gswitch.pulses import HalfSine, Haversine, Rectangular
from gswitch.simulate import prepare, simulate

pytestmark = pytest.mark.skipif(not jit.HAVE_NUMBA, reason="numba not installed")
G = gswitch.G


def _batch(seed, contact, n=600):
    rng = np.random.default_rng(seed)
    sw = gswitch.Switch(
        mass=rng.uniform(0.05e-3, 0.1e-3, n),
        stiffness=rng.uniform(20, 200, n),
        gap=rng.uniform(0.3e-3, 0.8e-3, n),
        damping_ratio=rng.choice([0.0, 0.05, 0.3], n),
        contact=contact,
    )
    pulse = HalfSine(rng.uniform(150, 500, n) * G, rng.uniform(100e-6, 1e-3, n))
    return sw, pulse


@pytest.mark.parametrize(
    "contact", [gswitch.KelvinVoigt(1e5, 0.01), gswitch.Impact()], ids=["kv", "impact"]
)
def test_threaded_batch_equals_one_thread_bit_for_bit(contact, monkeypatch):
    # the batch is split over threads; each case is computed alone, so the split must not
    # change a single bit
    sw, pulse = _batch(3, contact)
    inp, _ = prepare(sw, pulse, 2e-3)
    monkeypatch.setenv("GSWITCH_THREADS", "1")
    a = jit.run(inp)
    monkeypatch.setenv("GSWITCH_THREADS", "2")
    b = jit.run(inp)
    for key in ("closure_time", "max_displacement", "peak_contact_force", "contact_times"):
        np.testing.assert_array_equal(a[key], b[key])


def test_contacts_beyond_the_first_pass_slots_are_stored_exactly():
    # a case's row holds 4 intervals; the rest go to the batch's overflow store.
    # A batch mixing both must give, for each case, what it gives alone
    sw = gswitch.Switch(mass=1e-5, stiffness=3000.0, gap=1e-4, contact=gswitch.KelvinVoigt(1e4))
    peaks = np.array([2e4, 1.2e4, 3e4])
    batch = simulate(sw, Rectangular(peaks, 10e-3), 10e-3)
    for q, pk in enumerate(peaks):
        one = simulate(sw, Rectangular(pk, 10e-3), 10e-3)
        np.testing.assert_array_equal(batch.contacts[q], one.contacts)
    assert max(len(c) for c in batch.contacts) > 4


def test_overflowing_contacts_of_many_cases_on_threads_land_in_their_own_cases(monkeypatch):
    # 600 cases on 2 threads (8 slices of 75), most with more intervals than a row holds:
    # each slice's overflow store grows past its first 64 entries, and every interval is put
    # back into its own case, in order
    monkeypatch.setenv("GSWITCH_THREADS", "2")
    sw = gswitch.Switch(mass=1e-5, stiffness=3000.0, gap=1e-4, contact=gswitch.KelvinVoigt(1e4))
    peaks = np.linspace(1.4e4, 3e4, 600)  # from no contact to ~37 a case
    inp, _ = prepare(sw, Rectangular(peaks, 10e-3), 10e-3)
    r = jit.run(inp)
    nc = r["n_contacts"]
    assert nc.min() == 0 and np.all(np.maximum(nc - 4, 0).reshape(8, 75).sum(axis=1) > 64)
    assert r["contact_times"].shape[0] == r["contact_ptr"][-1] == nc.sum()
    for q in (0, 150, 337, 599):
        one = simulate(sw, Rectangular(peaks[q], 10e-3), 10e-3)
        a, b = r["contact_ptr"][q], r["contact_ptr"][q + 1]
        np.testing.assert_array_equal(r["contact_times"][a:b], one.contacts)
    assert np.all(np.diff(r["contact_times"].ravel()[: 2 * nc[0]]) >= 0.0)


def test_a_fresh_build_and_the_cached_kernel_give_the_same_bits(tmp_path):
    # the kernel compiled in one process and the same kernel loaded from numba's cache by the
    # next one must compute the same floating-point operations (with the compiler's
    # contraction they did not: outputs ~1e-15 apart); the integrated laws. The fresh build is
    # the session's warm-up (kernel_warmup.py) when it built the kernel, else one here in a
    # new cache
    import os

    env = dict(os.environ, GSWITCH_THREADS="1")
    fresh = kernel_warmup.fresh_rigid_run()
    if fresh is None:
        env["NUMBA_CACHE_DIR"] = str(tmp_path / "cache")
        fresh = tmp_path / "fresh.npz"
        assert kernel_warmup.run_repro(fresh, env)["misses"] > 0
    cached = kernel_warmup.run_repro(tmp_path / "cached.npz", env)
    assert cached["hits"] > 0 and cached["misses"] == 0, cached  # it loaded the cache
    runs = [np.load(fresh), np.load(tmp_path / "cached.npz")]
    assert runs[0].files == runs[1].files
    for key in runs[0].files:
        np.testing.assert_array_equal(runs[0][key], runs[1][key], err_msg=key)


def test_hermite_bound_rules_out_a_root_only_when_it_is_absent():
    # the interval certificate: max of the cubic Hermite interpolant + M4 h^4/384 < 0 proves
    # g < 0 on [a, b]. On g = cos(w t) - c (M4 = w^4) with crests just above and below zero,
    # it must never rule out an interval where g reaches 0; and it must rule out the clear
    # cases (a crest 10 % below zero over a quarter period)
    w = 2 * math.pi
    ruled = 0
    for c in np.linspace(0.9, 1.1, 81):
        for a, b in ((-0.3, 0.4), (-0.1, 0.05), (-0.02, 0.3), (0.1, 0.35), (-0.125, 0.125)):
            g = [math.cos(w * x) - c for x in (a, b)]
            p = [-w * math.sin(w * x) for x in (a, b)]
            hmx, _ = jit._cubic_max(g[0], p[0], g[1], p[1], b - a)
            if hmx + w**4 * (b - a) ** 4 / 384.0 < 0.0:
                ruled += 1
                true_max = np.max(np.cos(w * np.linspace(a, b, 100001)) - c)
                assert true_max < 0.0
    assert ruled > 50


def test_the_dense_outputs_derivative_and_its_newton_zero():
    # _dvald: the same value as _dval and the polynomial's exact derivative (against the
    # derivative of the same nested form in exact rational arithmetic); _dzero: the crossing of
    # the polynomial to 3e-14 of the step, from either side, also from a start on the surface
    from fractions import Fraction as Fr

    rng = np.random.default_rng(5)
    for _ in range(200):
        S = np.zeros((1, 23))
        S[0, :14] = rng.normal(size=14) * np.array([1.0, 0.3, 0.1, 0.03, 0.01, 3e-3, 1e-3] * 2)
        S[0, 14] = rng.normal()
        S[0, 15] = rng.normal()

        def poly(x, o, S=S):
            y = 1 - x
            f = x * Fr(S[0, o + 6]) + Fr(S[0, o + 5])
            for k, z in zip(range(4, -1, -1), (y, x, y, x, y), strict=True):
                f = z * f + Fr(S[0, o + k])
            return x * f + Fr(S[0, 14 + o // 7])

        for iv in (0, 1):
            o = 7 * iv
            for x in rng.uniform(0.0, 1.0, 5):
                val, der = jit._dvald(S, 0, iv, float(x))
                assert val == jit._dval(S, 0, float(x))[iv]
                xf = Fr(float(x))
                eps = Fr(1, 10**30)
                exact = (poly(xf + eps, o) - poly(xf - eps, o)) / (2 * eps)
                assert abs(der - float(exact)) <= 1e-13 * max(1.0, abs(float(exact)))
    # a crossing: u(x) = u0 + x (F0 + (1 - x) F1), a quadratic with a known root; from above
    # (the separation) and, mirrored, from below (a trough's velocity)
    for c in (1e-9, 1e-3, 0.2, 0.5, 0.99):
        root = (-0.7 + math.sqrt(0.49 + 1.2 * c)) / 0.6  # 0.3 x^2 + 0.7 x = c
        for sgn in (1.0, -1.0):
            S = np.zeros((1, 23))
            S[0, 14] = sgn * (0.5 + c)
            S[0, 0] = -sgn
            S[0, 1] = 0.3 * sgn
            x = jit._dzero(S, 0, 0, sgn * 0.5, 1.0, sgn > 0.0)
            assert abs(x - root) <= 3e-14


def test_the_crest_guess_is_the_quintic_hermites():
    # _crest5: the crest of the quintic Hermite interpolant from its end data (here an exact
    # quintic, so its crest exactly), to 1e-12 of the step
    rng = np.random.default_rng(11)
    for _ in range(200):
        xc = rng.uniform(0.05, 0.95)
        c = rng.normal(size=6) * 0.1
        # u'(x) = (xc - x) (1 + c3 x + c4 x^2 + c5 x^3 / 3): positive before xc, negative after
        c[3:] = rng.uniform(-0.3, 0.3, 3)

        def du(x, xc=xc, c=c):
            return (xc - x) * (1.0 + c[3] * x + c[4] * x * x + c[5] * x**3 / 3.0)

        xs = np.linspace(0.0, 1.0, 2001)
        if np.any(du(xs[xs < xc]) <= 0.0) or np.any(du(xs[xs > xc]) >= 0.0):
            continue

        def ddu(x, du=du, e=1e-6):
            return (du(x + e) - du(x - e)) / (2 * e)

        # the displacement's change over the step: the integral of u' (Simpson, exact here)
        xq = np.linspace(0.0, 1.0, 401)
        w = np.ones(401)
        w[1:-1:2] = 4.0
        w[2:-1:2] = 2.0
        dd = float(np.sum(w * du(xq)) / (3 * 400))
        x = jit._crest5(dd, du(0.0), ddu(0.0), du(1.0), ddu(1.0))
        assert abs(x - xc) <= 1e-7  # the end slopes' finite differences: ~1e-9


def test_the_step_controllers_coarse_log2_and_exp2_are_within_their_bounds():
    # _log2c within 9e-4 of log2, _exp2c within 1.1e-4 relative of 2^y; both continuous
    # (exact on the binades' ends) and increasing, so the step factor err^-a is monotone
    xs = np.unique(np.concatenate([np.geomspace(1e-10, 1e10, 20001), 2.0 ** np.arange(-33, 34)]))
    lg = np.array([jit._log2c(float(x)) for x in xs])
    assert np.max(np.abs(lg - np.log2(xs))) <= 9e-4
    assert np.all(np.diff(lg) > 0.0)
    assert all(jit._log2c(2.0**k) == k for k in range(-33, 34))
    ys = np.unique(np.concatenate([np.linspace(-40.0, 40.0, 40001), np.arange(-40.0, 41.0)]))
    ex = np.array([jit._exp2c(float(y)) for y in ys])
    assert np.max(np.abs(ex / 2.0**ys - 1.0)) <= 1.1e-4
    assert np.all(np.diff(ex) > 0.0)
    assert all(jit._exp2c(float(k)) == 2.0**k for k in range(-40, 41))


def test_linear_maximum_is_exact_at_every_frequency_ratio():
    # no contact law, gap out of reach, whole response of an undamped oscillator under a
    # haversine: the maximum is the larger of the forced-phase maximum and the residual
    # amplitude sqrt(u_e^2 + (v_e/wn)^2) (exact), at every ratio, including the ratios
    # width/Tn = 2, 3, ... where the residual vanishes and the crest sits on a window end
    width = 1e-3
    f = np.concatenate([np.linspace(210.0, 9010.0, 61), [2000.0, 3000.0, 5000.0, 8000.0]])
    wn = 2 * np.pi * f
    sw = gswitch.Switch(mass=1.0, stiffness=wn**2, gap=1.0)
    r = simulate(sw, Haversine(1.0, width))
    w = 2 * np.pi / width
    tt = np.linspace(0.0, width, 400001)
    W = wn[:, None]
    u = 0.5 * ((1 - np.cos(W * tt)) / W**2 - (np.cos(w * tt) - np.cos(W * tt)) / (W**2 - w**2))
    v = 0.5 * (np.sin(W * tt) / W + (w * np.sin(w * tt) - W * np.sin(W * tt)) / (W**2 - w**2))
    resid = np.hypot(u[:, -1], v[:, -1] / wn)
    exact = np.maximum(u.max(axis=1), resid)
    # grid error of the forced maximum: (wn dt)^2 / 8 relative, below 1e-9 here
    np.testing.assert_allclose(r.max_displacement, exact, rtol=1e-9)


def test_flights_below_the_settling_resolution_merge_into_one_contact():
    # a bounce sequence under a sustained load, resolved at 1e-10 Tn (nothing merged) and at a
    # coarse resolution: every flight shorter than the resolution joins its two contacts, so
    # the merged run's intervals are exactly the unions of the fine run's, its bounce count
    # drops by the number merged, and its contact time grows by the merged flights. (Kelvin-
    # Voigt: its force does not depend on the approach speed, which a merged contact keeps
    # from its first impact, so the motion itself is the same in both runs.)
    sw = gswitch.Switch(
        mass=1e-5, stiffness=100.0, gap=1e-4, contact=gswitch.KelvinVoigt(1e4, 0.02)
    )
    inp, _ = prepare(sw, Rectangular(3000.0, 5e-3), 5e-3)
    fine = jit.run(inp)
    c = fine["contact_times"]
    flights = c[1:, 0] - c[:-1, 1]
    tn = 2 * math.pi * math.sqrt(1e-5 / 100.0)
    assert flights.size >= 4
    res = float(np.sort(flights)[2]) * 1.0001 / tn  # merges the three shortest flights
    inp.settle_resolution = res
    coarse = jit.run(inp)
    short = flights <= res * tn
    assert fine["settled"][0] == 0 and coarse["settled"][0] == short.sum() == 3
    assert coarse["n_contacts"][0] == fine["n_contacts"][0] - 3
    keep_on = np.concatenate([[True], ~short])
    keep_off = np.concatenate([~short, [True]])
    np.testing.assert_allclose(coarse["contact_times"][:, 0], c[keep_on, 0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(coarse["contact_times"][:, 1], c[keep_off, 1], rtol=0, atol=1e-15)
    assert coarse["contact_duration"][0] == pytest.approx(
        fine["contact_duration"][0] + flights[short].sum(), rel=1e-12
    )


def test_resting_kelvin_voigt_contact_releases_at_the_closed_form_time():
    # a damped Kelvin-Voigt contact pressed by a step load rests (the search once crawled on
    # the rounding noise of the decayed transient and ran out of events). At the step's end T
    # the transient has decayed by exp(-C/(2m) (T - t_land)) ~ exp(-115), so the mass sits at
    # the static penetration delta = (m a - k d) / (k + K) at rest; the release is then closed
    # form: the pressed oscillator (k + K, C) from (d + delta, 0) until the force K (u - d) +
    # C u' falls to zero, then free flight under k back to the gap. Tolerance 1e-9 Tn: the
    # engine's events are roots of the exact solution to rounding, the closed form is exact to
    # exp(-115).
    from scipy.optimize import brentq

    m, k, d, K, C, acc, T = 1e-5, 100.0, 1e-4, 1e5, 0.5, 1e4, 5e-3
    sw = gswitch.Switch(mass=m, stiffness=k, gap=d, contact=gswitch.KelvinVoigt(K, C))
    r = simulate(sw, Rectangular(acc, T), 6e-3)
    assert r.status == 0 and r.contacts.shape[0] >= 2
    t_land, t_off = r.contacts[-1]
    assert t_land < T - 40.0 * 2 * m / C  # resting long enough for the decay above
    ue = K * d / (k + K)  # equilibrium of the pressed oscillator without load
    x0 = d + (m * acc - k * d) / (k + K) - ue
    sig, wn2 = C / (2 * m), (k + K) / m
    wd = math.sqrt(wn2 - sig * sig)

    def x(t):
        return x0 * math.exp(-sig * t) * (math.cos(wd * t) + sig / wd * math.sin(wd * t))

    def xd(t):
        return -x0 * wn2 / wd * math.exp(-sig * t) * math.sin(wd * t)

    tr = brentq(lambda t: K * (x(t) + ue - d) + C * xd(t), 0.0, math.pi / wd, xtol=1e-18)
    ur, vr = ue + x(tr), xd(tr)
    w0 = math.sqrt(k / m)
    ts = brentq(
        lambda s: ur * math.cos(w0 * s) + vr / w0 * math.sin(w0 * s) - d,
        0.0,
        math.pi / w0,
        xtol=1e-18,
    )
    tn = 2 * math.pi / w0
    assert abs(t_off - (T + tr + ts)) <= 1e-9 * tn


def test_lightly_damped_resonance_matches_the_duhamel_oracle():
    # forcing at (or within 0.1 of) the natural frequency with 0 < zeta << 1: the plain
    # particular solution is ~1/zeta times the response and cancels against the free part
    # (eps/zeta error, and event bounds too loose to prove anything: status max_events). The
    # damped zero-state branch is exact to round-off; 1e-9 is the engine's crest accuracy
    # (grid of the golden-section refinement), the measured error is ~1e-15
    m, k, gap = 1.9495265988540837e-05, 5.0, 1e-5
    tn = 2 * math.pi * math.sqrt(m / k)
    zeta = np.array([1e-16, 1e-12, 1e-8, 1e-6, 1e-5, 3e-5, 1e-3, 0.05])[:, None, None]
    detune = np.array([0.0, 1e-9, -1e-6, 1e-5, -1e-3, 0.05, 0.099])[None, :, None]
    peaks = (k / m * gap * np.array([0.1, 1.0, 10.0]))[None, None, :]
    for shape, periods in ((HalfSine, 0.5), (Haversine, 1.0)):
        # width chosen so that the pulse's frequency is wn (1 + detune)
        pulse = shape(peaks, periods * tn / (1.0 + detune))
        sw = gswitch.Switch(mass=m, stiffness=k, gap=gap, damping_ratio=zeta)
        r = simulate(sw, pulse, duration=1.5 * tn)
        dm, _ = closed_form.peak(sw, pulse, 1.5 * tn)
        assert np.all(r.status == 0)
        np.testing.assert_allclose(r.max_displacement, dm, rtol=1e-9)


def _zero_state_exact(sig, beta, w, tau):
    """``x, x'`` of the damped zero-state response to ``e^(i w t)`` at 60 digits (mpmath)."""
    with mpmath.workdps(60):
        sig, beta, w, tau = (mpmath.mpf(v) for v in (sig, beta, w, tau))
        r, rb, iw = -sig + 1j * beta, -sig - 1j * beta, 1j * w

        def e(q):
            return (mpmath.exp(q * tau) - mpmath.exp(iw * tau)) / (q - iw)

        x = (e(r) - e(rb)) / (2j * beta)
        xd = (r * e(r) - rb * e(rb)) / (2j * beta)
        return complex(x), complex(xd)


@pytest.mark.parametrize("zeta", [1e-16, 1e-9, 1e-4, 0.099])
def test_damped_zero_state_response_is_free_of_cancellation(zeta):
    # the damped near-resonance branch against the same formula at 60 digits, where the
    # 1/(r - i w) cancellation is harmless: the error is a few eps of the response scale
    # (|x| <= t / (2 beta) + 1/(beta (beta + w)) bounds the terms), 1e-13 leaves a margin for
    # the ~wt eps phase error of sin(w t) at 50 periods
    wn = 2 * math.pi * 1000.0
    sig = zeta * wn
    beta = math.sqrt(wn * wn - sig * sig)
    for ratio in (1.0, 1.0 + 1e-12, 1.0 - 1e-7, 0.95, 1.099):
        w = ratio * wn
        for tau in (0.0, 1e-9, 1.3e-4, 7.7e-3, 5e-2):
            xr, xi, dr, di = jit._zs_damped(sig, beta, w, tau)
            x, xd = _zero_state_exact(sig, beta, w, tau)
            scale = tau / (2 * beta) + 1.0 / (beta * (beta + w))
            assert abs(complex(xr, xi) - x) <= 1e-13 * scale
            assert abs(complex(dr, di) - xd) <= 1e-13 * wn * scale


def test_damped_resonance_derivative_bounds_hold_over_the_interval():
    # the event search proves an interval root-free from B[n] >= max |u^(n)| over [a, b]: on
    # the damped near-resonance branch every sampled derivative must lie under its bound, and
    # the bounds must stay at the response scale (not ~1/zeta larger, which stalled the search)
    wn = 2 * math.pi * 1000.0
    for zeta in (1e-12, 1e-6, 1e-3, 0.05):
        for ratio in (1.0, 1.0 + 1e-6, 0.93):
            P = jit._make(1e-4, -0.3, zeta * wn, wn * wn, 2e3, -1e5, 3e4, -1e4, ratio * wn)
            assert P[10] == 2.0
            for a, b in ((0.0, 1e-4), (2e-3, 2.6e-3), (0.0, 1e-2)):
                B = jit._ubounds(P, a, b)
                worst = np.zeros(8)
                for tau in np.linspace(a, b, 401):
                    D, _ = jit._derivs(P, tau)
                    worst = np.maximum(worst, np.abs(D))
                for n in range(1, 8):
                    assert worst[n] <= B[n] * (1 + 1e-12)
                # a loose bound is still honest, but a 1/zeta one fails the search: the
                # bound of u' stays within 20x its sampled maximum (measured 1.0-11.4x)
                assert B[1] <= 20.0 * worst[1]


def test_impact_rebound_passes_the_force_zero_inside_the_gap_on_the_clamped_law():
    # The PF-1 on the Adams-default IMPACT law (over-damped): in the rebound the damping term
    # outweighs the elastic one, so the force is clamped at zero while the mass is still inside
    # the gap. The kernel integrates the unclamped law while pressed and locates its zero (the
    # clamp's kink) as an event; past it the clamped law. On the recorded history: samples
    # inside the gap with zero force exist, the unclamped law is negative at each of them (the
    # clamp acts there, not a separation), and the force is never negative.
    sw = gswitch.Switch(mass=0.067e-3, stiffness=48.0, gap=0.53e-3, contact=gswitch.Impact())
    inp, _ = prepare(sw, HalfSine(300 * G, 500e-6), 2e-3)
    inp.t_eval = np.linspace(0.0, 2e-3, 4001)[None, :]
    out = jit.run(inp)
    assert out["status"][0] == 0 and out["n_contacts"][0] >= 1
    u, v, f = out["displacement"][0], out["velocity"][0], out["contact_force"][0]
    assert np.all(f >= 0.0)
    past = np.flatnonzero((u > float(sw.gap)) & (f == 0.0) & (v < 0.0))
    assert past.size > 0
    kind = inp.contact_kind
    q = kind.pack(inp.contact, 1)[0]
    d = float(sw.gap)
    raw = [gswitch.contact.law_force_raw(kind.code, q, u[j] - d, v[j], 0.0) for j in past]
    assert max(raw) < 0.0
