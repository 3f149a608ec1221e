"""`sspr tune` on a tiny size and few trials: from deliberately bad parameters it ends better than
it started (its search alone several times better) and at least as good as the defaults; the
same seed gives the same result, its preset renders through `sspr render` to the error it
reported and loads in the viewer; the budget, Ctrl-C, the cameras and bad input."""

import json
import os
import signal
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from support import run_in_process, run_sspr

from sspr_gl.errors import Interrupted, UserError
from sspr_gl.frame import Renderer
from sspr_gl.params import SPECS, Params
from sspr_gl.scene import load_scene
from sspr_gl.tools import metrics, tune
from sspr_gl.tools.report import Interruption
from sspr_gl.viewer.state import ViewerState

SIZE = (160, 90)
# Fades off and the strongest LR stretch from the screen centre out: the stretch smears the
# reflection sideways over the whole floor, and the top edge cuts it hard.
BAD_START = {"fade_vertical": 0.0, "fade_horizontal": 0.0, "lr_stretch_intensity": 8.0, "lr_stretch_threshold": 0.0}
SSPR_ONLY = "rt_scale,fade_vertical,fade_horizontal,lr_stretch_threshold,lr_stretch_intensity"


def tune_cli(out, *extra):
    sets = [arg for name, value in BAD_START.items() for arg in ("--set", f"{name}={value}")]
    return run_sspr("tune", "--size", "160x90", "--cameras", "3", "--trials", "12", "--seed", "1",
                    "--params", SSPR_ONLY, *sets, "--out", out, *extra)


def test_tuning_from_bad_parameters_beats_start_and_defaults_reproducibly_and_its_preset_renders_its_error(tmp_path):
    first, second = tmp_path / "first", tmp_path / "second"
    for out in (first, second):
        result = tune_cli(out)
        assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in first.iterdir()) == ["best.toml", "report.md", "trials.json", "tuning.png"]

    data = json.loads((first / "trials.json").read_text())
    settings = data["settings"]
    assert settings["start"]["params"]["lr_stretch_intensity"] == 8.0
    assert settings["default"]["params"]["lr_stretch_intensity"] == SPECS["lr_stretch_intensity"].default
    assert settings["best"]["error"] <= settings["default"]["error"] < settings["start"]["error"]
    # The trials after the two it starts from (the start and the defaults) are the search's own:
    # from the bad start it finds settings several times better. (Not necessarily as good as the
    # defaults, which came from a long tuning at a larger size.)
    assert min(t["error"] for t in data["trials"][2:]) <= settings["start"]["error"] / 3
    assert settings["best"]["error"] == min(t["error"] for t in data["trials"])
    assert len(data["trials"]) == 12 and len(data["cameras"]) == 3

    again = json.loads((second / "trials.json").read_text())
    assert [(t["params"], t["errors"]) for t in again["trials"]] == [(t["params"], t["errors"]) for t in data["trials"]]
    assert (second / "best.toml").read_text() == (first / "best.toml").read_text()

    # Only SSPR parameters were searched, so `sspr render --reference`'s reference (which shares
    # every parameter with the frame) is the tuner's truth, and the preset's camera is camera 0.
    rendered = tmp_path / "rendered"
    result = run_sspr("render", "--preset", first / "best.toml", "--size", "160x90", "--reference", "--out", rendered)
    assert result.returncode == 0, result.stderr
    record = json.loads((rendered / "render.json").read_text())
    assert record["params"] == settings["best"]["params"]
    assert record["camera"]["position"] == data["cameras"][0]["position"]
    assert record["metrics"]["rmse_floor"] == settings["best"]["cameras"][0]["rmse_floor"]
    assert record["metrics"]["rmse_floor"] == data["trials"][data["best_trial"]]["errors"][0]

    viewer = ViewerState.of(load_scene("default"))  # the viewer loads it as one of its own presets
    viewer.load_preset(first / "best.toml")
    assert json.loads(json.dumps(viewer.params.to_json())) == settings["best"]["params"]
    assert list(viewer.camera.position) == data["cameras"][0]["position"]

    report = (first / "report.md").read_text()
    for index in range(3):
        for setting in ("best", "start", "default"):
            assert f"| {index} | " in report and f" | {setting} | " in report
    assert f"{settings['best']['error']:.5f}" in report
    with Image.open(first / "tuning.png") as plot:
        assert plot.size[0] >= 600


