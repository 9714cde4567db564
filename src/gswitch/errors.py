"""Errors raised by gswitch for bad input: one clear line naming the field, value and rule."""

from __future__ import annotations

import numpy as np

__all__ = ["InputError", "check_array"]


class InputError(ValueError):
    """Invalid user input. The message names the field, the value and what is allowed."""


def check_array(
    name: str,
    value,
    *,
    unit: str,
    positive: bool = False,
    nonnegative: bool = False,
    allow_inf: bool = False,
) -> np.ndarray | float:
    """Validate a numeric field and return it as a float or a float array.

    Parameters
    ----------
    name : str
        Field name used in the message, e.g. ``"Switch.mass"``.
    value : float or array_like
        The value to check.
    unit : str
        SI unit quoted in the message, e.g. ``"kg"``.
    positive, nonnegative : bool
        Require ``> 0`` or ``>= 0`` for every element.
    allow_inf : bool
        Accept ``+inf``.

    Returns
    -------
    float or ndarray
        The value as a Python float (scalar input) or a float ndarray.

    Raises
    ------
    InputError
        When the value is not numeric, is NaN, infinite (unless allowed) or out of range.
    """
    if isinstance(value, bool | str) or value is None:
        raise InputError(f"{name} must be a number [{unit}]; got {value!r}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number [{unit}]; got {value!r}") from None
    if arr.size == 0:
        raise InputError(f"{name} must not be empty")
    bad = np.isnan(arr) | (np.isinf(arr) & ~(allow_inf & (arr > 0)))
    if bad.any():
        raise InputError(f"{name} must be finite [{unit}]; got {_first(arr, bad)}")
    if positive and (arr <= 0).any():
        raise InputError(f"{name} must be > 0 [{unit}]; got {_first(arr, arr <= 0)}")
    if nonnegative and (arr < 0).any():
        raise InputError(f"{name} must be >= 0 [{unit}]; got {_first(arr, arr < 0)}")
    return float(arr) if arr.ndim == 0 else arr


def _first(arr: np.ndarray, mask: np.ndarray) -> float:
    return float(arr[mask].flat[0])
