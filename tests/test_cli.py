"""`sspr render` end to end: what it writes, and how it refuses bad input (exit 2, one message,
nothing half-written)."""

import json

import numpy as np
import pytest
from PIL import Image
from support import run_in_process, run_sspr

from sspr_gl.passes.sspr import decode_sources
from sspr_gl.scene.camera import Camera


def test_render_writes_images_record_and_dump(tmp_path):
    out = tmp_path / "out"
    result = run_sspr("render", "--out", out, "--size", "96x64", "--dump", "--set", "rt_scale=4",
                      "--camera-pos", "0.5,2.5,6", "--fov", "45")
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == ["buffers.npz", "final.png", "reflection.png", "render.json"]

    with Image.open(out / "final.png") as final, Image.open(out / "reflection.png") as reflection:
        assert final.size == (96, 64) and reflection.size == (24, 16)

    record = json.loads((out / "render.json").read_text())
    assert record["size"] == [96, 64] and record["rt_size"] == [24, 16]
    assert record["params"]["rt_scale"] == 4
    assert record["plane_y"] == 0.0
    assert "llvmpipe" in record["renderer"]["GL_RENDERER"] or record["renderer"]["GL_RENDERER"]
    assert set(record["timing"]["passes_ms"]) == {"scene", "sspr_clear", "sspr_sources", "sspr_project", "sspr_tiles",
                                                      "sspr_shown", "sspr_resolve", "floor"}
    camera = Camera(position=(0.5, 2.5, 6.0), target=(0.0, 0.6, 0.0), fov_y=45.0, near=0.1, far=60.0)
    assert np.allclose(record["matrices"]["view"], camera.eye_from_world())
    assert np.allclose(record["matrices"]["proj"], camera.clip_from_eye(96 / 64))

    dump = np.load(out / "buffers.npz")
    expected = {"color": ("float32", (64, 96, 4)), "depth": ("float32", (64, 96)),
                "hash": ("uint32", (16, 24)), "source": ("int32", (16, 24, 2)), "margin": ("bool", (16, 24)),
                "reflection": ("float32", (16, 24, 4)), "view": ("float32", (4, 4)),
                "proj": ("float32", (4, 4)), "plane_y": ("float32", ()), "rt_size": ("int32", (2,)),
                "quads": ("float32", (16, 24, 4, 2)), "quad_covers": ("bool", (16, 24)),
                "quad_margin": ("uint8", (16, 24)), "inner_quads": ("float32", (16, 24, 4, 2)),
                "source_height": ("float32", (16, 24)), "listed_source": ("bool", (16, 24)),
                "shown_source": ("int32", (16, 24, 2)), "sources_header": ("uint32", (2, 4)),
                "edge_source": ("bool", (16, 24)),
                "shown_header": ("uint32", (4,)), "shown_tiles": ("bool", (2, 3)),  # tiles of 8x8 RT texels
                "shown_tiles_header": ("uint32", (4,))}
    assert {key: (str(dump[key].dtype), dump[key].shape) for key in dump.files} == expected
    assert np.array_equal(dump["source"], decode_sources(dump["hash"]))
    assert np.allclose(dump["proj"] @ dump["view"], camera.clip_from_eye(1.5) @ camera.eye_from_world(), atol=1e-6)
    depth = dump["depth"]
    assert depth.max() > 0.0 and depth.min() == 0.0  # objects and background (reversed-Z)
    # Row 0 is the bottom of the image: the floor-level objects are low, the sky is at the top.
    assert (depth[-1] == 0.0).all() and (depth[: 64 // 2] > 0.0).any()


def test_scene_file_params_and_set_flags_combine(tmp_path):
    out = tmp_path / "out"
    result = run_sspr("render", "hall", "--out", out, "--size", "64x48",
                      "--set", "follow_target=statue", "--set", "follow_offset=0.25",
                      "--set", "final_color=0.5,1,1")
    assert result.returncode == 0, result.stderr
    record = json.loads((out / "render.json").read_text())
    assert record["params"]["noise_intensity"] == 0.004  # from hall.toml
    assert record["params"]["final_color"] == [0.5, 1.0, 1.0]
    assert record["plane_y"] == pytest.approx(0.25)  # the statue stands on the floor


BAD_SCENES = {
    "unknown key": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\nzoom = 2\n[light]\ndirection = [0, -1, 0]\n',
                    "[camera]", "'zoom'"),
    "wrong type": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\nfov_y = "wide"\n'
                   '[light]\ndirection = [0, -1, 0]\n',
                   "[camera] fov_y", "wide"),
    "missing mesh": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\n[light]\ndirection = [0, -1, 0]\n'
                     '[[objects]]\nname = "statue"\nmesh = "nowhere.ply"\n', "objects[0]", "nowhere.ply"),
    "unknown shape": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\n[light]\ndirection = [0, -1, 0]\n'
                      '[[objects]]\nname = "thing"\nshape = "teapot"\n', "objects[0]", "teapot"),
    "misspelt parameter": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\n[light]\ndirection = [0, -1, 0]\n'
                           '[sspr]\nrt_scal = 2\n', "[sspr]", "'rt_scal' (known: follow_target,"),
    "bad parameter": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\n[light]\ndirection = [0, -1, 0]\n'
                      '[sspr]\nrt_scale = 3\n', "[sspr] rt_scale", "3"),
    "nan parameter": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\n[light]\ndirection = [0, -1, 0]\n'
                      '[floor]\nnoise_intensity = nan\n', "[floor] noise_intensity", "nan"),
    "unknown follow_target": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\n[light]\ndirection = [0, -1, 0]\n'
                              '[sspr]\nfollow_target = "ghost"\n', "follow_target", "ghost"),
    "not toml": ('[camera\nposition = [0, 1, 5]\n', "not valid TOML", "line 1"),
    "missing table": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\n', "missing key", "light"),
    "camera at target": ('[camera]\nposition = [0, 1, 5]\ntarget = [0, 1, 5]\n[light]\ndirection = [0, -1, 0]\n',
                         "camera", "same point"),
}


