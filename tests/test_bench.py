"""`sspr bench --quick` end to end on a tiny size: it writes every file, and the numbers in them
are the ones the results say."""

import io
import json
import math
import warnings

import pytest
from matplotlib.figure import Figure
from PIL import Image
from support import run_sspr

from sspr_gl.passes.compute import GROUP_SIZE
from sspr_gl.tools import motion, report
from sspr_gl.tools.bench import MOTION_CONFIGS, configurations


def test_quick_bench_writes_report_results_and_plots(tmp_path):
    out = tmp_path / "bench"
    result = run_sspr("bench", "--quick", "--sizes", "48x32", "--scenes", "default", "--runs", "1", "--out", out)
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == ["flicker_vs_cost.png", "report.md", "results.json", "scaling.png",
                                                    "speed_vs_error.png"]

    data = json.loads((out / "results.json").read_text())
    assert data["device"]["GL_RENDERER"] and data["clock"]
    labels = [row["label"] for row in data["results"]]
    assert labels == [config["label"] for config in configurations()]
    assert {"sspr rt_scale=1", "sspr rt_scale=2", "sspr rt_scale=4", "planar", "ssr rt_scale=1"} <= set(labels)
    for row in data["results"]:
        assert row["reflection_ms"] >= 0 and row["frame_ms"] >= row["reflection_ms"]
        assert 0 <= row["metrics"]["coverage"] <= 1
    planar = next(row for row in data["results"] if row["method"] == "planar")
    assert planar["metrics"]["rmse_floor"] == 0.0  # the reference measured against itself
    for row in data["results"]:
        m = row["metrics"]
        if m["gap_db"] is not None:
            assert m["gap_db"] == m["ceiling"]["psnr_available"] - m["psnr_available"]
        for part in m["classes"].values():
            if part["gap_db"] is not None:
                assert part["gap_db"] == pytest.approx(part["ceiling_psnr"] - 20 * math.log10(1 / part["rmse"]))
        within, beyond = m["samples"]["within"], m["samples"]["beyond"]
        for share in ("share", "ceiling_share"):
            if within[share] is not None:
                assert within[share] + beyond[share] == pytest.approx(1.0)

    # Motion: every motion setting along every path, its flicker and error, and the frame after the cut.
    assert [(row["label"], row["path"]) for row in data["motion"]] == [
        (setting["label"], path) for setting in MOTION_CONFIGS for path in motion.PATHS]
    assert all(row["flicker"] > 0 and row["rmse_floor"] > 0 for row in data["motion"])  # every path moves
    assert all(row["flicker_antialiased"] > 0 and row["rmse_floor_antialiased"] > 0 for row in data["motion"])
    assert all(("rmse_after_cut" in row) == (row["path"] == "cut") for row in data["motion"])

    # Nothing hidden: every method but the truth, at the first size, with the hiding settings off.
    hidden = data["nothing_hidden"]
    assert [row["label"] for row in hidden] == [label for label in labels if label != "planar"]
    assert all(row["metrics"]["classes"].keys() == {"holes", "edges", "interior"} for row in hidden)
    triangles = sorted({row["triangles"] for row in data["triangle_scaling"]})
    assert triangles[0] < 20_000 and triangles[-1] > 200_000
    assert len(data["resolution_scaling"]) == 9

    # The bandwidth baseline timed beside every SSPR row (and no other), and every row's memory at its RT size.
    sspr_rows = [row for row in data["results"] if row["method"] == "sspr"]
    assert all(row["beside_ms"]["bandwidth_baseline"] > 0 for row in sspr_rows)
    assert not any("beside_ms" in row for row in data["results"] if row["method"] != "sspr")
    for row in sspr_rows:
        layers = 2 if row["settings"].get("encoding") == "exact" else 1
        texels = row["rt_size"][0] * row["rt_size"][1]
        # Two half-float RGBA, two half floats of samples (at RT size: the bench upsamples no history),
        # and Resolve's motion for them: two floats.
        # and Resolve's motion for them: two floats (the history at the RT's size runs over Shown's tiles).
        tiles = math.ceil(row["rt_size"][0] / GROUP_SIZE) * math.ceil(row["rt_size"][1] / GROUP_SIZE)
        history = [texels * 8] * 2 + [texels * 2] * 2 + [texels * 8] if row["settings"].get("temporal_history") else []
        walk_reach = [texels * 4] if layers == 2 else []  # the exact encoding's, for Pick: two half floats
        # The lists Project and Resolve run over: a 16-byte header a part, then one uint a source
        # (twice: one at an edge is listed again), two a texel; a byte a tile for the tiles Project
        # wrote into, and the list of tiles Shown runs over, a uint each.
        lists = [32 + texels * 8, 16 + texels * 8, tiles, 16 + tiles * 4]
        assert ([m["bytes"] for m in row["memory"]["method"]]
                == [texels * 4 * layers, texels * 4, *lists, *walk_reach, *history])
        assert sum(m["bytes"] for m in row["memory"]["frame"]) == 48 * 32 * 8
    [crossover] = data["crossover"]
    assert crossover["size"] == [48, 32] and crossover["triangles"] == [triangles[0], triangles[-1]]
    assert [row["label"] for row in data["cpu_side"]] == ["sspr", "planar", "ssr"]
    assert all(row["gl_objects_made"] == 0 and row["shaders_compiled"] == 0 for row in data["cpu_side"])

    report = (out / "report.md").read_text()
    assert data["device"]["GL_RENDERER"] in report and data["clock"] in report
    assert report.count("| default | 48x32 |") == (len(labels) + len(hidden) + 1 + len(sspr_rows) + 1
                                                   + len(data["cpu_side"]))
    # Every row of the nothing-hidden table has the header's cells.
    table = report.split("## Gap to the ceiling, nothing hidden")[1].split("\n\n")[2].splitlines()
    assert "within gap dB" in table[0] and len(table) == 2 + len(hidden) + 1
    assert all(line.count("|") == table[0].count("|") for line in table)
    for section in ("## Gap to the ceiling, nothing hidden", "## Motion: flicker along camera paths",
                    "## Against the bandwidth baseline", "## GPU memory",
                    "SSPR cheaper than planar", "rt_scale 2 ns/texel", "## CPU side per frame"):
        assert section in report
    for name in ("speed_vs_error.png", "scaling.png", "flicker_vs_cost.png"):
        with Image.open(out / name) as image:
            assert image.size[0] > 400


def test_bench_refuses_an_unknown_scene_before_running(tmp_path):
    result = run_sspr("bench", "--quick", "--scenes", "nosuch", "--out", tmp_path / "bench")
    assert result.returncode == 2 and "unknown scene 'nosuch'" in result.stderr
    assert not (tmp_path / "bench").exists()


@pytest.mark.parametrize("values, scale", [([0.0, 0.0], "linear"), ([0.0, 2.0], "log")])
def test_a_plot_is_log_scaled_only_where_it_has_positive_values(values, scale):
    """A run whose every time is 0 (a 1x1 frame) keeps linear axes: matplotlib warns on a log axis
    of no positive value."""
    figure = Figure()
    axes = figure.subplots()
    axes.scatter(values, values)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        report.style_axes(axes, x_log=True, y_log=True)
        figure.savefig(io.BytesIO(), format="png")
    assert axes.get_xscale() == scale and axes.get_yscale() == scale
