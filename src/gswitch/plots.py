"""Figures of gswitch results, in the layout of Cui et al. (2025), Figures 3-10.

Plots never compute physics: they take results (a ``Response``, an ``xarray.Dataset`` from a
sweep, critical curves) and draw them. Data stay SI; only the axes show display units
(time [us], displacement [mm], acceleration [g] with g = 9.80665 m/s^2).

Every function takes ``ax=None`` (a new figure is made when None) and returns the Axes, or a
small dataclass of handles when it draws on more than one Axes or makes a mesh.

References
----------
Cui, S. et al. Theoretical Analysis and Numerical Simulation Research on the Response of Inertial
Switches. Micromachines 2025, 16(4), 459. https://doi.org/10.3390/mi16040459
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.collections import QuadMesh
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure, FigureBase
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .errors import InputError

__all__ = [
    "PeakWidthPlot",
    "MapPlot",
    "plot_pulses",
    "plot_history",
    "plot_histories",
    "plot_peak_vs_width",
    "plot_phase_map",
    "plot_critical_curves",
    "plot_theory_vs_simulation",
    "plot_feasibility",
    "save",
]

_G = 9.80665  # standard gravity [m/s^2], equals gswitch.G; display of accelerations in g
_US = 1e6  # s -> us
_MM = 1e3  # m -> mm

#: Display scale and unit of known coordinate names (SI value * scale = shown value).
_DISPLAY: Mapping[str, tuple[float, str, str]] = {
    "peak": (1 / _G, "g", "Peak"),
    "critical_peak": (1 / _G, "g", "Critical peak"),
    "width": (_US, "μs", "Pulse width"),
    "critical_width": (_US, "μs", "Critical width"),
    "time": (_US, "μs", "Time"),
    "t": (_US, "μs", "Time"),
    "gap": (_MM, "mm", "Gap"),
    "mass": (1e3, "g", "Mass"),
    "stiffness": (1.0, "N/m", "Stiffness"),
    "preload": (1.0, "N", "Preload"),
    "damping_ratio": (1.0, "-", "Damping ratio"),
}

_OPEN_COLOR = "#d9d9d9"
_CLOSED_COLOR = "#d62728"
_FEASIBLE_COLOR = "#2ca02c"


@dataclass(frozen=True)
class PeakWidthPlot:
    """Handles of :func:`plot_peak_vs_width`.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
        Left axis, maximum displacement dm [mm].
    ax_time : matplotlib.axes.Axes
        Right (twin) axis, time of maximum tr [us].
    displacement_lines, time_lines : tuple of Line2D
        One line per peak on each axis.
    """

    ax: Axes
    ax_time: Axes
    displacement_lines: tuple[Line2D, ...]
    time_lines: tuple[Line2D, ...]


@dataclass(frozen=True)
class MapPlot:
    """Handles of :func:`plot_phase_map` and :func:`plot_feasibility`.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
        The map's axes.
    mesh : matplotlib.collections.QuadMesh
        The binary map (1 = closed / feasible, 0 = open / infeasible, masked = unknown).
    overlay : Line2D or None
        The critical curve (phase map) or the chosen-design marker (feasibility), if drawn.
    """

    ax: Axes
    mesh: QuadMesh
    overlay: Line2D | None


# ---------------------------------------------------------------------------------------------
# helpers (display only)
# ---------------------------------------------------------------------------------------------
def _axes(ax: Axes | None) -> Axes:
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    return ax


def _display(name: str, attrs: Mapping[str, Any] | None = None) -> tuple[float, str]:
    """Scale and axis label for a coordinate name."""
    if name in _DISPLAY:
        scale, unit, text = _DISPLAY[name]
        return scale, f"{text} [{unit}]"
    unit = (attrs or {}).get("units", "")
    return 1.0, f"{name} [{unit}]" if unit else name


def _value_label(name: str, value: float) -> str:
    """``"500 μs"`` for width 5e-4, ``"300 g"`` for peak 2942, ``"K = 48 N/m"`` ..."""
    if name in _DISPLAY:
        scale, unit, _ = _DISPLAY[name]
        return f"{value * scale:.4g} {unit}"
    return f"{name} = {value:.4g}"


def _gap_lines(ax: Axes, gap: Any) -> list[Line2D]:
    """Dashed horizontal line(s) at the gap [m], drawn in mm; one per distinct value."""
    values = np.unique(np.asarray(gap, dtype=float).ravel())
    lines = []
    for i, g in enumerate(values):
        label = "gap" if i == 0 else None
        lines.append(ax.axhline(g * _MM, color="k", linestyle="--", linewidth=1.0, label=label))
    return lines


def _check_dims(da: xr.DataArray | xr.Dataset, dims: Sequence[str], what: str) -> None:
    missing = [d for d in dims if d not in da.dims]
    extra = [d for d in da.dims if d not in dims]
    if missing or extra:
        raise InputError(
            f"{what} must have dims {tuple(dims)}; got {tuple(da.dims)} "
            f"(select or reduce the others first, e.g. ds.sel(stiffness=48.0))"
        )


def _edges(centers: np.ndarray) -> np.ndarray:
    """Cell edges for pcolormesh from sorted cell centres (midpoints; half steps at the ends)."""
    c = np.asarray(centers, dtype=float)
    if c.size == 1:
        half = 0.5 * abs(c[0]) if c[0] != 0 else 0.5
        return np.array([c[0] - half, c[0] + half])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def _binary_mesh(ax: Axes, da: xr.DataArray, colors: tuple[str, str]) -> QuadMesh:
    """Draw a 2-D boolean (or 0/1 with NaN = unknown) DataArray; dims (y, x)."""
    ydim, xdim = da.dims
    xs, xlabel = _display(str(xdim), da[xdim].attrs)
    ys, ylabel = _display(str(ydim), da[ydim].attrs)
    x = np.asarray(da[xdim].values, dtype=float) * xs
    y = np.asarray(da[ydim].values, dtype=float) * ys
    z = np.asarray(da.values, dtype=float)
    ix, iy = np.argsort(x), np.argsort(y)
    x, y, z = x[ix], y[iy], z[np.ix_(iy, ix)]
    mesh = ax.pcolormesh(
        _edges(x),
        _edges(y),
        np.ma.masked_invalid(z),
        cmap=ListedColormap(list(colors)),
        vmin=0,
        vmax=1,
        edgecolors="white",
        linewidth=0.5,
    )
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return mesh


def _colors(n: int, cmap: str) -> list:
    colormap = plt.get_cmap(cmap)
    return [colormap(v) for v in (np.linspace(0.0, 0.9, n) if n > 1 else [0.0])]


# ---------------------------------------------------------------------------------------------
# public plots
# ---------------------------------------------------------------------------------------------
def plot_pulses(
    pulses: Any,
    ax: Axes | None = None,
    *,
    labels: Sequence[str] | None = None,
    t_end: float | None = None,
    n_points: int = 501,
) -> Axes:
    """Acceleration pulses, acceleration [g] against time [us] (Cui 2025, Figure 6a).

    Parameters
    ----------
    pulses : pulse or iterable of pulses
        Callables ``pulse(t) -> a`` [m/s^2] with attributes ``end`` [s], ``peak`` [m/s^2] and
        ``width`` [s] (``gswitch.pulses`` objects). Each is sampled on ``[0, t_end]``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when None.
    labels : sequence of str, optional
        One label per pulse; default ``"<peak> g, <width> μs"``.
    t_end : float, optional
        End of the time axis [s]; default 1.05 times the latest ``end``.
    n_points : int
        Samples per pulse.

    Returns
    -------
    matplotlib.axes.Axes
        One line per pulse (per case for a pulse with array parameters).
    """
    items = [pulses] if callable(pulses) else list(pulses)
    if not items:
        raise InputError("pulses must hold at least one pulse; got an empty sequence")
    if labels is not None and len(labels) != len(items):
        raise InputError(f"labels must have one entry per pulse ({len(items)}); got {len(labels)}")
    ax = _axes(ax)
    if t_end is None:
        t_end = 1.05 * max(float(np.max(p.end)) for p in items)
    t = np.linspace(0.0, t_end, n_points)
    for i, pulse in enumerate(items):
        a = np.asarray(pulse(t), dtype=float).reshape(-1, t.size)
        if labels is not None:
            label = labels[i]
        elif np.ndim(pulse.peak) == 0 and np.ndim(pulse.width) == 0:
            label = f"{float(pulse.peak) / _G:.4g} g, {float(pulse.width) * _US:.4g} μs"
        else:
            label = None
        for j, row in enumerate(a):
            ax.plot(t * _US, row / _G, label=label if j == 0 else None)
    ax.set_xlabel("Time [μs]")
    ax.set_ylabel("Acceleration [g]")
    ax.set_xlim(0.0, t_end * _US)
    if any(line.get_label() and not line.get_label().startswith("_") for line in ax.lines):
        ax.legend(fontsize="small")
    return ax


def plot_history(
    response: Any,
    ax: Axes | None = None,
    label: str | Sequence[str] | None = None,
    gap: bool = True,
    *,
    color: Any = None,
    linestyle: str = "-",
) -> Axes:
    """Displacement history, displacement [mm] against time [us] (Cui 2025, Figures 3-9).

    Parameters
    ----------
    response : Response-like
        Has ``t`` (1-D [s]), ``displacement`` [m] of shape ``(n,)`` or ``(k, n)`` (k lines; more
        dims are flattened to k) and ``gap`` [m] (scalar or array).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when None.
    label : str or sequence of str, optional
        Legend label (one per line for k lines).
    gap : bool
        Draw the gap as a dashed black horizontal line.
    color : matplotlib color, optional
        Colour of every line; default the colour cycle.
    linestyle : str
        Line style of the displacement lines.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if response.displacement is None or response.t is None:
        raise InputError("response.displacement must be recorded (got None); simulate with record")
    t = np.asarray(response.t, dtype=float)
    u = np.asarray(response.displacement, dtype=float)
    if u.shape[-1] != t.size:
        raise InputError(
            f"response.displacement must end with len(t) = {t.size} samples; got shape {u.shape}"
        )
    u = u.reshape(-1, t.size)
    if label is None or isinstance(label, str):
        labels = [label] + [None] * (u.shape[0] - 1)
    else:
        labels = list(label)
        if len(labels) != u.shape[0]:
            raise InputError(f"label must have {u.shape[0]} entries; got {len(labels)}")
    ax = _axes(ax)
    for row, lab in zip(u, labels, strict=True):
        ax.plot(t * _US, row * _MM, label=lab, color=color, linestyle=linestyle)
    if gap:
        _gap_lines(ax, response.gap)
    ax.set_xlabel("Time [μs]")
    ax.set_ylabel("Displacement [mm]")
    if any(lab is not None for lab in labels) or gap:
        ax.legend(fontsize="small")
    return ax