def searched(params, search):
    return {spec.name: getattr(params, spec.name) for spec in search}


def objective_for(ctx, scene, start, cameras, search):
    values = searched(start, search)
    return tune.Objective(ctx, SIZE, [tune.TunedScene(scene, start, cameras)], values, values, search)


def test_the_truth_is_the_floor_mirror_with_the_starting_look_so_hiding_the_reflection_does_not_win(ctx):
    scene = load_scene("default")
    renderer = Renderer(ctx, scene)
    cameras = tune.sample_cameras(scene.camera, scene.floor.height, 2, seed=0)
    search = tune.search_specs(None)
    objective = objective_for(ctx, scene, scene.params, cameras, search)
    default = np.mean(objective.errors(searched(scene.params, search)))
    for hidden in ({"sspr_intensity": 0.0}, {"follow_offset": -8.0}):
        params = scene.params.replace(**hidden)
        # Against a reference that shares these parameters the floors agree exactly ...
        same_look, _, _ = metrics.against_reference(renderer, renderer.render(SIZE, params, cameras[0], dump=True))
        assert same_look["rmse_floor"] == 0.0
        # ... against the truth the bare floor is far worse than the default reflection.
        assert np.mean(objective.errors(searched(params, search))) > 1.2 * default
    # The truth is the mirror in the floor, wherever the starting parameters put the plane.
    raised = objective_for(ctx, scene, scene.params.replace(follow_offset=1.5), cameras, search)
    assert raised.errors(searched(scene.params, search)) == objective.errors(searched(scene.params, search))


def test_over_several_scenes_one_value_is_searched_for_all_from_the_code_defaults(ctx):
    scenes = [load_scene("default"), load_scene("hall")]
    search = tune.search_specs(["rt_scale", "noise_intensity"])
    start, default = tune.start_and_default(scenes, ["noise_intensity=0.01"], search, Path.cwd())
    assert default == {"rt_scale": Params().rt_scale, "noise_intensity": Params().noise_intensity}
    assert start == {**default, "noise_intensity": 0.01}
    tuned = [tune.TunedScene(scene, scene.params, tune.sample_cameras(scene.camera, scene.floor.height, 2, seed=0))
             for scene in scenes]
    data = tune.run(ctx, tuned, start, default, small_plan(trials=4, search=search), "sspr tune", Interruption())
    assert data["scenes"] == ["default", "hall"]
    assert [camera["scene"] for camera in data["cameras"]] == ["default"] * 2 + ["hall"] * 2
    # One trial's error is the mean over every camera of every scene, each with the trial's values.
    trial = data["trials"][2]
    assert len(trial["errors"]) == 4 and trial["error"] == pytest.approx(np.mean(trial["errors"]))
    hall = Renderer(ctx, scenes[1])
    camera = tuned[1].cameras[1]
    params = scenes[1].params.replace(**trial["params"])
    truth = metrics.Truth.of(hall, SIZE, scenes[1].params.replace(method="planar"), camera)
    error, _ = metrics.rmse_psnr(hall.render(SIZE, params, camera).final, truth.reference.final, truth.floor)
    assert trial["errors"][3] == error


def fixed_costs(monkeypatch, ms_by_rt_scale, scene_pass_ms):
    """A cost table in place of the measured one, so that the budget's outcome is exact."""
    def measure(self, progress, interruption):
        self.costs = {(rt_scale,): [ms] * len(self.views) for rt_scale, ms in ms_by_rt_scale.items()}
        self.scene_pass_ms = scene_pass_ms
    monkeypatch.setattr(tune.Objective, "measure_costs", measure)


