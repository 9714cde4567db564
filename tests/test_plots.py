"""Tests of gswitch.plots: the right lines, labels and values on the axes (display units)."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")  # headless: set before matplotlib is imported

from types import SimpleNamespace  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402

from gswitch import plots  # noqa: E402
from gswitch.errors import InputError  # noqa: E402

G = 9.80665  # standard gravity [m/s^2]
GAP = 0.53e-3  # [m], the PF-1 gap
PEAKS = np.arange(200, 401, 50) * G  # [m/s^2]
WIDTHS = np.arange(100, 1001, 100) * 1e-6  # [s]
DM_RATE = 2e-4  # synthetic dm per (peak x width) [m / (m/s^2 s)]: closes from ~700 us at 400 g


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _response(k=None, n=201, gap=GAP):
    """A synthetic Response-like object: displacement (n,) or (k, n) [m]."""
    t = np.linspace(0.0, 2e-3, n)
    base = 0.6e-3 * np.sin(np.pi * t / 2e-3)
    u = base if k is None else np.outer(np.linspace(0.5, 1.0, k), base)
    return SimpleNamespace(t=t, displacement=u, gap=gap)


def _dashed(ax):
    return [ln for ln in ax.lines if ln.get_linestyle() == "--"]


class _HalfSine:
    """A minimal pulse: peak [m/s^2], width [s], callable a(t)."""

    def __init__(self, peak, width):
        self.peak, self.width, self.end = peak, width, width

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        inside = (t >= 0) & (t <= self.width)
        return np.where(inside, self.peak * np.sin(np.pi * t / self.width), 0.0)


def _sweep():
    """Synthetic sweep Dataset over (peak, width): dm linear in width and peak."""
    dm = DM_RATE * PEAKS[:, None] * WIDTHS[None, :]  # [m]
    tr = np.broadcast_to(0.8 * WIDTHS + 300e-6, dm.shape)  # [s]
    closed = dm >= GAP
    return xr.Dataset(
        {
            "max_displacement": (("peak", "width"), dm),
            "time_of_max": (("peak", "width"), tr),
            "closed": (("peak", "width"), closed),
        },
        coords={"peak": PEAKS, "width": WIDTHS},
    )


def test_plot_history_single_line_and_gap_line_at_gap():
    r = _response()
    ax = plots.plot_history(r, label="300 g, 500 μs")
    assert len(ax.lines) == 2  # displacement + gap
    line, gap = ax.lines
    np.testing.assert_allclose(line.get_xdata(), r.t * 1e6)  # [us]
    np.testing.assert_allclose(line.get_ydata(), r.displacement * 1e3)  # [mm]
    assert gap.get_linestyle() == "--"
    np.testing.assert_allclose(gap.get_ydata(), [0.53, 0.53], rtol=1e-12)  # gap in mm
    assert ax.get_xlabel() == "Time [μs]" and ax.get_ylabel() == "Displacement [mm]"
    assert "300 g, 500 μs" in [t.get_text() for t in ax.get_legend().get_texts()]


def test_plot_history_k_rows_give_k_lines_with_labels():
    r = _response(k=3)
    ax = plots.plot_history(r, label=["a", "b", "c"], gap=False)
    assert len(ax.lines) == 3 and not _dashed(ax)
    assert [ln.get_label() for ln in ax.lines] == ["a", "b", "c"]
    np.testing.assert_allclose(ax.lines[2].get_ydata(), r.displacement[2] * 1e3)


def test_plot_history_reuses_given_axes():
    _, ax = plt.subplots()
    out = plots.plot_history(_response(), ax=ax)
    assert out is ax and len(ax.lines) == 2


def test_plot_history_rejects_unrecorded_response():
    r = SimpleNamespace(t=None, displacement=None, gap=GAP)
    with pytest.raises(InputError, match="displacement"):
        plots.plot_history(r)


def test_plot_histories_one_line_per_response_and_one_gap_line():
    family = [_response() for _ in range(4)]
    ax = plots.plot_histories(family, labels=[f"{w} μs" for w in (100, 200, 300, 400)])
    solid = [ln for ln in ax.lines if ln.get_linestyle() == "-"]
    assert len(solid) == 4
    assert len(_dashed(ax)) == 1  # same gap for all: drawn once
    np.testing.assert_allclose(_dashed(ax)[0].get_ydata(), [0.53, 0.53], rtol=1e-12)


def test_plot_histories_dataset_one_line_per_width_labelled_in_us():
    t = np.linspace(0, 2e-3, 101)
    u = WIDTHS[:, None] * 0.5 * np.sin(np.pi * t / 2e-3)[None, :]
    ds = xr.Dataset(
        {"displacement": (("width", "time"), u)},
        coords={"width": WIDTHS, "time": t},
        attrs={"gap": GAP},
    )
    ax = plots.plot_histories(ds)
    lines = [ln for ln in ax.lines if ln.get_linestyle() == "-"]
    assert len(lines) == 10
    assert lines[0].get_label() == "100 μs" and lines[-1].get_label() == "1000 μs"
    np.testing.assert_allclose(lines[4].get_ydata(), u[4] * 1e3)
    np.testing.assert_allclose(_dashed(ax)[0].get_ydata(), [0.53, 0.53], rtol=1e-12)


def test_plot_histories_rejects_extra_dims():
    da = xr.DataArray(np.zeros((2, 3, 5)), dims=("peak", "width", "time"))
    with pytest.raises(InputError, match="dim"):
        plots.plot_histories(da, gap=GAP)


def test_plot_pulses_peaks_in_g_and_time_in_us():
    pulses = [_HalfSine(300 * G, 500e-6), _HalfSine(200 * G, 1000e-6)]
    ax = plots.plot_pulses(pulses)
    assert len(ax.lines) == 2
    # 501 samples over 1.05 ms put a sample within 1.05 us of the crest: sin error < 1e-5.
    assert max(ax.lines[0].get_ydata()) == pytest.approx(300.0, rel=1e-5)
    assert max(ax.lines[1].get_xdata()) == pytest.approx(1050.0)  # 1.05 x latest end [us]
    assert ax.lines[0].get_label() == "300 g, 500 μs"
    assert ax.get_ylabel() == "Acceleration [g]"


def test_plot_pulses_with_gswitch_half_sine():
    from gswitch.pulses import HalfSine

    ax = plots.plot_pulses(HalfSine(400 * G, 300e-6))
    assert len(ax.lines) == 1
    assert max(ax.lines[0].get_ydata()) == pytest.approx(400.0, rel=1e-4)  # sampled crest


def test_plot_peak_vs_width_twin_axes_one_line_per_peak():
    ds = _sweep()
    h = plots.plot_peak_vs_width(ds)
    assert len(h.displacement_lines) == 5 and len(h.time_lines) == 5
    assert len(h.ax.lines) == 5 and len(h.ax_time.lines) == 5
    assert h.ax_time.get_shared_x_axes().joined(h.ax, h.ax_time)
    np.testing.assert_allclose(h.displacement_lines[2].get_xdata(), WIDTHS * 1e6)
    np.testing.assert_allclose(
        h.displacement_lines[2].get_ydata(), ds.max_displacement[2].values * 1e3
    )
    np.testing.assert_allclose(h.time_lines[0].get_ydata(), ds.time_of_max[0].values * 1e6)
    assert h.displacement_lines[0].get_label() == "dm, 200 g"
    # same colour for one peak on both axes
    assert h.displacement_lines[3].get_color() == h.time_lines[3].get_color()


def test_plot_peak_vs_width_transposed_input_gives_same_lines():
    ds = _sweep()
    h = plots.plot_peak_vs_width(ds.transpose("width", "peak"))
    np.testing.assert_allclose(
        h.displacement_lines[4].get_ydata(), ds.max_displacement[4].values * 1e3
    )


def test_plot_peak_vs_width_rejects_extra_dim():
    ds = _sweep().expand_dims(stiffness=[48.0, 68.0])
    with pytest.raises(InputError, match="dims"):
        plots.plot_peak_vs_width(ds)


def test_plot_phase_map_binary_values_and_critical_line():
    ds = _sweep()
    critical = xr.DataArray(
        GAP / (DM_RATE * WIDTHS), dims=("width",), coords={"width": WIDTHS}
    )  # [m/s^2]: the synthetic dm reaches the gap here
    h = plots.plot_phase_map(ds, critical=critical)
    z = np.asarray(h.mesh.get_array()).reshape(5, 10)
    np.testing.assert_array_equal(z, ds.closed.values.astype(float))
    assert 0 < z.sum() < z.size  # both states present in the synthetic map
    np.testing.assert_allclose(h.overlay.get_xdata(), WIDTHS * 1e6)
    np.testing.assert_allclose(h.overlay.get_ydata(), critical.values / G)
    assert h.overlay.get_color() == "k"
    x0, x1 = h.ax.get_xlim()
    assert (x0, x1) == pytest.approx((50.0, 1050.0))  # cell edges half a step beyond the grid
    assert h.ax.get_ylim() == pytest.approx((175.0, 425.0))  # the curve does not widen the map
    labels = [t.get_text() for t in h.ax.get_legend().get_texts()]
    assert labels == ["closed", "open", "critical"]


def test_plot_phase_map_accepts_width_peak_order_and_masks_unknown():
    da = _sweep().closed.astype(float).transpose("width", "peak").copy()
    da[0, 0] = np.nan  # unknown cell (e.g. status != 0)
    h = plots.plot_phase_map(da)
    z = h.mesh.get_array()
    assert np.ma.is_masked(z) and z.reshape(5, 10).mask[0, 0]
    assert h.overlay is None


def test_plot_critical_curves_one_labelled_line_per_design():
    curves = {
        f"K = {k} N/m": xr.DataArray(
            (k / 48) * 250 * G * (1 + 1e-4 / WIDTHS), dims=("width",), coords={"width": WIDTHS}
        )
        for k in (48, 68, 88)
    }
    ax = plots.plot_critical_curves(curves)
    assert [ln.get_label() for ln in ax.lines] == list(curves)
    np.testing.assert_allclose(ax.lines[0].get_ydata(), curves["K = 48 N/m"].values / G)
    assert ax.get_ylabel() == "Critical peak [g]"


def test_plot_theory_vs_simulation_lines_and_gap():
    t = np.linspace(0, 2e-3, 201)
    u_th = 0.4e-3 * np.sin(np.pi * t / 2e-3)
    u_sim = 1.05 * u_th
    ax = plots.plot_theory_vs_simulation(t, u_th, u_sim, GAP)
    assert len(ax.lines) == 3
    np.testing.assert_allclose(ax.lines[0].get_ydata(), u_th * 1e3)
    np.testing.assert_allclose(ax.lines[1].get_ydata(), u_sim * 1e3)
    np.testing.assert_allclose(ax.lines[2].get_ydata(), [0.53, 0.53], rtol=1e-12)
    assert ax.lines[0].get_label() == "theory (Eq. 3)"


def test_plot_theory_vs_simulation_rejects_shape_mismatch():
    t = np.linspace(0, 1e-3, 11)
    with pytest.raises(InputError, match="u_sim"):
        plots.plot_theory_vs_simulation(t, np.zeros(11), np.zeros(10), GAP)


def test_plot_feasibility_map_and_design_marker_in_display_units():
    stiffness = np.array([40.0, 60.0, 80.0, 100.0])  # [N/m]
    gap = np.array([0.4e-3, 0.5e-3, 0.6e-3])  # [m]
    ok = xr.DataArray(
        stiffness[None, :] * gap[:, None] > 0.03,
        dims=("gap", "stiffness"),
        coords={"gap": gap, "stiffness": stiffness},
    )
    h = plots.plot_feasibility(ok, design={"stiffness": 80.0, "gap": 0.5e-3})
    np.testing.assert_array_equal(
        np.asarray(h.mesh.get_array()).reshape(3, 4), ok.values.astype(float)
    )
    np.testing.assert_allclose(h.overlay.get_xdata(), [80.0])  # N/m as is
    np.testing.assert_allclose(h.overlay.get_ydata(), [0.5])  # gap in mm
    assert h.ax.get_ylabel() == "Gap [mm]" and h.ax.get_xlabel() == "Stiffness [N/m]"


def test_plot_feasibility_rejects_1d():
    with pytest.raises(InputError, match="2-D"):
        plots.plot_feasibility(xr.DataArray([True, False], dims=("gap",)))


def test_save_writes_png_and_svg(tmp_path):
    ax = plots.plot_history(_response())
    paths = plots.save(ax.figure, tmp_path / "sub" / "fig7a")
    assert [p.name for p in paths] == ["fig7a.png", "fig7a.svg"]
    assert paths[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert paths[0].stat().st_size > 5000  # a drawn figure, not an empty canvas
    assert "<svg" in paths[1].read_text()
    assert plots.save(ax, tmp_path / "again", formats=("pdf",))[0].read_bytes()[:4] == b"%PDF"
