"""Shared test configuration: a reproducible hypothesis profile, the kernels built once.

The ``gswitch`` profile is derandomized (the same examples on every run and machine) and keeps
no example database, so a CI run is a pure function of the code. Pick another registered
profile with ``HYPOTHESIS_PROFILE``, e.g. ``HYPOTHESIS_PROFILE=explore`` for a longer random
search (with shrinking) while developing. Under xdist, the controller builds the compiled
kernels once before the workers start (``kernel_warmup.py``).
"""

import os
import shutil
import tempfile
from pathlib import Path

from hypothesis import Phase, settings

from kernel_warmup import warm

# no shrinking in the default profile: a failing batch of simulations can take minutes to
# shrink; the failing example is still printed in full ("explore" shrinks)
settings.register_profile(
    "gswitch",
    max_examples=40,
    deadline=None,
    derandomize=True,
    database=None,
    print_blob=True,
    phases=(Phase.explicit, Phase.reuse, Phase.generate),
)
settings.register_profile("explore", max_examples=1000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "gswitch"))


def pytest_configure(config):
    # xdist's controller, before its workers start: build the compiled kernels once, in
    # parallel, into numba's cache (each worker would build both itself; kernel_warmup.py). A
    # run in one process (-n 0) builds what it uses, as it goes.
    if hasattr(config, "workerinput") or not getattr(config.option, "numprocesses", None):
        return
    d = Path(tempfile.mkdtemp(prefix="gswitch-warmup-"))
    config.add_cleanup(lambda: shutil.rmtree(d, ignore_errors=True))
    warm(d)
