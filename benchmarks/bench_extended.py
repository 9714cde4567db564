"""Benchmark: the compiled extended-model kernel against the rigid engine and the scipy path.

Run on demand (not collected by pytest)::

    python benchmarks/bench_extended.py [--n 2000] [--subset 10] [--repeat 5] [--only NAME]

(``--only electrode``: only the rows whose name contains ``NAME``; the same cases.
``--by-contacts``: also the compliant-electrode cases in groups by their contact count, each
group on both engines: a case's cost against the contacts its physics makes.)

Three pairs, each timed in the same process, per core (``GSWITCH_THREADS=1``, set before
import), CPU time of the process (``time.process_time``), medians of ``repeat`` runs, the two
sides of a pair alternated:

- **Compliant electrode vs rigid**: the PF-1 as published (Cui et al., Micromachines 2025, 16,
  459: m = 0.067 g, k = 48 N/m, gap 0.53 mm), Kelvin-Voigt contact K = 1e5 N/m, C = 0.01 N s/m,
  2 ms window, ``n`` random half-sines (200-400 g, 100-1000 us, seeded). Rigid: the compiled
  rigid engine (:mod:`gswitch.engine.jit`). Compliant: the same cases with an electrode of a
  tenth of the mass on a spring 100 times stiffer (4.2 kHz against the mass's 135 Hz),
  through :mod:`gswitch.engine.jit_extended`.
- **Squeeze film vs constant damping**: a MEMS switch (1 ug, 1 N/m, 5 um gap; Hunt-Crossley
  contact 1e9 N/m^1.5, e = 0.7, or Kelvin-Voigt 1e3 N/m, 1e-6 N s/m) with a 100 x 100 um
  plate over a 6 um film (1 atm, rarefied: a 1 um contact dimple), ``n`` random half-sines
  (500-1500 g, 0.2-1 ms), whole response; against the rigid engine with the film's
  coefficient at rest as a constant damping.
- **Perforated film vs constant damping**: the same, the plate perforated (5 um holes on a
  20 um square pitch through a 2 um plate; Bao et al.'s modified Reynolds series,
  :func:`gswitch.squeeze.perforated_film`).

The ``contacts/case`` column gives each side's mean contact count (extended / baseline): the
physics sets it (the light electrode chatters: ~4.9 contacts a case against ~0.8 on the rigid
one), and a closed-form phase's cost goes with its events.

Both kernels run at ``rtol = 1e-10`` (:func:`gswitch.simulate`'s default). Fast vs reference:
the scipy path :mod:`gswitch.engine.extended` (DOP853, ``rtol = 1e-12``, one case at a time) on
a random ``subset`` of the extended cases of each pair.
"""

from __future__ import annotations

import os

os.environ.setdefault("GSWITCH_THREADS", "1")  # per core: one kernel thread

import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import gswitch  # noqa: E402
from gswitch.electrode import Electrode  # noqa: E402
from gswitch.engine import extended, jit, jit_extended  # noqa: E402
from gswitch.simulate import prepare  # noqa: E402
from gswitch.squeeze import SqueezeFilm  # noqa: E402

G = gswitch.G


def _cpu(fn, repeat):
    """Median CPU time [s] of ``repeat`` calls of ``fn``, and its last result."""
    times = []
    out = None
    for _ in range(repeat):
        t0 = time.process_time()
        out = fn()
        times.append(time.process_time() - t0)
    return statistics.median(times), out


def _cpu_pair(fa, fb, repeat):
    """Median CPU times [s] of ``repeat`` calls of ``fa`` and of ``fb``, alternated (the
    host's drift falls on both alike), and their last results: ``(ta, ra, tb, rb)``."""
    ta, tb = [], []
    ra = rb = None
    for _ in range(repeat):
        t, ra = _cpu(fa, 1)
        ta.append(t)
        t, rb = _cpu(fb, 1)
        tb.append(t)
    return statistics.median(ta), ra, statistics.median(tb), rb


def _pairs(n, rng):
    peaks = rng.uniform(200, 400, n) * G
    widths = rng.uniform(100e-6, 1000e-6, n)
    pf1 = gswitch.Switch(
        mass=0.067e-3, stiffness=48.0, gap=0.53e-3, contact=gswitch.KelvinVoigt(1e5, 0.01)
    )
    e = Electrode(mass=0.1 * 0.067e-3, stiffness=100 * 48.0)
    pulse = gswitch.HalfSine(peaks, widths)
    rigid, _ = prepare(pf1, pulse, 2e-3)
    compliant, _ = extended.prepare(pf1.replace(electrode=e), pulse, 2e-3)

    film = SqueezeFilm.rectangle(100e-6, 100e-6, thickness=6e-6)
    # the same plate perforated: 5 um holes on a 20 um pitch through 2 um
    perforated = SqueezeFilm.perforated(100e-6, 100e-6, 5e-6, 20e-6, 2e-6, thickness=6e-6)
    pulse2 = gswitch.HalfSine(rng.uniform(500, 1500, n) * G, rng.uniform(0.2e-3, 1e-3, n))
    out = [("compliant electrode", "rigid electrode", rigid, compliant)]
    hc = gswitch.HuntCrossley(1e9, exponent=1.5, restitution=0.7)
    kv = gswitch.KelvinVoigt(1e3, 1e-6)
    for name, law, f in (
        ("squeeze film, HC", hc, film),
        ("squeeze film, KV", kv, film),
        ("perforated film, HC", hc, perforated),
        ("perforated film, KV", kv, perforated),
    ):
        mems = gswitch.Switch(mass=1e-9, stiffness=1.0, gap=5e-6, contact=law)
        const, _ = prepare(mems.replace(damping=f.coefficient(6e-6)), pulse2)
        squeeze, _ = extended.prepare(mems.replace(squeeze_film=f), pulse2)
        out.append((name, "constant damping", const, squeeze))
    for _, _, a, b in out:
        a.rtol = b.base.rtol = 1e-10
    return out


