"""Benchmark: what a compliant electrode costs, over the electrode's mass, stiffness and damping.

Run on demand (not collected by pytest)::

    python benchmarks/bench_electrode.py [--n 1000] [--repeat 5]

The PF-1 as published (Cui et al., Micromachines 2025, 16, 459: m = 0.067 g, k = 48 N/m, gap
0.53 mm), Kelvin-Voigt contact K = 1e5 N/m, C = 0.01 N s/m, 2 ms window, ``n`` random half-sines
(200-400 g, 100-1000 us, seeded as ``bench_extended.py``). Each row puts an electrode of mass
``m_e = mass x m``, spring ``k_e = stiffness x k`` and damping ratio ``zeta_e`` in front of it
(:mod:`gswitch.engine.jit_extended`) and times it against the same cases on the rigid electrode
(:mod:`gswitch.engine.jit`), in the same process, per core (``GSWITCH_THREADS=1``), CPU time,
medians of ``repeat`` runs. The first row is ``bench_extended.py``'s electrode.

The columns say what sets the cost: the contacts a case (a light electrode chatters), the
electrode's natural frequency (the closed form's search intervals resolve the fastest mode
while an event of the fast body is searched), and the contact times the electrode buys (the
reason to fit one: the median first-contact and total contact time of the cases that close).
"""

from __future__ import annotations

import os

os.environ.setdefault("GSWITCH_THREADS", "1")  # per core: one kernel thread

import argparse  # noqa: E402

import numpy as np  # noqa: E402
from bench_extended import _cpu  # noqa: E402  (its median CPU time of repeated calls)

import gswitch  # noqa: E402
from gswitch.electrode import Electrode  # noqa: E402
from gswitch.engine import extended, jit, jit_extended  # noqa: E402
from gswitch.simulate import prepare  # noqa: E402

G = gswitch.G

#: (mass ratio, stiffness ratio, damping ratio) of each row's electrode to the PF-1's mass
#: and spring
GRID = (
    (0.1, 100.0, 0.0),
    (0.1, 10.0, 0.0),
    (0.1, 1000.0, 0.0),
    (0.3, 100.0, 0.0),
    (1.0, 100.0, 0.0),
    (0.1, 100.0, 0.05),
    (0.3, 10.0, 0.05),
    (1.0, 10.0, 0.05),
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    rng = np.random.default_rng(2026)
    pulse = gswitch.HalfSine(rng.uniform(200, 400, a.n) * G, rng.uniform(100e-6, 1000e-6, a.n))
    pf1 = gswitch.Switch(
        mass=0.067e-3, stiffness=48.0, gap=0.53e-3, contact=gswitch.KelvinVoigt(1e5, 0.01)
    )
    rigid, _ = prepare(pf1, pulse, 2e-3)
    rigid.rtol = 1e-10
    jit.run(rigid)  # compile outside the timing
    tb, bres = _cpu(lambda: jit.run(rigid), a.repeat)
    print(f"threads {os.environ['GSWITCH_THREADS']}, {a.n} cases, median of {a.repeat}")
    print(
        f"rigid electrode: {tb / a.n * 1e6:.2f} us a case, "
        f"{np.mean(bres['n_contacts']):.2f} contacts a case"
    )
    print(
        "| m_e / m | k_e / k | zeta_e | f_e [kHz] | per case | ratio to rigid | "
        "contacts/case | first contact | total contact |"
    )
    print("|" + "|".join("-" * w for w in (9, 9, 8, 11, 10, 16, 15, 15, 15)) + "|")
    for mr, kr, z in GRID:
        e = Electrode(mass=mr * 0.067e-3, stiffness=kr * 48.0, damping_ratio=z)
        comp, _ = extended.prepare(pf1.replace(electrode=e), pulse, 2e-3)
        comp.base.rtol = 1e-10
        jit_extended.run(comp)
        te, res = _cpu(lambda c=comp: jit_extended.run(c), a.repeat)
        hit = res["n_contacts"] > 0
        first = np.median(res["first_contact_duration"][hit]) if hit.any() else np.nan
        total = np.median(res["contact_duration"][hit]) if hit.any() else np.nan
        fe = float(e.natural_frequency) / (2e3 * np.pi)
        print(
            f"| {mr:>7g} | {kr:>7g} | {z:>6g} | {fe:>9.1f} | {te / a.n * 1e6:>5.1f} us"
            f" | {te / tb:>14.2f} | {np.mean(res['n_contacts']):>13.2f}"
            f" | {first * 1e6:>10.1f} us | {total * 1e6:>10.1f} us |"
        )


if __name__ == "__main__":
    main()
