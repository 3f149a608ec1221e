"""Presets: what is saved loads back the same, a partial preset changes only what it names, bad
files are refused by key, and `sspr render --preset` renders with it."""

import json
import subprocess
import sys

import pytest

from sspr_gl.errors import UserError
from sspr_gl.params import Params
from sspr_gl.preset import load_preset, preset_toml, write_preset
from sspr_gl.scene import load_scene
from sspr_gl.scene.camera import Camera


def test_a_saved_preset_loads_back_the_same(tmp_path):
    scene = load_scene("default")
    params = Params(method="ssr", follow_target="red_box", follow_offset=0.05, rt_scale=4,
                    final_color=(0.5, 0.75, 1.0), fade_vertical=0.0, ssr_max_steps=200,
                    noise_texture="ripples", sspr_intensity=0.3)
    camera = Camera(position=(1.0, 3.0, 5.0), target=(0.0, 0.5, 0.0), up=(0.1, 1.0, 0.0),
                    fov_y=40.0, near=0.05, far=80.0)
    path = tmp_path / "view.toml"
    write_preset(path, params, camera)
    loaded = load_preset(path, scene)
    assert loaded.params == params and loaded.camera == camera
    assert loaded.objects == scene.objects and loaded.floor == scene.floor
    assert [p.name for p in tmp_path.iterdir()] == ["view.toml"]  # no temporary left behind


def test_a_partial_preset_keeps_the_scene_for_what_it_leaves_out(write_scene):
    scene = load_scene("hall")
    path = write_scene("""
        [sspr]
        rt_scale = 8
        [floor]
        noise_intensity = 0.02
    """, "partial.toml")
    loaded = load_preset(path, scene)
    assert loaded.params == scene.params.replace(rt_scale=8, noise_intensity=0.02)
    assert loaded.camera == scene.camera


@pytest.mark.parametrize("text, message", [
    ("[sspr]\nrt_scale = 3\n", "rt_scale: expected one of 1 / 2 / 4 / 8"),
    ("[sspr]\nfade_width = 0.1\n", "unknown key 'fade_width'"),
    ("[floor]\ncolor = [1, 0, 0]\n", "unknown key 'color'"),  # the floor itself is the scene's
    ("[objects]\n", "unknown key 'objects'"),
    ("[camera]\nposition = [0, 1, 2]\n", "missing key 'target'"),
    ("[sspr]\nfollow_target = \"no_such_object\"\n", "no object named 'no_such_object'"),
    ("[sspr\n", "not valid TOML"),
])
def test_a_bad_preset_is_refused_by_name(write_scene, text, message):
    with pytest.raises(UserError, match=message):
        load_preset(write_scene(text, "bad.toml"), load_scene("default"))


def test_render_applies_a_preset_and_flags_apply_over_it(tmp_path):
    scene = load_scene("default")
    preset = tmp_path / "view.toml"
    preset.write_text(preset_toml(scene.params.replace(rt_scale=4, fade_horizontal=0.1),
                                  Camera(position=(2.0, 1.5, 4.0), target=(0.0, 0.5, 0.0))))
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, "-m", "sspr_gl", "render", "--out", str(out), "--size", "64x48",
                             "--preset", str(preset), "--set", "fade_horizontal=0.2"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    record = json.loads((out / "render.json").read_text())
    assert record["params"]["rt_scale"] == 4 and record["params"]["fade_horizontal"] == 0.2
    assert record["camera"]["position"] == [2.0, 1.5, 4.0] and record["rt_size"] == [16, 12]
