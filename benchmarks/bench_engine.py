"""Benchmark: the fast engine per core vs a competent scipy LSODA baseline, PF-1 contact cases.

Run on demand (not collected by pytest)::

    python benchmarks/bench_engine.py [--n 10000] [--subset 40] [--repeat 3]

Cases: the PF-1 as published (Cui et al., Micromachines 2025, 16, 459): m = 0.067 g,
k = 48 N/m, gap 0.53 mm, no preload, no viscous damping, 2 ms window; ``n`` random half-sine
pulses, peaks uniform in 200-400 g and widths in 100-1000 us (seeded). Two electrodes:
Kelvin-Voigt K = 1e5 N/m, C = 0.01 N s/m (closed form) and ADAMS IMPACT at its defaults
(integrated).

Per core: the kernel runs with ``GSWITCH_THREADS=1`` (set before import) against the
single-threaded baseline, both in this process, and the medians of ``repeat`` runs are
compared (a threaded-vs-serial ratio would be skewed by the load of a shared machine). Times
are the process's CPU time (``time.process_time``): with one thread on each side this is the
time each side computed, not the time it waited for a core on a loaded machine.

Baseline: ``solve_ivp(method="LSODA", rtol=1e-9, atol=1e-12)`` with the right-hand side
written with plain floats and ``math`` (no numpy on scalars), a terminal gap event with a
restart at each (the contact force is not smooth there), a restart at the pulse end, and a
crest event for the maximum displacement; on a random subset of the cases.

Floor: the closure time of the same cases from the closed form of the contact-free linear
model (the paper's Eq. 3 and its free residual), vectorised with numpy over the batch (a grid
for the first crossing, then Newton): no engine can find a closure faster than evaluating
it. Reported as the ratio of the engine's time per case to this floor. The floor's grid steps
over a grazing closure (one case of the 10,000: 316.5 g / 227 us, a crest 1.2e-4 of the gap
above it, at 1.95 ms); the count of such cases is printed beside it.

Memory: the bytes per case of the summary outputs the engine returns (every per-case array
plus the contact intervals it stores), from the arrays' ``nbytes``.
"""

from __future__ import annotations

import os

os.environ.setdefault("GSWITCH_THREADS", "1")  # per core: one kernel thread

import argparse  # noqa: E402
import math  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from gswitch import G, Impact, KelvinVoigt, Switch  # noqa: E402
from gswitch.engine import jit  # noqa: E402
from gswitch.pulses import HalfSine  # noqa: E402
from gswitch.simulate import prepare  # noqa: E402

M, K, D, T = 0.067e-3, 48.0, 0.53e-3, 2e-3


def _force_kv(Kc, Cc):
    def f(pen, v):
        if pen <= 0.0:
            return 0.0
        p = Kc * pen + Cc * v
        return p if p > 0.0 else 0.0

    return f


def _force_impact(Kc, e, Cmax, dmax):
    def f(pen, v):
        if pen <= 0.0:
            return 0.0
        x = pen / dmax if pen < dmax else 1.0
        p = Kc * pen**e + Cmax * x * x * (3.0 - 2.0 * x) * v
        return p if p > 0.0 else 0.0

    return f


def lsoda_case(peak: float, width: float, force) -> tuple[float, float]:
    """One case with scipy LSODA: (closure time, max displacement)."""
    w0 = math.pi / width
    sin = math.sin

    def rhs(t, y):
        u = y[0]
        v = y[1]
        a = peak * sin(w0 * t) if t < width else 0.0
        return [v, a - (K * u + force(u - D, v)) / M]

    def crest(t, y):
        return y[1]

    crest.direction = -1
    t, y = 0.0, [0.0, 0.0]
    inside = False
    closure = math.nan
    umax = 0.0
    while t < T:
        t_end = width if t < width else T
        off = 1e-15 * D if inside else -1e-15 * D

        def gap(tt, yy, off=off):
            return yy[0] - D + off

        gap.terminal = True
        gap.direction = -1 if inside else 1
        s = solve_ivp(
            rhs, (t, t_end), y, method="LSODA", rtol=1e-9, atol=1e-12, events=[gap, crest]
        )
        for yc in s.y_events[1]:
            umax = max(umax, float(yc[0]))
        t, y = float(s.t[-1]), [float(s.y[0, -1]), float(s.y[1, -1])]
        if s.status == 1 and s.t_events[0].size:
            y = [D, float(s.y_events[0][-1][1])]
            if not inside and math.isnan(closure):
                closure = t
            inside = not inside
    return closure, max(umax, y[0])


