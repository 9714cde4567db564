"""Tests of gswitch.report: a self-contained HTML file with tables, figures and verdicts."""

import base64
import os
import re
import shutil
import subprocess

os.environ.setdefault("MPLBACKEND", "Agg")  # headless: set before matplotlib is imported

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from gswitch.errors import InputError  # noqa: E402
from gswitch.report import Report, compare  # noqa: E402

DATA_URI = re.compile(r"data:[\w/+.-]+;base64,[A-Za-z0-9+/=]+")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _figure():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1, 2], [0, 0.53, 0.2])
    return fig


def _rows():
    return [
        # Table 1, 200 g / 500 us, dm [mm]: within 0.005 mm (half the printed last digit)
        {"quantity": "dm 200 g", "published": 0.18, "computed": 0.183, "unit": "mm",
         "tolerance": 0.005},
        {"quantity": "tr 200 g", "published": 670, "computed": 1100, "unit": "μs",
         "tolerance": 5},
        {"quantity": "critical K=48", "published": 250, "computed": None, "unit": "g",
         "tolerance": 25},
        {"quantity": "closed 300 g 600 μs", "published": True, "computed": True, "unit": ""},
        {"quantity": "dm rel", "published": 0.35, "computed": 0.36, "unit": "mm",
         "tolerance": 0.0, "rel_tolerance": 0.05, "source": "Table 1"},
    ]  # fmt: skip


def _report(tmp_path):
    r = Report("PF-1 reproduction <check>")
    r.add_heading("Parameters")
    r.add_paragraph("Numbers as printed by Cui et al. (2025).\n\nSecond paragraph.")
    r.add_table(
        pd.DataFrame({"quantity": ["gap", "tr"], "value": [0.53, 670.0], "unit": ["mm", "μs"]}),
        caption="Stated parameters",
    )
    r.add_figure(_figure(), caption="Displacement history")
    r.add_comparison(_rows(), caption="Table 1 agreement")
    return r, r.write(tmp_path / "out" / "report.html")


def test_report_writes_html_with_table_values_and_embedded_png(tmp_path):
    _, path = _report(tmp_path)
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>")
    assert "<td>0.53</td>" in text and "<td>670</td>" in text
    assert "Stated parameters" in text and "Table 1 agreement" in text
    assert '<img src="data:image/png;base64,' in text
    png = re.search(r"data:image/png;base64,([A-Za-z0-9+/=]+)", text).group(1)
    assert base64.b64decode(png)[:8] == b"\x89PNG\r\n\x1a\n"  # a real PNG, decodable
    assert "<h1>PF-1 reproduction &lt;check&gt;</h1>" in text  # escaped title
    assert text.count("<p>") == 2  # blank line splits paragraphs


def test_report_has_no_external_resources(tmp_path):
    _, path = _report(tmp_path)
    text = path.read_text(encoding="utf-8")
    outside_data = DATA_URI.sub("", text)  # base64 payloads can spell anything
    assert "http" not in outside_data
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", text)
    assert "<link" not in text and "<script" not in text and "@import" not in text
    assert "<style>" in text  # inline CSS


def test_compare_verdicts_and_differences():
    df = compare(_rows())
    assert list(df.verdict) == ["match", "differs", "n/a", "match", "match"]
    assert df.difference[0] == pytest.approx(0.003, rel=1e-9)  # 0.183 - 0.18
    assert df.difference[1] == pytest.approx(430.0)
    assert df.relative_difference[1] == pytest.approx(430 / 670)
    assert np.isnan(df.difference[2]) and np.isnan(df.difference[3])
    assert df.source[4] == "Table 1"
    # 0.01 mm off, within 5 % of 0.35 (0.0175 mm) but not within 0.005 mm absolute
    tight = compare([{"quantity": "q", "published": 0.35, "computed": 0.36, "tolerance": 0.005}])
    assert tight.verdict[0] == "differs"


def test_compare_non_numeric_mismatch_differs():
    df = compare([{"quantity": "closed", "published": True, "computed": False}])
    assert df.verdict[0] == "differs"


def test_compare_rejects_missing_key_and_negative_tolerance():
    with pytest.raises(InputError, match="computed"):
        compare([{"quantity": "q", "published": 1.0}])
    with pytest.raises(InputError, match="tolerance"):
        compare([{"quantity": "q", "published": 1.0, "computed": 1.0, "tolerance": -1}])


def test_report_comparison_rows_carry_verdict_classes(tmp_path):
    r, path = _report(tmp_path)
    text = path.read_text(encoding="utf-8")
    assert text.count('<tr class="match">') == 3
    assert text.count('<tr class="differs">') == 1
    assert text.count('<tr class="na">') == 1
    assert "3 of 4 compared values match." in text
    assert "+64.18%" in text  # relative difference of tr: 430 / 670


def test_report_figure_from_png_and_svg_files(tmp_path):
    fig = _figure()
    fig.savefig(tmp_path / "f.png")
    fig.savefig(tmp_path / "f.svg")
    r = Report("files")
    r.add_figure(tmp_path / "f.png", caption="png file")
    r.add_figure(str(tmp_path / "f.svg"), caption="svg file")
    text = r.to_html()
    assert '<img src="data:image/png;base64,' in text
    assert '<img src="data:image/svg+xml;base64,' in text
    assert "http" not in DATA_URI.sub("", text)  # SVG namespaces stay inside the payload


def test_report_accepts_axes_and_plot_handles():
    from gswitch import plots

    fig = _figure()
    r = Report("axes")
    r.add_figure(fig.axes[0])
    handle = plots.MapPlot(ax=fig.axes[0], mesh=None, overlay=None)
    r.add_figure(handle)
    assert r.to_html().count("data:image/png;base64,") == 2


def test_report_rejects_bad_input(tmp_path):
    r = Report("bad")
    with pytest.raises(InputError, match="level"):
        r.add_heading("x", level=7)
    with pytest.raises(InputError, match="DataFrame"):
        r.add_table([[1, 2]])
    with pytest.raises(InputError, match="figure file"):
        r.add_figure(tmp_path / "missing.png")
    with pytest.raises(InputError, match="fig_or_path"):
        r.add_figure(42)


def test_report_escapes_text():
    r = Report("t")
    r.add_paragraph("<script>alert(1)</script>")
    assert "<script>" not in r.to_html() and "&lt;script&gt;" in r.to_html()


CHROMIUM = next(
    (shutil.which(n) for n in ("chromium", "chromium-browser") if shutil.which(n)), None
)


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not on the PATH")
def test_report_renders_headless(tmp_path):
    _, path = _report(tmp_path)
    shot = tmp_path / "shot.png"
    subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            f"--screenshot={shot}",
            "--window-size=1200,1600",
            path.resolve().as_uri(),
        ],
        check=True,
        capture_output=True,
        timeout=60,
    )
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert shot.stat().st_size > 20_000  # a rendered page with a figure, not a blank one