def small_plan(**changes):
    plan = {"size": SIZE, "trials": 10, "seed": 3, "search": tune.search_specs(SSPR_ONLY.split(","))}
    return tune.Plan(**{**plan, **changes})


def run(ctx, scene, start, cameras, plan, interruption=None):
    """tune.run on one scene as the CLI calls it (where no Ctrl-C comes, unless given one)."""
    default = searched(scene.params, plan.search)
    return tune.run(ctx, [tune.TunedScene(scene, start, cameras)], searched(start, plan.search), default, plan,
                    "sspr tune", interruption or Interruption())


def test_a_relative_budget_makes_slower_settings_infeasible(ctx, monkeypatch):
    fixed_costs(monkeypatch, {1: 4.0, 2: 2.0, 4: 1.0, 8: 0.5}, scene_pass_ms=2.0)
    scene = load_scene("default")
    cameras = tune.sample_cameras(scene.camera, scene.floor.height, 2, seed=0)
    data = run(ctx, scene, scene.params.replace(**BAD_START), cameras, small_plan(budget_fraction=0.75))
    assert data["budget_ms"] == 1.5
    assert data["settings"]["best"]["params"]["rt_scale"] in (4, 8)
    assert all(t["feasible"] == (t["params"]["rt_scale"] >= 4) for t in data["trials"])
    # The start and the defaults (rt_scale 2, over the budget) begin the search at rt_scale 4.
    assert [data["trials"][n]["params"]["rt_scale"] for n in (0, 1)] == [4, 4]
    assert not data["settings"]["default"]["within_budget"]
    best = data["trials"][data["best_trial"]]
    assert best["error"] == min(t["error"] for t in data["trials"] if t["feasible"])

    # Other times with the same settings within the budget: the same search.
    fixed_costs(monkeypatch, {1: 9.0, 2: 1.6, 4: 1.4, 8: 0.1}, scene_pass_ms=2.0)
    again = run(ctx, scene, scene.params.replace(**BAD_START), cameras, small_plan(budget_fraction=0.75))
    assert [t["params"] for t in again["trials"]] == [t["params"] for t in data["trials"]]

    with pytest.raises(UserError, match="even the cheapest setting takes 0.1 ms"):
        run(ctx, scene, scene.params, cameras, small_plan(budget_ms=0.05))


def test_ctrl_c_stops_the_search_after_the_trial_under_way_and_keeps_the_best_so_far(ctx, monkeypatch, tmp_path):
    calls = []
    evaluate = tune.Objective.__call__

    def ctrl_c_in_the_fifth(self, trial):
        calls.append(trial.number)
        if len(calls) == 5:
            os.kill(os.getpid(), signal.SIGINT)  # as a terminal's Ctrl-C
        return evaluate(self, trial)
    monkeypatch.setattr(tune.Objective, "__call__", ctrl_c_in_the_fifth)
    scene = load_scene("default")
    cameras = tune.sample_cameras(scene.camera, scene.floor.height, 2, seed=0)
    with Interruption() as interruption:
        data = run(ctx, scene, scene.params.replace(**BAD_START), cameras, small_plan(trials=50), interruption)
    assert data["partial"] == "stopped after 5 of 50 trials"
    assert [t["number"] for t in data["trials"]] == [0, 1, 2, 3, 4]
    assert data["settings"]["best"]["error"] == min(t["error"] for t in data["trials"])
    with pytest.raises(Interrupted, match="wrote a partial report"):
        tune.write(tmp_path, data)
    assert "Partial: stopped after 5 of 50 trials" in (tmp_path / "report.md").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(tune.OUTPUTS)