def plot_histories(
    family: Any,
    ax: Axes | None = None,
    *,
    labels: Sequence[str] | None = None,
    dim: str | None = None,
    gap: bool | float = True,
    cmap: str = "viridis",
) -> Axes:
    """A family of displacement histories, one line per case (Cui 2025, Figures 7a-e).

    Parameters
    ----------
    family : sequence of Response-like, or xarray.Dataset / DataArray
        Either Response-like objects (``t``, ``displacement``, ``gap``; one line each), or an
        xarray object holding displacement [m] (the Dataset's ``displacement`` variable) over a
        time dim (``"time"`` or ``"t"``, [s]) and one other dim (e.g. ``"width"``), one line per
        value of that dim. The gap is the Dataset's ``gap`` variable or ``attrs["gap"]``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when None.
    labels : sequence of str, optional
        One label per line; default from the family's dim (``"500 μs"``), else none.
    dim : str, optional
        Name of the family dim of an xarray input when it has more than one candidate.
    gap : bool or float
        Draw the gap line (True: from the data; a float: that gap [m]; False: none).
    cmap : str
        Colormap that orders the lines.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    gap_value = None
    if isinstance(family, xr.Dataset | xr.DataArray):
        da = family["displacement"] if isinstance(family, xr.Dataset) else family
        tdim = next((d for d in ("time", "t") if d in da.dims), None)
        if tdim is None:
            raise InputError(f"family must have a 'time' (or 't') dim; got dims {da.dims}")
        others = [d for d in da.dims if d != tdim]
        if dim is None:
            if len(others) != 1:
                raise InputError(
                    f"family must have one dim besides {tdim!r} (or pass dim=); got {others}"
                )
            dim = str(others[0])
        extra = [d for d in others if d != dim]
        if extra:
            raise InputError(f"family must have only dims ({dim!r}, {tdim!r}); got extra {extra}")
        da = da.transpose(dim, tdim)
        t = np.asarray(da[tdim].values, dtype=float)
        rows = np.asarray(da.values, dtype=float)
        values = np.asarray(da[dim].values, dtype=float)
        auto = [_value_label(dim, v) for v in values]
        if isinstance(family, xr.Dataset) and "gap" in family:
            gap_value = family["gap"].values
        elif "gap" in family.attrs:
            gap_value = family.attrs["gap"]
        series = [(t, row) for row in rows]
    else:
        items = list(family)
        if not items:
            raise InputError("family must hold at least one response; got an empty sequence")
        series = []
        for r in items:
            tt = np.asarray(r.t, dtype=float)
            uu = np.asarray(r.displacement, dtype=float).reshape(-1, tt.size)
            series.extend((tt, row) for row in uu)
        auto = [None] * len(series)
        gaps = [np.asarray(r.gap, dtype=float).ravel() for r in items if r.gap is not None]
        gap_value = np.concatenate(gaps) if gaps else None
    if labels is not None and len(labels) != len(series):
        raise InputError(f"labels must have one entry per line ({len(series)}); got {len(labels)}")
    names = list(labels) if labels is not None else auto
    for (t, row), name, colour in zip(series, names, _colors(len(series), cmap), strict=True):
        ax.plot(t * _US, row * _MM, label=name, color=colour)
    if gap is not False:
        value = gap_value if gap is True else gap
        if value is None:
            raise InputError("gap must be given as a float [m]: the family holds no gap")
        _gap_lines(ax, value)
    ax.set_xlabel("Time [μs]")
    ax.set_ylabel("Displacement [mm]")
    ax.legend(fontsize="small", ncols=2)
    return ax


def plot_peak_vs_width(ds: xr.Dataset, ax: Axes | None = None, *, cmap: str = "viridis"):
    """Maximum displacement dm [mm] and its time tr [us] against pulse width, one line per peak.

    Cui 2025, Figures 7f, 8f, 9f: dm on the left axis (solid, circles), tr on a twin right axis
    (dashed, squares), the same colour for one peak.

    Parameters
    ----------
    ds : xarray.Dataset
        Dims ``(peak, width)``, coords ``peak`` [m/s^2] and ``width`` [s], variables
        ``max_displacement`` [m] and ``time_of_max`` [s].
    ax : matplotlib.axes.Axes, optional
        Axes for dm; a new figure when None. The tr axis is ``ax.twinx()``.
    cmap : str
        Colormap that orders the peaks.

    Returns
    -------
    PeakWidthPlot
        ``ax``, ``ax_time`` and the lines.
    """
    for var in ("max_displacement", "time_of_max"):
        if var not in ds:
            raise InputError(f"ds must hold variable {var!r}; got {list(ds.data_vars)}")
    _check_dims(ds[["max_displacement", "time_of_max"]], ("peak", "width"), "ds")
    ds = ds.transpose("peak", "width").sortby("width")
    ax = _axes(ax)
    ax_time = ax.twinx()
    w = np.asarray(ds["width"].values, dtype=float) * _US
    dm_lines, tr_lines = [], []
    peaks = np.asarray(ds["peak"].values, dtype=float)
    for i, colour in zip(range(peaks.size), _colors(peaks.size, cmap), strict=True):
        name = _value_label("peak", peaks[i])
        dm = np.asarray(ds["max_displacement"].values[i], dtype=float) * _MM
        tr = np.asarray(ds["time_of_max"].values[i], dtype=float) * _US
        (l1,) = ax.plot(w, dm, "o-", color=colour, label=f"dm, {name}")
        (l2,) = ax_time.plot(w, tr, "s--", color=colour, label=f"tr, {name}")
        dm_lines.append(l1)
        tr_lines.append(l2)
    ax.set_xlabel("Pulse width [μs]")
    ax.set_ylabel("Max displacement dm [mm]")
    ax_time.set_ylabel("Time of max tr [μs]")
    handles = dm_lines + tr_lines
    ax.legend(handles, [h.get_label() for h in handles], fontsize="x-small", ncols=2)
    return PeakWidthPlot(ax, ax_time, tuple(dm_lines), tuple(tr_lines))


def plot_phase_map(
    ds: xr.Dataset | xr.DataArray,
    ax: Axes | None = None,
    critical: xr.DataArray | None = None,
    *,
    variable: str = "closed",
) -> MapPlot:
    """Binary closed / open map over (width, peak) (Cui 2025, Figure 10a-c).

    Parameters
    ----------
    ds : xarray.Dataset or DataArray
        Dims ``(peak, width)`` (coords [m/s^2] and [s]); the Dataset's ``variable`` (or the
        DataArray) is boolean, or 0/1 with NaN where unknown (masked).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when None.
    critical : xarray.DataArray, optional
        Critical peak [m/s^2] over dim ``width`` [s], drawn as a black line, clipped to the
        map's extent.
    variable : str
        Variable of a Dataset to map.

    Returns
    -------
    MapPlot
        ``ax``, ``mesh`` (width on x in μs, peak on y in g) and ``overlay`` (the critical line).
    """
    da = ds[variable] if isinstance(ds, xr.Dataset) else ds
    _check_dims(da, ("peak", "width"), "phase map")
    ax = _axes(ax)
    mesh = _binary_mesh(ax, da.transpose("peak", "width"), (_OPEN_COLOR, _CLOSED_COLOR))
    overlay = None
    handles: list = [
        Patch(color=_CLOSED_COLOR, label="closed"),
        Patch(color=_OPEN_COLOR, label="open"),
    ]
    if critical is not None:
        limits = ax.get_xlim(), ax.get_ylim()
        overlay = _critical_line(ax, critical, "critical", color="k", linewidth=2.0)
        ax.set_xlim(*limits[0])  # the map's extent; the curve is clipped to it
        ax.set_ylim(*limits[1])
        handles.append(overlay)
    ax.legend(handles=handles, fontsize="small", loc="upper right")
    return MapPlot(ax, mesh, overlay)


def _critical_line(ax: Axes, curve: xr.DataArray, label: str, **style: Any) -> Line2D:
    if curve.dims != ("width",):
        raise InputError(f"critical curve must have the single dim 'width'; got {curve.dims}")
    curve = curve.sortby("width")
    (line,) = ax.plot(
        np.asarray(curve["width"].values, float) * _US,
        np.asarray(curve.values, float) / _G,
        label=label,
        **style,
    )
    return line


def plot_critical_curves(
    curves: Mapping[str, xr.DataArray], ax: Axes | None = None, *, markers: bool = True
) -> Axes:
    """Critical peak [g] against pulse width [us], one line per design (Cui 2025, Figure 10d).

    Parameters
    ----------
    curves : mapping of str to xarray.DataArray
        Label (e.g. ``"K = 48 N/m"``) to critical peak [m/s^2] over dim ``width`` [s]; NaN where
        the design never closes.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when None.
    markers : bool
        Mark the computed points.

    Returns
    -------
    matplotlib.axes.Axes
        One line per curve, labelled by the mapping's keys.
    """
    if not curves:
        raise InputError("curves must hold at least one critical curve; got none")
    ax = _axes(ax)
    for label, curve in curves.items():
        _critical_line(ax, curve, str(label), marker="o" if markers else None)
    ax.set_xlabel("Pulse width [μs]")
    ax.set_ylabel("Critical peak [g]")
    ax.legend(fontsize="small")
    return ax


def plot_theory_vs_simulation(
    t: Any,
    u_theory: Any,
    u_sim: Any,
    gap: float | None,
    ax: Axes | None = None,
    *,
    t_sim: Any = None,
    labels: tuple[str, str] = ("theory (Eq. 3)", "simulation"),
) -> Axes:
    """Theory and simulation displacement histories on one axes (Cui 2025, Figures 3-5).

    Parameters
    ----------
    t : array_like
        Time [s] of ``u_theory`` (and of ``u_sim`` unless ``t_sim`` is given).
    u_theory, u_sim : array_like
        Displacement [m], 1-D.
    gap : float or None
        Gap [m] drawn as a dashed black line; None for no line.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when None.
    t_sim : array_like, optional
        Time [s] of ``u_sim`` when it differs from ``t``.
    labels : (str, str)
        Legend labels of the two lines.

    Returns
    -------
    matplotlib.axes.Axes
        Lines in order: theory (solid), simulation (dashed), gap.
    """
    t = np.asarray(t, dtype=float)
    ts = t if t_sim is None else np.asarray(t_sim, dtype=float)
    u_th, u_s = np.asarray(u_theory, dtype=float), np.asarray(u_sim, dtype=float)
    if u_th.shape != t.shape:
        raise InputError(f"u_theory must have the shape of t {t.shape}; got {u_th.shape}")
    if u_s.shape != ts.shape:
        raise InputError(f"u_sim must have the shape of its time {ts.shape}; got {u_s.shape}")
    ax = _axes(ax)
    ax.plot(t * _US, u_th * _MM, "-", color="C0", label=labels[0])
    ax.plot(ts * _US, u_s * _MM, "--", color="C3", label=labels[1])
    if gap is not None:
        _gap_lines(ax, gap)
    ax.set_xlabel("Time [μs]")
    ax.set_ylabel("Displacement [mm]")
    ax.legend(fontsize="small")
    return ax


def plot_feasibility(
    ds2d: xr.DataArray,
    ax: Axes | None = None,
    *,
    design: Mapping[str, float] | None = None,
) -> MapPlot:
    """2-D feasibility map: where a design meets every all-fire and no-fire requirement.

    Parameters
    ----------
    ds2d : xarray.DataArray
        Boolean (or 0/1, NaN = unknown) over two parameter dims (SI coords; known names such as
        ``stiffness``, ``gap``, ``mass``, ``preload``, ``peak``, ``width`` get display units).
        The first dim is drawn on y, the second on x.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when None.
    design : mapping of str to float, optional
        A chosen design ``{dim: value}`` (SI, both dims) marked with a black star.

    Returns
    -------
    MapPlot
        ``ax``, ``mesh`` and ``overlay`` (the design marker or None).
    """
    if not isinstance(ds2d, xr.DataArray) or ds2d.ndim != 2:
        dims = getattr(ds2d, "dims", None)
        raise InputError(f"ds2d must be a 2-D xarray.DataArray; got dims {dims}")
    ax = _axes(ax)
    mesh = _binary_mesh(ax, ds2d, ("#f2f2f2", _FEASIBLE_COLOR))
    handles: list = [
        Patch(color=_FEASIBLE_COLOR, label="feasible"),
        Patch(color="#f2f2f2", label="infeasible"),
    ]
    overlay = None
    if design is not None:
        ydim, xdim = (str(d) for d in ds2d.dims)
        missing = [d for d in (xdim, ydim) if d not in design]
        if missing:
            raise InputError(f"design must give both dims {(ydim, xdim)}; missing {missing}")
        xs, _ = _display(xdim, ds2d[xdim].attrs)
        ys, _ = _display(ydim, ds2d[ydim].attrs)
        (overlay,) = ax.plot(
            [design[xdim] * xs], [design[ydim] * ys], "k*", markersize=14, label="design"
        )
        handles.append(overlay)
    ax.legend(handles=handles, fontsize="small")
    return MapPlot(ax, mesh, overlay)


def save(
    fig: Figure | Axes,
    path_stem: str | Path,
    formats: Iterable[str] = ("png", "svg"),
    *,
    dpi: int = 150,
) -> list[Path]:
    """Write a figure in several formats: ``<path_stem>.<format>`` for each format.

    Parameters
    ----------
    fig : matplotlib.figure.Figure or Axes
        The figure (or any of its axes).
    path_stem : str or Path
        Path without extension; missing parent folders are created.
    formats : iterable of str
        Extensions understood by matplotlib (``"png"``, ``"svg"``, ``"pdf"``).
    dpi : int
        Resolution of raster formats [dots per inch].

    Returns
    -------
    list of Path
        The files written, in the order of ``formats``.
    """
    figure = fig.figure if isinstance(fig, Axes) else fig
    while isinstance(figure, FigureBase) and not isinstance(figure, Figure):
        figure = figure.figure  # a SubFigure: save its root figure
    if not isinstance(figure, Figure):
        raise InputError(f"fig must be a matplotlib Figure or Axes; got {type(fig).__name__}")
    stem = Path(path_stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        fmt = fmt.lstrip(".").lower()
        path = stem.parent / f"{stem.name}.{fmt}"
        figure.savefig(path, format=fmt, dpi=dpi)
        paths.append(path)
    return paths
