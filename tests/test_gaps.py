"""`sspr gaps`: each pose's gap as the metrics give it, and the pooled gap against the PSNRs of
the poses' available pixels put together, rendered here again."""

import json
import math

import numpy as np
import pytest
from support import run_sspr

from sspr_gl import resources
from sspr_gl.frame import Renderer
from sspr_gl.scene import load_scene
from sspr_gl.tools import gaps, metrics, tune

SIZE = (96, 54)
CAMERAS = 3


def test_gaps_reports_every_pose_and_pools_their_pixels(ctx, tmp_path):
    out = tmp_path / "gaps"
    result = run_sspr("gaps", "default", "--cameras", CAMERAS, "--size", f"{SIZE[0]}x{SIZE[1]}", "--seed", 4,
                      "--set", "rt_scale=2", "--out", out, timeout=300)
    assert result.returncode == 0, result.stderr
    assert sorted(path.name for path in out.iterdir()) == ["report.md", "results.json"]
    [entry] = json.loads((out / "results.json").read_text())["scenes"]
    assert entry["params"]["rt_scale"] == 2 and entry["params"]["noise_intensity"] == 0.0
    assert [pose["pose"] for pose in entry["poses"]] == list(range(CAMERAS))

    # The same poses rendered here: each pose's gap is the metrics', and the pooled gap is the
    # ceiling's PSNR minus the method's over all the poses' available pixels together.
    scene = load_scene("default")
    renderer = Renderer(ctx, scene)
    params = scene.params.replace(rt_scale=2, **metrics.NOTHING_HIDDEN)
    errors = {"method": [], "ceiling": []}
    for pose, camera in zip(entry["poses"], tune.sample_cameras(scene.camera, scene.floor.height, CAMERAS, 4),
                            strict=True):
        assert pose["position"] == list(camera.position)
        frame = renderer.render(SIZE, params, camera, dump=True)
        scores, _, truth = metrics.against_reference(renderer, frame)
        assert pose["metrics"]["gap_db"] == scores["gap_db"]
        ceiling = truth.ceilings[scores["ceiling"]["filter"]]
        for name, image in (("method", frame), ("ceiling", ceiling)):
            errors[name].append(image.final[truth.available][:, :3].astype(np.float64)
                                - truth.reference.final[truth.available][:, :3])
    psnr = {name: -10 * math.log10(float(np.mean(np.concatenate(values) ** 2))) for name, values in errors.items()}
    summary = entry["summary"]
    assert summary["gap"]["pooled"] == pytest.approx(psnr["ceiling"] - psnr["method"])
    pose_gaps = [pose["metrics"]["gap_db"] for pose in entry["poses"]]
    assert summary["gap"]["worst"] == max(pose_gaps) and summary["gap"]["mean"] == pytest.approx(np.mean(pose_gaps))
    assert "## Over the poses" in (out / "report.md").read_text()


def test_pooled_gap_weighs_each_pixel_once():
    # Two poses, 1 and 3 pixels, method RMSE 0.2 and 0.1, ceiling's 0.1 and 0.1: pooled MSEs
    # (0.04 + 3 * 0.01) / 4 and 0.01.
    assert gaps.pooled_gap([(1, 0.2, 0.1), (3, 0.1, 0.1)]) == pytest.approx(10 * math.log10(0.0175 / 0.01))
    assert gaps.pooled_gap([(0, None, None)]) is None  # no pixels
    assert gaps.pooled_gap([(2, 0.1, 0.0)]) is None  # an exact ceiling: no finite gap


def test_gaps_measures_a_scene_named_twice_once(tmp_path):
    out = tmp_path / "gaps"
    result = run_sspr("gaps", "default", resources.scenes_dir() / "default.toml", "--cameras", 1, "--size", "32x24",
                      "--out", out)
    assert result.returncode == 0, result.stderr
    assert [entry["scene"] for entry in json.loads((out / "results.json").read_text())["scenes"]] == ["default"]


@pytest.mark.parametrize("assignment", ["noise_intensity=0.05", "temporal_history=0.9"])
def test_gaps_refuses_a_setting_it_measures_without(tmp_path, assignment):
    result = run_sspr("gaps", "default", "--set", assignment, "--out", tmp_path / "gaps")
    assert result.returncode == 2 and result.stderr.count("\n") == 1 and "measures every pose with" in result.stderr
    assert not (tmp_path / "gaps").exists()


@pytest.mark.parametrize("command", ["gaps", "tune"])
def test_a_pose_no_camera_may_take_ends_the_run_before_it_starts(tmp_path, write_scene, command):
    """Raised over a camera near the world's limit, a pose goes past it (tune samples the same
    views)."""
    far = write_scene("""
        [camera]
        position = [0.0, 9e8, 9e8]
        target = [0.0, 0.0, 0.0]
        near = 1000.0
        far = 1e9
        [light]
        direction = [0.0, -1.0, -0.5]
        """, "far.toml")
    result = run_sspr(command, far, "--cameras", 6, "--size", "32x24", "--out", tmp_path / "gaps")
    assert result.returncode == 2 and result.stderr.count("\n") == 1
    assert "far.toml: a view around its camera" in result.stderr and not (tmp_path / "gaps").exists()


def test_gaps_refuses_the_reference_as_the_method_before_running(tmp_path):
    result = run_sspr("gaps", "default", "--set", "method=planar", "--out", tmp_path / "gaps")
    assert result.returncode == 2 and result.stderr.count("\n") == 1 and "the reference itself" in result.stderr
    assert not (tmp_path / "gaps").exists()
