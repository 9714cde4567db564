"""Unitless batch core of gswitch: closed-form phases, event-driven engines, reference path.

``run(inp, method)`` dispatches a batch (:class:`~gswitch.engine.core.EngineInput`):

- ``"fast"`` (default): the compiled per-case kernel (:mod:`.jit`, numba, all cores), or the
  vectorised numpy engine (:mod:`.core`) when numba is missing;
- ``"numpy"``: always the vectorised numpy engine;
- ``"reference"``: scipy ``solve_ivp`` (DOP853) case by case, for validation.
"""

from __future__ import annotations

from . import core
from .core import EngineInput

__all__ = ["run", "EngineInput", "METHODS"]

METHODS = ("fast", "numpy", "jit", "reference")


def run(inp: EngineInput, method: str = "fast") -> dict:
    """Run a batch with the chosen engine (see the module docstring).

    Parameters
    ----------
    inp : EngineInput
        The batch.
    method : {"fast", "numpy", "jit", "reference"}
        Engine choice.

    Returns
    -------
    dict
        The result arrays of :func:`gswitch.engine.core.run`.
    """
    if method == "reference":
        from . import reference

        return reference.run(inp)
    if method in ("fast", "jit"):
        from . import jit

        if jit.supports(inp):
            return jit.run(inp)
        if method == "jit":
            raise ValueError("the compiled kernel needs numba and a contact law gswitch ships")
    return core.run(inp)