@pytest.mark.parametrize("case", BAD_SCENES)
def test_bad_scene_file_exits_2_naming_file_and_key(tmp_path, case):
    text, *fragments = BAD_SCENES[case]
    scene = tmp_path / "bad.toml"
    scene.write_text(text)
    out = tmp_path / "out"
    code, stderr = run_in_process(["render", str(scene), "--out", str(out)])
    assert code == 2
    assert stderr.count("\n") == 1 and stderr.startswith("sspr: error: ")
    if case not in ("camera at target",):
        assert "bad.toml" in stderr
    for fragment in fragments:
        assert fragment in stderr
    assert not out.exists()


BAD_FLAGS = {
    "unknown scene": (["nosuchscene"], "unknown scene 'nosuchscene'"),
    "missing scene file": (["missing/scene.toml"], "no such scene file"),
    "out of range": (["--set", "fade_vertical=2"], "--set fade_vertical"),
    "nan": (["--set", "sspr_intensity=nan"], "--set sspr_intensity"),
    "wrong type": (["--set", "rt_scale=two"], "--set rt_scale"),
    "not a choice": (["--set", "rt_scale=3"], "one of 1 / 2 / 4 / 8"),
    "unknown name": (["--set", "bloom=1"], "unknown parameter 'bloom'"),
    "no value": (["--set", "rt_scale"], "expected name=value"),
    "short colour": (["--set", "final_color=1,1"], "--set final_color"),
    "missing texture": (["--set", "noise_texture=missing.png"], "noise_texture"),
    "unshipped texture": (["--set", "noise_texture=marble"], "no shipped texture named 'marble'"),
    "up along view": (["--camera-up", "0,-1.4,-6.5"], "parallel"),
}


@pytest.mark.parametrize("case", BAD_FLAGS)
def test_bad_flags_exit_2_with_one_message(tmp_path, case):
    flags, fragment = BAD_FLAGS[case]
    out = tmp_path / "out"
    code, stderr = run_in_process(["render", *flags, "--out", str(out), "--size", "32x24"])
    assert code == 2
    assert stderr.count("\n") == 1 and fragment in stderr
    assert not out.exists() or not any(out.iterdir())


@pytest.mark.parametrize("flags", [["--size", "0x10"], ["--size", "wide"], ["--camera-pos", "1,2"],
                                   ["--fov", "190"], ["--camera-target", "0,nan,0"]])
def test_malformed_flag_values_exit_2(tmp_path, flags):
    result = run_sspr("render", *flags, "--out", tmp_path / "out")
    assert result.returncode == 2
    assert "error: argument" in result.stderr and "Traceback" not in result.stderr
    assert not (tmp_path / "out").exists()


def test_failed_render_leaves_earlier_outputs_alone(tmp_path):
    out = tmp_path / "out"
    assert run_in_process(["render", "--out", str(out), "--size", "32x24"])[0] == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    code, _ = run_in_process(["render", "--out", str(out), "--size", "32x24", "--set", "rt_scale=5"])
    assert code == 2
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # nothing replaced, no temp files


def test_missing_gl_driver_is_one_message_with_the_install_hint(tmp_path, monkeypatch):
    def no_driver(**kwargs):
        raise Exception("libEGL.so: cannot open shared object file")
    monkeypatch.setattr("moderngl.create_standalone_context", no_driver)
    code, stderr = run_in_process(["render", "--out", str(tmp_path / "out"), "--size", "32x24",
                                   "--gl-backend", "egl"])
    assert code == 2
    assert "libegl1 libegl-mesa0 libgl1-mesa-dri" in stderr and stderr.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_reference_flag_takes_a_history_upsampled_to_the_screen(tmp_path):
    """Its reflection is the screen's size, its sources the RT's: both are read at their own."""
    code, stderr = run_in_process(["render", "--out", str(tmp_path / "out"), "--size", "64x48", "--reference",
                                   "--set", "temporal_history=0.5", "--set", "temporal_upsampling=on",
                                   "--set", "rt_scale=2"])
    assert code == 0, stderr
    assert json.loads((tmp_path / "out" / "render.json").read_text())["metrics"]["holes"] is not None


def test_reference_flag_writes_the_reference_its_error_map_and_metrics(tmp_path):
    out = tmp_path / "out"
    result = run_sspr("render", "hall", "--out", out, "--size", "80x60", "--reference", "--set", "method=ssr")
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == ["ceiling.png", "error.png", "final.png", "reference.png",
                                                     "reflection.png", "render.json"]
    record = json.loads((out / "render.json").read_text())
    assert record["params"]["method"] == "ssr" and "ssr" in record["timing"]["passes_ms"]
    scores = record["metrics"]
    assert {"coverage", "holes", "leak", "rmse_available", "psnr_available", "rmse_floor", "psnr_floor",
            "flip", "ssim"} <= set(scores)
    assert scores["available_pixels"] <= scores["floor_pixels"]
    assert scores["coverage"] + scores["holes"] == pytest.approx(1.0)
    with Image.open(out / "error.png") as heat_map:
        assert heat_map.size == (80, 60)