def _subset(inp, idx):
    """The cases ``idx`` of an extended batch (its rigid base: :func:`_rigid_subset`)."""
    base = _rigid_subset(inp.base, idx)

    def sub(d):
        if d is None:
            return None
        return {k: (v[idx] if isinstance(v, np.ndarray) else v) for k, v in d.items()}

    return extended.ExtendedInput(
        base=base,
        electrode=sub(inp.electrode),
        squeeze=sub(inp.squeeze),
        bias=sub(inp.bias),
        latch=sub(inp.latch),
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--subset", type=int, default=10)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument(
        "--only", default="", help="run only the rows whose name contains this (e.g. electrode)"
    )
    ap.add_argument(
        "--by-contacts",
        action="store_true",
        help="also time the compliant-electrode cases in groups by their contact count",
    )
    a = ap.parse_args()
    rng = np.random.default_rng(2026)
    pairs = [p for p in _pairs(a.n, rng) if a.only in p[0]]
    groups = None
    for _, _, base_inp, ext_inp in pairs:  # compile outside the timing
        jit.run(prepare_small(base_inp))
        jit_extended.run(_subset(ext_inp, np.arange(2)))
    print(f"threads {os.environ['GSWITCH_THREADS']}, {a.n} cases, median of {a.repeat}")
    print(
        f"| {'case':<20} | {'per case':>10} | {'baseline':<17} | {'per case':>10} | "
        f"{'ratio':>6} | {'steps/case':>10} | {'contacts/case':>13} | {'reference/case':>14} | "
        f"{'fast speed-up':>13} |"
    )
    print("|" + "|".join("-" * w for w in (22, 12, 19, 12, 8, 12, 15, 16, 15)) + "|")
    for name, bname, base_inp, ext_inp in pairs:
        tb, bres, te, res = _cpu_pair(
            lambda b=base_inp: jit.run(b), lambda e=ext_inp: jit_extended.run(e), a.repeat
        )
        idx = rng.choice(a.n, a.subset, replace=False)
        sub = _subset(ext_inp, idx)
        tr, ref = _cpu(lambda s=sub: extended.run(s), 1)
        fast_sub = jit_extended.run(sub)
        worst = np.nanmax(np.abs(fast_sub["closure_time"] - ref["closure_time"]), initial=0.0)
        steps = float(np.mean(res["steps"]))
        # the contacts a case of each engine: the physics sets them (a light electrode chatters)
        contacts = f"{np.mean(res['n_contacts']):.2f} / {np.mean(bres['n_contacts']):.2f}"
        print(
            f"| {name:<20} | {te / a.n * 1e6:>7.1f} us | {bname:<17} | {tb / a.n * 1e6:>7.1f} us"
            f" | {te / tb:>6.1f} | {steps:>10.0f} | {contacts:>13}"
            f" | {tr / a.subset * 1e3:>11.0f} ms"
            f" | {tr / a.subset / (te / a.n):>12.0f}x |  (closure vs reference: {worst:.1e} s)"
        )
        if a.by_contacts and name == "compliant electrode":
            groups = (base_inp, ext_inp, res["n_contacts"], bres["n_contacts"])
    if groups is not None:  # set only with --by-contacts
        _by_contacts(*groups, a.repeat)


def _by_contacts(rigid, compliant, nc_e, nc_r, repeat, least=100):
    """The compliant-electrode cases in groups by their contact count (at least ``least``
    cases), each group timed on both engines in this process (alternated, medians of
    ``repeat``): what a case costs against the contacts its physics makes. A call's fixed cost
    (~0.17 ms compliant, ~0.05 ms rigid, measured on 1-10 cases) is spread over at least
    ``least`` cases."""
    print()
    print("compliant-electrode cases by their contact count (the same cases on each engine)")
    print(
        f"| {'contacts':>8} | {'cases':>5} | {'compliant':>10} | {'rigid':>10} | "
        f"{'rigid contacts':>14} | {'ratio':>6} |"
    )
    print("|" + "|".join("-" * w for w in (10, 7, 12, 12, 16, 8)) + "|")
    for c in np.unique(nc_e):
        idx = np.flatnonzero(nc_e == c)
        if idx.size < least:
            continue
        sub_e = _subset(compliant, idx)
        sub_r = _rigid_subset(rigid, idx)
        te, _, tr, _ = _cpu_pair(
            lambda s=sub_e: jit_extended.run(s), lambda s=sub_r: jit.run(s), repeat
        )
        pe = te / idx.size
        pr = tr / idx.size
        print(
            f"| {c:>8d} | {idx.size:>5d} | {pe * 1e6:>7.2f} us | {pr * 1e6:>7.2f} us | "
            f"{np.mean(nc_r[idx]):>14.2f} | {pe / pr:>6.2f} |"
        )


def prepare_small(inp):
    """The first two cases of a rigid batch (compiles the kernel outside the timing)."""
    return _rigid_subset(inp, np.arange(2))


def _rigid_subset(inp, idx):
    """The cases ``idx`` of a rigid batch."""
    import dataclasses

    return dataclasses.replace(
        inp,
        **{
            k: getattr(inp, k)[idx]
            for k in ("mass", "stiffness", "damping", "gap", "preload", "gain", "back_stop")
        },
        forcing=inp.forcing.take(idx),
        horizon=inp.horizon[idx],
        contact={k: np.broadcast_to(v, inp.mass.shape)[idx] for k, v in inp.contact.items()},
    )


if __name__ == "__main__":
    main()
