"""Benchmark: the batch engine (``simulate``) vs a scipy LSODA event loop, PF-1 contact cases.

Run on demand (not collected by pytest)::

    python benchmarks/bench_engine.py [--repeat 3] [--subset 30]

Cases: the PF-1 as published (Cui et al., Micromachines 2025, 16, 459): m = 0.067 g,
k = 48 N/m, gap 0.53 mm, no preload, no viscous damping, half-sine pulses on a 100 x 100 grid of
peaks 200-400 g and widths 100-1000 us (10,000 cases), 2 ms window, with a Kelvin-Voigt
electrode K = 1e5 N/m, C = 0.01 N s/m; and 1,000 cases (40 x 25 grid) with the ADAMS IMPACT
law at its defaults. The comparison integrates the same model with ``solve_ivp(method="LSODA",
rtol=1e-9, atol=1e-12)`` with gap events (terminal, restart at each) and crest events, on a
random subset of cases, in the same process. Each measurement is repeated and the median
quoted.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

from gswitch import G, Impact, KelvinVoigt, Switch
from gswitch.pulses import HalfSine
from gswitch.simulate import simulate

M, K, D, T = 0.067e-3, 48.0, 0.53e-3, 2e-3


def lsoda_case(peak: float, width: float, law) -> dict:
    """One case with scipy LSODA: gap events restart the integration, crests give dm."""
    p = law.arrays()
    w0 = np.pi / width
    vminus = [0.0]

    def rhs(t, y):
        a = peak * np.sin(w0 * t) if t < width else 0.0
        P = float(law.kernel(p, y[0] - D, y[1], vminus[0]))
        return [y[1], a - (K * y[0] + P) / M]

    def crest(t, y):
        return y[1]

    crest.direction = -1
    t, y = 0.0, np.array([0.0, 0.0])
    inside = False
    closure = np.nan
    umax = 0.0
    edges = [width, T]
    while t < T:
        t_end = next(e for e in edges if e > t)

        def gap(tt, yy, inside=inside):
            return yy[0] - D + (1e-15 * D if inside else -1e-15 * D)

        gap.terminal = True
        gap.direction = -1 if inside else 1
        s = solve_ivp(rhs, (t, t_end), y, method="LSODA", rtol=1e-9, atol=1e-12,
                      events=[gap, crest])
        for yc in s.y_events[1]:
            umax = max(umax, yc[0])
        t, y = float(s.t[-1]), s.y[:, -1].copy()
        if s.status == 1 and s.t_events[0].size:
            y = s.y_events[0][-1].copy()
            y[0] = D
            if not inside:
                vminus[0] = y[1]
                if np.isnan(closure):
                    closure = t
            inside = not inside
    umax = max(umax, y[0])
    return dict(closure_time=closure, max_displacement=umax)


def bench(law, n_peak: int, n_width: int, subset: int, repeat: int, rng) -> dict:
    peaks = np.linspace(200.0, 400.0, n_peak) * G
    widths = np.linspace(100e-6, 1000e-6, n_width)
    P, W = np.meshgrid(peaks, widths, indexing="ij")
    sw = Switch(mass=M, stiffness=K, gap=D, contact=law)
    pulse = HalfSine(P.ravel(), W.ravel())
    n = P.size
    simulate(sw, HalfSine(P.ravel()[:2], W.ravel()[:2]), T)  # warm-up (numba compilation)
    t_fast, res = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = simulate(sw, pulse, T)
        t_fast.append((time.perf_counter() - t0) / n)
    pick = rng.choice(n, size=min(subset, n), replace=False)
    t_ref, dct, ddm = [], 0.0, 0.0
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = [lsoda_case(P.ravel()[i], W.ravel()[i], law) for i in pick]
        t_ref.append((time.perf_counter() - t0) / pick.size)
    for i, o in zip(pick, out, strict=True):
        a, b = res.closure_time[i], o["closure_time"]
        if np.isnan(a) != np.isnan(b):
            dct = np.inf
        elif not np.isnan(a):
            dct = max(dct, abs(a - b))
        ddm = max(ddm, abs(res.max_displacement[i] - o["max_displacement"]))
    fast = statistics.median(t_fast)
    ref = statistics.median(t_ref)
    return dict(law=type(law).__name__, n=n, subset=pick.size, fast=fast, ref=ref,
                ratio=ref / fast, dct=dct, ddm=ddm, closed=int(np.sum(res.closed)),
                status_ok=bool(np.all(res.status == 0)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--subset", type=int, default=30)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    rows = [
        bench(KelvinVoigt(1e5, 0.01), 100, 100, args.subset, args.repeat, rng),
        bench(Impact(), 40, 25, max(args.subset // 3, 5), args.repeat, rng),
    ]
    print(f"PF-1 as published, half-sine 200-400 g x 100-1000 us, 2 ms; median of {args.repeat}")
    hdr = (f"{'contact':<12}{'cases':>7}{'closed':>8}{'simulate/case':>15}{'LSODA/case':>13}"
           f"{'ratio':>8}{'max|dtc|':>11}{'max|ddm|':>11}  status")
    print(hdr)
    for r in rows:
        print(f"{r['law']:<12}{r['n']:>7}{r['closed']:>8}{r['fast'] * 1e6:>12.1f} us"
              f"{r['ref'] * 1e3:>10.2f} ms{r['ratio']:>8.0f}{r['dct']:>11.1e}{r['ddm']:>11.1e}"
              f"  {'ok' if r['status_ok'] else 'NOT OK'}  (LSODA on {r['subset']} cases)")


if __name__ == "__main__":
    main()