def floor_closure(peak: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Closure times of the contact-free linear model, vectorised closed form (Eq. 3).

    A 33-point grid brackets the first crossing of ``u = d``; Newton on the closed form
    (displacement and velocity), kept inside the bracket, refines it."""
    wn = math.sqrt(K / M)
    w0 = np.pi / width
    amp = peak / (wn * wn - w0 * w0)
    r = w0 / wn
    ue = amp * (np.sin(w0 * width) - r * np.sin(wn * width))
    ve = amp * w0 * (np.cos(w0 * width) - np.cos(wn * width))

    def uv(t, amp, w0, r, width, ue, ve):
        s = t - width
        inside = t < width
        u = np.where(
            inside,
            amp * (np.sin(w0 * t) - r * np.sin(wn * t)),
            ue * np.cos(wn * s) + ve / wn * np.sin(wn * s),
        )
        v = np.where(
            inside,
            amp * w0 * (np.cos(w0 * t) - np.cos(wn * t)),
            -ue * wn * np.sin(wn * s) + ve * np.cos(wn * s),
        )
        return u, v

    grid = np.linspace(0.0, T, 33)
    col = (amp[:, None], w0[:, None], r[:, None], width[:, None], ue[:, None], ve[:, None])
    above = uv(grid[None, :], *col)[0] >= D
    hit = above.any(axis=1)
    j = np.argmax(above, axis=1)
    lo = grid[np.maximum(j - 1, 0)]
    hi = grid[j]
    t = 0.5 * (lo + hi)
    args = (amp, w0, r, width, ue, ve)
    for _ in range(6):
        u, v = uv(t, *args)
        t = np.clip(t - (u - D) / np.where(v > 0, v, np.inf), lo, hi)
    return np.where(hit, t, np.nan)


def bench(law, force, peaks, widths, subset, repeat, rng, rtol=1e-10) -> dict:
    sw = Switch(mass=M, stiffness=K, gap=D, contact=law)
    n = peaks.size
    inp, _ = prepare(sw, HalfSine(peaks, widths), T)
    inp.rtol = rtol
    jit.run(prepare(sw, HalfSine(peaks[:4], widths[:4]), T)[0])  # warm-up (compile/load)
    t_fast, res = [], None
    for _ in range(repeat):
        t0 = time.process_time()
        res = jit.run(inp)
        t_fast.append((time.process_time() - t0) / n)
    pick = rng.choice(n, size=min(subset, n), replace=False)
    t_ref, out = [], []
    for _ in range(repeat):
        t0 = time.process_time()
        out = [lsoda_case(float(peaks[i]), float(widths[i]), force) for i in pick]
        t_ref.append((time.process_time() - t0) / pick.size)
    t_floor = []
    for _ in range(repeat):
        t0 = time.process_time()
        fl = floor_closure(peaks, widths)
        t_floor.append((time.process_time() - t0) / n)
    dct = ddm = 0.0
    for i, (tc, dm) in zip(pick, out, strict=True):
        a = res["closure_time"][i]
        if np.isnan(a) != np.isnan(tc):
            dct = math.inf
        elif not np.isnan(a):
            dct = max(dct, abs(a - tc))
        ddm = max(ddm, abs(res["max_displacement"][i] - dm))
    same = np.isnan(fl) == np.isnan(res["closure_time"])
    dfl = np.nanmax(np.abs(fl - res["closure_time"]))
    per_case = {k: v for k, v in res.items() if isinstance(v, np.ndarray) and v.shape[:1] == (n,)}
    mem = (
        sum(v.nbytes for v in per_case.values())
        + res["contact_times"].nbytes
        + res["contact_ptr"].nbytes
    ) / n
    fast = statistics.median(t_fast)
    ref = statistics.median(t_ref)
    flo = statistics.median(t_floor)
    return dict(
        law=type(law).__name__,
        rtol=rtol,
        n=n,
        subset=pick.size,
        fast=fast,
        ref=ref,
        floor=flo,
        ratio=ref / fast,
        over_floor=fast / flo,
        dct=dct,
        ddm=ddm,
        mem=mem,
        closed=int(np.sum(res["closed"])),
        ok=bool(np.all(res["status"] == 0)),
        steps=float(np.mean(res["steps"])),
        floor_differs=int(np.sum(~same)),
        dfl=dfl,
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10000)
    ap.add_argument("--subset", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    rng = np.random.default_rng(20250459)
    peaks = rng.uniform(200.0, 400.0, args.n) * G
    widths = rng.uniform(100e-6, 1000e-6, args.n)
    imp = Impact()
    load0 = os.getloadavg()
    rows = []
    # the engine's default rtol (1e-10) and the baseline's (1e-9); the Kelvin-Voigt contact
    # is in closed form (rtol unused)
    for rtol in (1e-10, 1e-9):
        rows.append(
            bench(
                KelvinVoigt(1e5, 0.01),
                _force_kv(1e5, 0.01),
                peaks,
                widths,
                args.subset,
                args.repeat,
                rng,
                rtol,
            )
        )
        rows.append(
            bench(
                imp,
                _force_impact(
                    float(imp.stiffness),
                    float(imp.exponent),
                    float(imp.damping),
                    float(imp.penetration),
                ),
                peaks,
                widths,
                max(args.subset // 2, 5),
                args.repeat,
                rng,
                rtol,
            )
        )
    load1 = os.getloadavg()
    print(
        f"PF-1 as published, {args.n} random half-sines 200-400 g x 100-1000 us, 2 ms; "
        f"GSWITCH_THREADS={os.environ['GSWITCH_THREADS']}; median of {args.repeat}; "
        f"load average {load0[0]:.1f} -> {load1[0]:.1f}"
    )
    print(
        f"{'contact':<12}{'rtol':>7}{'closed':>7}{'engine/case':>13}{'LSODA/case':>12}"
        f"{'ratio':>7}{'floor/case':>12}{'x floor':>9}{'B/case':>8}{'steps':>7}{'|dtc|':>9}"
        f"{'|ddm|':>9}  status"
    )
    for r in rows:
        print(
            f"{r['law']:<12}{r['rtol']:>7.0e}{r['closed']:>7}{r['fast'] * 1e6:>10.2f} us"
            f"{r['ref'] * 1e3:>9.2f} ms{r['ratio']:>7.0f}{r['floor'] * 1e6:>9.2f} us"
            f"{r['over_floor']:>9.1f}{r['mem']:>8.0f}{r['steps']:>7.0f}{r['dct']:>9.1e}"
            f"{r['ddm']:>9.1e}  {'ok' if r['ok'] else 'NOT OK'} (LSODA on {r['subset']})"
        )
        print(
            f"{'':<12}floor closure verdicts: {r['floor_differs']} of {r['n']} differ "
            f"(grazing closures its grid steps over), "
            f"max |closure - floor| {r['dfl']:.1e} s (the floor ignores the contact)"
        )


if __name__ == "__main__":
    main()
