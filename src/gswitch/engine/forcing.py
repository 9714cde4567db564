"""Piecewise forcing of a batch of cases: the contract between pulses and the engine.

Every pulse shape gswitch knows is, piece by piece, a constant plus a ramp plus one sinusoid:

.. math::

    a(t) = c_0 + c_1 \\tau + s \\sin(\\omega \\tau) + c \\cos(\\omega \\tau),
    \\qquad \\tau = t - t_j, \\quad t_j \\le t < t_{j+1}

(half-sine: ``s = peak``, ``omega = pi/width``; haversine: ``c0 = peak/2``,
``c = -peak/2``, ``omega = 2 pi/width``; ramps and tabulated samples: ``c0, c1``). The
acceleration is zero before the first edge and after the last. Between events the equation of
motion is then linear with this forcing, so the engine advances it in closed form.

This module is part of the unitless core: plain SI floats, no units, no plotting.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Forcing"]


@dataclass(frozen=True)
class Forcing:
    """Piecewise acceleration of ``n`` cases with ``p`` pieces each.

    Parameters
    ----------
    edges : ndarray, shape (n, p + 1)
        Piece boundaries [s], non-decreasing along axis 1. Zero-length pieces pad cases that
        need fewer pieces.
    c0 : ndarray, shape (n, p)
        Constant term of each piece [m/s^2].
    c1 : ndarray, shape (n, p)
        Ramp term [m/s^3], multiplied by the time since the piece start.
    s : ndarray, shape (n, p)
        Sine amplitude [m/s^2].
    c : ndarray, shape (n, p)
        Cosine amplitude [m/s^2].
    w : ndarray, shape (n, p)
        Angular frequency of the sinusoid [rad/s]; 0 where the piece has none.
    """

    edges: np.ndarray
    c0: np.ndarray
    c1: np.ndarray
    s: np.ndarray
    c: np.ndarray
    w: np.ndarray

    def __post_init__(self) -> None:
        n, p1 = np.shape(self.edges)
        for name in ("c0", "c1", "s", "c", "w"):
            arr = getattr(self, name)
            if np.shape(arr) != (n, p1 - 1):
                raise ValueError(
                    f"Forcing.{name} has shape {np.shape(arr)}, expected {(n, p1 - 1)}"
                )

    @property
    def n_cases(self) -> int:
        """Number of cases in the batch."""
        return self.edges.shape[0]

    @property
    def n_pieces(self) -> int:
        """Number of pieces per case (including padding)."""
        return self.edges.shape[1] - 1

    @property
    def start(self) -> np.ndarray:
        """First edge of each case [s]."""
        return self.edges[:, 0]

    @property
    def end(self) -> np.ndarray:
        """Last edge of each case [s]: the acceleration is zero after it."""
        return self.edges[:, -1]

    def take(self, index: np.ndarray) -> Forcing:
        """Forcing of a subset of cases (fancy index or boolean mask on axis 0)."""
        return Forcing(*(getattr(self, f)[index] for f in ("edges", "c0", "c1", "s", "c", "w")))

    def __call__(self, t: np.ndarray) -> np.ndarray:
        """Acceleration [m/s^2] of every case at times ``t`` [s].

        ``t`` broadcasts against ``(n,)`` along axis 0: shape ``(n,)`` gives one time per case,
        shape ``(n, m)`` gives ``m`` times per case.
        """
        t = np.asarray(t, dtype=float)
        squeeze = t.ndim == 1
        tt = t[:, None] if squeeze else t
        tt = np.broadcast_to(tt, (self.n_cases, tt.shape[1]))
        out = np.zeros(tt.shape)
        for j in range(self.n_pieces):
            lo = self.edges[:, j : j + 1]
            hi = self.edges[:, j + 1 : j + 2]
            inside = (tt >= lo) & (tt < hi)
            if not inside.any():
                continue
            tau = tt - lo
            w = self.w[:, j : j + 1]
            val = (
                self.c0[:, j : j + 1]
                + self.c1[:, j : j + 1] * tau
                + self.s[:, j : j + 1] * np.sin(w * tau)
                + self.c[:, j : j + 1] * np.cos(w * tau)
            )
            out = np.where(inside, val, out)
        return out[:, 0] if squeeze else out

    @staticmethod
    def stack(pieces: list[tuple[float, float, float, float, float, float, float]]) -> Forcing:
        """One-case forcing from a list of ``(t_start, t_end, c0, c1, s, c, w)`` pieces."""
        if not pieces:
            raise ValueError("Forcing.stack needs at least one piece")
        arr = np.asarray(pieces, dtype=float)
        edges = np.concatenate([arr[:, 0], arr[-1:, 1]])[None, :]
        return Forcing(edges, *(arr[None, :, k] for k in range(2, 7)))