def test_sampled_cameras_are_seeded_around_the_scene_camera_and_above_the_floor():
    scene = load_scene("default")
    cameras = tune.sample_cameras(scene.camera, scene.floor.height, 6, seed=4)
    assert cameras[0] == scene.camera
    assert cameras == tune.sample_cameras(scene.camera, scene.floor.height, 6, seed=4)
    assert cameras != tune.sample_cameras(scene.camera, scene.floor.height, 6, seed=5)
    radius = np.linalg.norm(np.subtract(scene.camera.position, scene.camera.target)[[0, 2]])
    for camera in cameras[1:]:
        assert camera.position[1] > scene.floor.height
        offset = np.subtract(camera.position, scene.camera.target)
        assert np.linalg.norm(offset[[0, 2]]) == pytest.approx(radius)  # an orbit: same distance in xz
        assert camera.fov_y == scene.camera.fov_y


def test_a_camera_file_lists_views_that_default_to_the_scene_camera(write_scene):
    path = write_scene("""
        [[cameras]]
        position = [1.0, 2.0, 5.0]
        target = [0.0, 0.5, 0.0]

        [[cameras]]
        position = [-2.0, 1.0, 4.0]
        target = [0.0, 0.5, 0.0]
        fov_y = 35.0
    """, "cameras.toml")
    scene = load_scene("default")
    first, second = tune.read_camera_file(path, scene)
    assert first.position == (1.0, 2.0, 5.0) and first.fov_y == scene.camera.fov_y and first.far == scene.camera.far
    assert second.fov_y == 35.0


BAD_TUNE_INPUT = {
    "unknown parameter": (["--params", "rt_scale,bloom"], "unknown parameter 'bloom'"),
    "method": (["--params", "method"], "method cannot be tuned"),
    "not a number": (["--params", "noise_texture"], "only numbers and choices"),
    "zero budget": (["--budget-ms", "0"], "--budget-ms: expected a positive number"),
    "negative fraction": (["--budget-fraction", "-0.5"], "--budget-fraction: expected a positive number"),
    "planar start": (["--set", "method=planar"], "the planar method is the reference itself"),
    "camera file": (["--camera-file", "CAMERAS"], "cameras[0]: missing key 'target'"),
    "camera file, two scenes": (["default", "hall", "--camera-file", "CAMERAS"], "a camera file is for one scene"),
    "unknown second scene": (["default", "nosuch"], "unknown scene 'nosuch'"),
}


@pytest.mark.parametrize("case", BAD_TUNE_INPUT)
def test_bad_tune_input_exits_2_with_one_message_and_writes_nothing(tmp_path, case):
    flags, fragment = BAD_TUNE_INPUT[case]
    cameras = tmp_path / "cameras.toml"
    cameras.write_text("[[cameras]]\nposition = [0.0, 2.0, 5.0]\n")
    flags = [str(cameras) if flag == "CAMERAS" else flag for flag in flags]
    out = tmp_path / "out"
    code, stderr = run_in_process(["tune", *flags, "--size", "32x24", "--trials", "2", "--out", str(out)])
    assert code == 2
    assert stderr.count("\n") == 1 and fragment in stderr
    assert not out.exists()


def test_a_flicker_weight_adds_the_flicker_of_a_short_dolly_to_the_error(ctx):
    scene = load_scene("default")
    cameras = tune.sample_cameras(scene.camera, scene.floor.height, 2, seed=0)
    plan = small_plan(trials=3, search=tune.search_specs(["rt_scale"]), flicker_weight=2.0)
    data = run(ctx, scene, scene.params, cameras, plan)
    for trial in data["trials"]:
        assert len(trial["flickers"]) == 2 and all(f > 0 for f in trial["flickers"])
        assert trial["error"] == pytest.approx(np.mean(trial["errors"]) + 2.0 * np.mean(trial["flickers"]))
    assert "plus 2 x the mean flicker" in tune.report_markdown(data)
