"""The viewer in a real window: `app.py --frames N --screenshot` under Xvfb (GLX on llvmpipe),
checked against the headless renderer; and its bad-input exits."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from sspr_gl.preset import write_preset
from sspr_gl.viewer.camera_rig import CameraRig
from sspr_gl.viewer.panel import PANEL_WIDTH

APP = Path(__file__).resolve().parent.parent / "app.py"
SIZE = (800, 300)


def run_app(cwd, *args, display=True):
    command = [sys.executable, str(APP), *args]
    if display:
        xvfb = shutil.which("xvfb-run")
        if xvfb is None:
            pytest.fail("xvfb-run is missing: ./setup.sh installs it (Debian package xvfb)")
        command = [xvfb, "-a", "-s", "-screen 0 1024x768x24", *command]
    env = {key: value for key, value in os.environ.items() if display or key != "DISPLAY"}
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


def test_automated_run_draws_the_scene_and_the_panel(tmp_path, renderers):
    renderer = renderers("default")
    rig = CameraRig(renderer.scene.camera)
    rig.orbit(60, -20)
    write_preset(tmp_path / "view.toml", renderer.scene.params.replace(rt_scale=4), rig.camera)
    shot = tmp_path / "shot.png"
    done = run_app(tmp_path, "default", "--size", f"{SIZE[0]}x{SIZE[1]}", "--frames", "3",
                   "--screenshot", str(shot), "--preset", "view.toml", "--set", "fade_vertical=0.1")
    assert done.returncode == 0, done.stderr
    image = np.asarray(Image.open(shot).convert("RGB"), np.float32)[::-1] / 255.0  # GL order
    assert image.shape == (SIZE[1], SIZE[0], 3)
    params = renderer.scene.params.replace(rt_scale=4, fade_vertical=0.1)
    truth = renderer.render(SIZE, params, rig.camera).final[..., :3]
    default = renderer.render(SIZE).final[..., :3]
    scene = np.s_[:, PANEL_WIDTH + 1:]
    # The window's GLX llvmpipe and the tests' EGL llvmpipe are the same rasterizer.
    np.testing.assert_allclose(image[scene], truth[scene], atol=1.5 / 255)
    assert np.abs(image[scene] - default[scene]).max() > 0.1  # the preset and --set took effect
    panel = np.s_[:, :PANEL_WIDTH]
    assert np.abs(image[panel] - truth[panel]).mean() > 0.05
    assert (image[panel].max(axis=-1) > 0.8).mean() > 0.01  # its text
    assert not (tmp_path / "imgui.ini").exists()


@pytest.mark.parametrize("args, message", [
    (["--set", "rt_scale=3"], "rt_scale"),
    (["no_such_scene"], "unknown scene"),
    (["--screenshot", "x.png"], "--screenshot needs --frames"),
])
def test_bad_input_exits_2_with_one_message(tmp_path, args, message):
    done = run_app(tmp_path, *args, display=False)
    assert done.returncode == 2
    assert message in done.stderr
    assert "Traceback" not in done.stderr


def test_no_display_exits_2_with_one_message(tmp_path):
    done = run_app(tmp_path, "--frames", "1", display=False)
    assert done.returncode == 2
    assert "cannot open a window" in done.stderr and "xvfb-run" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
