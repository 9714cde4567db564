"""The compiled kernels built once a test session, before the xdist workers start.

Each worker of ``pytest -n 2`` that finds numba's cache empty (a clean clone, or a change to a
kernel's source: :mod:`gswitch.engine.kernelcache`) compiles the rigid and the extended kernel
itself, about two minutes of CPU for each, and the fresh-build check of ``tests/test_jit.py``
compiled the rigid one a third time. :func:`warm` builds each once, the two in parallel, into
the cache the workers then load from. The rigid build runs the fresh-build check's own workload
(:data:`RIGID_REPRO`) and keeps its outputs, so that check compares them with a run that loads
the cache, without a third build.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

#: Environment variable naming the warm-up's directory (set for the workers by :func:`warm`).
ENV = "GSWITCH_TEST_WARMUP"

#: The rigid kernel on 64 random PF-1 half-sines with the two integrated laws; writes the
#: outputs to ``argv[1]`` (npz) and the kernel's numba cache hits and misses to ``argv[1]``
#: + ``.json`` (a miss: this process compiled the kernel; a hit: it loaded the cache).
RIGID_REPRO = """
import json
import sys
import numpy as np
import gswitch
from gswitch.engine import jit
from gswitch.simulate import prepare

rng = np.random.default_rng(5)
peaks = rng.uniform(200, 400, 64) * gswitch.G
widths = rng.uniform(100e-6, 1000e-6, 64)
out = {}
for law in (gswitch.Impact(), gswitch.HuntCrossley(1e9, exponent=1.5, restitution=0.7)):
    sw = gswitch.Switch(mass=0.067e-3, stiffness=48.0, gap=0.53e-3, contact=law)
    r = jit.run(prepare(sw, gswitch.HalfSine(peaks, widths), 2e-3)[0])
    out.update({f"{law.name}_{k}": v for k, v in r.items()})
np.savez(sys.argv[1], **out)
st = jit._batch.stats
with open(sys.argv[1] + ".json", "w") as fh:
    json.dump({"hits": sum(st.cache_hits.values()), "misses": sum(st.cache_misses.values())}, fh)
"""

#: The extended kernel on one PF-1 case with a compliant electrode (it builds the one kernel
#: every extended model runs in).
EXTENDED_WARM = """
import gswitch
from gswitch.electrode import Electrode
from gswitch.engine import extended, jit_extended

sw = gswitch.Switch(mass=0.067e-3, stiffness=48.0, gap=0.53e-3,
                    contact=gswitch.KelvinVoigt(1e5, 0.01),
                    electrode=Electrode(mass=6.7e-6, stiffness=4800.0))
jit_extended.run(extended.prepare(sw, gswitch.HalfSine(300 * gswitch.G, 5e-4), 2e-3)[0])
"""


def run_repro(out: Path, env: dict[str, str] | None = None) -> dict[str, int]:
    """Run :data:`RIGID_REPRO` in a new interpreter; its cache hits and misses."""
    subprocess.run([sys.executable, "-c", RIGID_REPRO, str(out)], env=env, check=True)
    return json.loads(Path(str(out) + ".json").read_text())


def warm(directory: Path) -> None:
    """Build both kernels into numba's cache, in parallel, and keep the rigid run's outputs.

    Sets :data:`ENV` to ``directory`` when both builds succeeded (a failure is left to the
    tests that use the kernel, which then report it themselves).
    """
    env = dict(os.environ, GSWITCH_THREADS="1")
    log = (directory / "warmup.log").open("w")
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", RIGID_REPRO, str(directory / "rigid.npz")],
            env=env,
            stdout=log,
            stderr=log,
        ),
        subprocess.Popen([sys.executable, "-c", EXTENDED_WARM], env=env, stdout=log, stderr=log),
    ]
    ok = all(p.wait() == 0 for p in procs)
    log.close()
    if ok:
        os.environ[ENV] = str(directory)


def fresh_rigid_run() -> Path | None:
    """The warm-up's :data:`RIGID_REPRO` outputs if that process built the kernel, else None."""
    d = os.environ.get(ENV)
    if not d:
        return None
    out = Path(d) / "rigid.npz"
    info = Path(str(out) + ".json")
    if not (out.is_file() and info.is_file()):
        return None
    st = json.loads(info.read_text())
    return out if st["misses"] > 0 and st["hits"] == 0 else None
