"""Every bad input the house issue lists, and what a fuzz finds: exit status 2 with one line that
names the file and key or the flag, no traceback, no numpy warning, nothing written; Ctrl-C
exits 130 with one line and either nothing written or a report marked partial."""

import io
import json
import os
import signal
import struct
import zlib

import numpy as np
import pytest
from PIL import Image
from support import run_in_process, run_sspr

from sspr_gl.errors import UserError
from sspr_gl.scene import primitives
from sspr_gl.tools import bench, gaps, hardcases, metrics, tune

SCENE_HEAD = '[camera]\nposition = [0, 1, 5]\ntarget = [0, 0, 0]\n[light]\ndirection = [0, -1, 0]\n'


def bomb_png(path, width=20000, height=20000):
    """A PNG whose header claims width x height pixels and holds none (65 bytes)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
                     + chunk(b"IEND", b""))
    return path


def refused(code, stderr, *fragments):
    """Exit status 2, one line, no traceback, every fragment in the line."""
    assert code == 2, stderr
    assert stderr.count("\n") == 1 and "Traceback" not in stderr, stderr
    for fragment in fragments:
        assert fragment in stderr, stderr


PRIMITIVES = {
    "cylinder of 1 section": ('shape = "cylinder"\nsections = 1', "sections", "3 .."),
    "cone of 1 section": ('shape = "cone"\nsections = 1', "sections", "3 .."),
    "torus of 1 section": ('shape = "torus"\nsections = 1', "sections", "6 .."),
    "sphere of 12 subdivisions": ('shape = "sphere"\nsubdivisions = 12', "subdivisions = 12", "at most 1,000,000"),
    "cylinder of 10^8 sections": ('shape = "cylinder"\nsections = 100000000', "sections", "100000000"),
    "torus past the cap": ('shape = "torus"\nsections = 2000', "sections = 2000", "at most 1,000,000"),
    "sphere past a float's count": ('shape = "sphere"\nsubdivisions = 1000000', "subdivisions = 1000000",
                                    "more than 10^15"),
    "cylinder just past the cap": ('shape = "cylinder"\nsections = 250001', "makes 1,000,004 triangles"),
    # Sizes the checks let through that float precision does not: trimesh merges all of a cone's
    # vertices, and divides by zero on the sphere (a numpy warning, then NaN vertices).
    "cone too small for floats": ('shape = "cone"\nradius = 1e-8', "radius = 1e-08", "too small for a cone"),
    "sphere too small for floats": ('shape = "sphere"\nradius = 1e-20', "radius = 1e-20", "too small for a sphere"),
    "capsule too small for floats": ('shape = "capsule"\nradius = 1e-300\nheight = 1e-300', "too small"),
}


@pytest.mark.parametrize("case", PRIMITIVES)
def test_primitives_are_bounded_before_they_are_built(tmp_path, case):
    keys, *fragments = PRIMITIVES[case]
    scene = tmp_path / "shapes.toml"
    scene.write_text(SCENE_HEAD + f'[[objects]]\nname = "thing"\n{keys}\n')
    code, stderr = run_in_process(["render", str(scene), "--out", str(tmp_path / "out"), "--size", "32x24"])
    refused(code, stderr, "shapes.toml", "objects[0] ('thing')", *fragments)
    assert not (tmp_path / "out").exists()


def test_the_triangle_cap_is_what_the_loader_checks():
    """Every shape's count, computed before building, is the built mesh's."""
    for name, shape in primitives.SHAPES.items():
        args = dict(shape.defaults)
        assert shape.triangles(**args) == len(primitives.build(name, args).faces), name


@pytest.mark.parametrize("where", ["scene", "set"])
def test_an_image_that_claims_to_be_huge_is_refused_by_its_header(tmp_path, where):
    bomb = bomb_png(tmp_path / "bomb.png")
    flags = ["--set", f"noise_texture={bomb}"]
    scene = tmp_path / "noisy.toml"
    scene.write_text(SCENE_HEAD + '[floor]\nnoise_texture = "bomb.png"\n')
    argv = ["render", *(flags if where == "set" else [str(scene)]), "--out", str(tmp_path / "out"), "--size", "32x24"]
    code, stderr = run_in_process(argv)
    refused(code, stderr, "bomb.png", "noise_texture", *(["noisy.toml", "[floor]"] if where == "scene" else ["--set"]))
    assert not (tmp_path / "out").exists()


def test_an_image_past_the_side_limit_a_broken_or_truncated_one_and_a_device_are_refused(tmp_path):
    large = bomb_png(tmp_path / "large.png", 5000, 16)  # under Pillow's bomb limit, over ours
    broken = tmp_path / "broken.png"
    broken.write_bytes(b"\x89PNG\r\n\x1a\nnot a png")
    truncated = tmp_path / "truncated.png"  # a whole header, half its pixels
    Image.fromarray(np.random.default_rng(0).integers(0, 255, (64, 64, 3), np.uint8)).save(truncated)
    truncated.write_bytes(truncated.read_bytes()[: truncated.stat().st_size // 2])
    for image, fragment in ((large, "5000x16"), (broken, "cannot read"), (truncated, "cannot read"),
                            ("/dev/null", "is not a regular file")):
        code, stderr = run_in_process(["render", "--set", f"noise_texture={image}", "--out", str(tmp_path / "out"),
                                       "--size", "32x24"])
        refused(code, stderr, "--set noise_texture", fragment)


FLAGS = {
    "negative seed": (["tune", "--seed", "-1", "--trials", "1"], "argument --seed"),
    "empty out": (["render", "--out", ""], "argument --out: expected a directory"),
    "tiny fov": (["render", "--fov", "1e-300"], "argument --fov"),
    "huge coordinate": (["render", "--camera-pos", "1e300,0,0"], "argument --camera-pos: expected three numbers"),
    "negative size": (["render", "--size", "-5x10"], "argument --size: width and height must be"),
    "zero budget": (["tune", "--budget-ms", "0"], "argument --budget-ms"),
    "trials past any session": (["tune", "--trials", "99999999999"], "argument --trials: expected a whole number"),
    "digits of another script": (["render", "--size", "\uff13\uff12x24"], "argument --size: expected WIDTHxHEIGHT"),
    "a count with an underscore": (["tune", "--trials", "1_0"], "argument --trials: expected a whole number"),
    "a seed with spaces": (["tune", "--seed", " 7 ", "--trials", "1"], "argument --seed"),
    "an empty scene name": (["render", ""], "the scene name is empty"),
    "a parameter in another script's digits": (["render", "--set", "rt_scale=\u0662"], "rt_scale: cannot read"),
    "a parameter with an underscore": (["render", "--set", "ssr_max_steps=1_000"], "ssr_max_steps: cannot read"),
    "a colour with an underscore": (["render", "--set", "final_color=1_0,0,0"], "final_color: cannot read"),
    "a position in full-width digits": (["render", "--camera-pos", "\uff11,2,3"], "argument --camera-pos"),
    "a position with an underscore": (["render", "--camera-pos", "1_0,1,2"], "argument --camera-pos"),
    "a size longer than int() converts": (["render", "--size", "1" * 5000 + "x24"], "expected WIDTHxHEIGHT"),
    "a count longer than int() converts": (["tune", "--trials", "1" * 5000], "expected a whole number"),
    "a budget past any frame": (["tune", "--budget-ms", "1e300"], "argument --budget-ms: expected a positive number"),
    "a budget fraction past any frame": (["tune", "--budget-fraction", "1e308"], "argument --budget-fraction"),
}

# A path component longer than the system allows: pathlib raises where it would say "not there".
LONG_NAME = "a" * 300
LONG_PATHS = {
    "scene file": (["render", LONG_NAME + ".toml"], "scene: cannot look up"),
    "shipped scene name": (["render", LONG_NAME], "scene: cannot look up"),
    "preset": (["render", "--preset", LONG_NAME + ".toml"], "argument --preset: cannot look up"),
    "noise texture": (["render", "--set", f"noise_texture={LONG_NAME}.png"], "--set noise_texture: cannot look up"),
    "shipped texture name": (["render", "--set", f"noise_texture={LONG_NAME}"], "--set noise_texture: cannot look up"),
}


@pytest.mark.parametrize("case", LONG_PATHS)
def test_a_name_longer_than_the_system_allows_is_refused_in_one_line(tmp_path, case):
    argv, fragment = LONG_PATHS[case]
    code, stderr = run_in_process([*argv, "--out", str(tmp_path / "out"), "--size", "32x24"])
    refused(code, stderr, fragment, "File name too long")
    assert not any(tmp_path.iterdir())


def test_an_output_folder_name_longer_than_the_system_allows_is_refused_before_the_run(tmp_path):
    code, stderr = run_in_process(["hardcases", "--out", str(tmp_path / LONG_NAME)])
    refused(code, stderr, "--out: cannot look up", "File name too long")
    assert not any(tmp_path.iterdir())


def test_pillows_own_warnings_about_a_corrupt_image_are_not_printed(tmp_path):
    header = io.BytesIO()
    Image.new("RGB", (8, 8)).save(header, "TIFF")
    corrupt = tmp_path / "corrupt.tif"
    corrupt.write_bytes(header.getvalue()[:40])  # Pillow warns of its EXIF data, then cannot read it
    # In a fresh interpreter: pytest records warnings instead of printing them.
    result = run_sspr("render", "--set", f"noise_texture={corrupt}", "--out", tmp_path / "out", "--size", "32x24")
    refused(result.returncode, result.stderr, "--set noise_texture", "cannot read")


@pytest.mark.parametrize("case", FLAGS)
def test_bad_flag_values_name_the_flag(tmp_path, case):
    argv, fragment = FLAGS[case]
    if "--out" not in argv:
        argv = [*argv, "--out", str(tmp_path / "out")]
    code, stderr = run_in_process([*argv, "--size", "32x24"] if "--size" not in argv else argv)
    refused(code, stderr, fragment)
    assert not (tmp_path / "out").exists()
    assert not any(tmp_path.iterdir())


def test_negative_numbers_are_taken_as_users_type_them(tmp_path):
    out = tmp_path / "out"
    code, stderr = run_in_process(["render", "--out", str(out), "--size", "32x24", "--camera-pos", "-3.1,0.9,2.2",
                                   "--camera-target", "-0.5,-0.1,0", "--set", "follow_offset=-0.05"])
    assert code == 0, stderr
    record = json.loads((out / "render.json").read_text())
    assert record["camera"]["position"] == [-3.1, 0.9, 2.2] and record["camera"]["target"] == [-0.5, -0.1, 0.0]


SCENES = {
    "floor beyond float32": ("[floor]\nheight = 1e39\n", "[floor] height", "1e+39"),
    "far plane past the world": ("", "far", None),
    "near too small for far": ("", "far / near", None),
    "huge scale": ('[[objects]]\nname = "giant"\nshape = "box"\nscale = 1e30\n', "'giant'", "scale"),
    "object pushed out": ('[[objects]]\nname = "far_box"\nshape = "box"\nscale = 1e9\nposition = [9e8, 0, 0]\n',
                          "'far_box'", "reaches"),
    "an integer past a float": (f"[floor]\nheight = {'9' * 400}\n", "[floor] height", "expected a number"),
    "a mesh past a float": ('[[objects]]\nname = "spike"\nmesh = "spike.obj"\n', "'spike'", "reaches"),
}


@pytest.mark.parametrize("case", SCENES)
def test_values_float32_cannot_hold_are_refused_by_key(tmp_path, case):
    extra, *fragments = SCENES[case]
    camera = {"far plane past the world": "far = 1e12\n", "near too small for far": "near = 1e-300\n"}.get(case, "")
    scene = tmp_path / "big.toml"
    scene.write_text(SCENE_HEAD.replace("target = [0, 0, 0]\n", "target = [0, 0, 0]\n" + camera) + extra)
    (tmp_path / "spike.obj").write_text("v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n")  # trimesh warns on it
    code, stderr = run_in_process(["render", str(scene), "--out", str(tmp_path / "out"), "--size", "32x24"])
    refused(code, stderr, "big.toml", *(fragment for fragment in fragments if fragment))


@pytest.mark.parametrize("what", ["scene", "mesh"])
def test_a_path_that_is_there_but_not_a_file_is_named_so(tmp_path, what):
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE_HEAD + f'[[objects]]\nname = "m"\nmesh = "{folder}"\n')
    code, stderr = run_in_process(["render", str(folder if what == "scene" else scene), "--out",
                                   str(tmp_path / "out"), "--size", "32x24"])
    refused(code, stderr, "not a regular file", str(folder))


def test_a_view_whose_unprojection_double_precision_finds_singular_is_refused(tmp_path):
    """near = 1e-300 and far = 1e-292 pass the camera's own checks (far / near is 1e8), but the
    projection's entries are so small that inverting it fails."""
    scene = tmp_path / "tiny.toml"
    scene.write_text(SCENE_HEAD.replace("target = [0, 0, 0]\n", "target = [0, 0, 0]\nnear = 1e-300\nfar = 1e-292\n"))
    code, stderr = run_in_process(["render", str(scene), "--out", str(tmp_path / "out"), "--size", "32x24"])
    refused(code, stderr, "camera: the unprojection", "does not fit in float32")
    assert not (tmp_path / "out").exists()


def test_a_preset_integer_past_a_float_is_refused_by_key(tmp_path):
    preset = tmp_path / "big.toml"
    preset.write_text(f"[sspr]\nfade_vertical = {'9' * 400}\n")
    code, stderr = run_in_process(["render", "--preset", str(preset), "--out", str(tmp_path / "out"),
                                   "--size", "32x24"])
    refused(code, stderr, "[sspr] fade_vertical")


# TOML that tomllib cannot give a table for: nested past its recursion, or an integer longer than
# Python converts (sys.get_int_max_str_digits).
UNREADABLE_TOML = {
    "nested arrays": ("a = " + "[" * 3000 + "]" * 3000, "nested too deeply"),
    "nested tables": ("a = " + "{x = " * 3000 + "1" + "}" * 3000, "nested too deeply"),
    "a long integer": (f"a = {'1' * 5000}", "not valid TOML"),
}


@pytest.mark.parametrize("case", UNREADABLE_TOML)
@pytest.mark.parametrize("role", ["scene", "--preset", "--camera-file"])
def test_toml_the_parser_cannot_read_is_refused(tmp_path, case, role):
    text, fragment = UNREADABLE_TOML[case]
    unreadable = tmp_path / "unreadable.toml"
    unreadable.write_text(text + "\n")
    command = {"scene": ["render", str(unreadable), "--size", "32x24"],
               "--preset": ["render", "--preset", str(unreadable), "--size", "32x24"],
               "--camera-file": ["tune", "--camera-file", str(unreadable), "--trials", "1", "--size", "32x24"]}[role]
    code, stderr = run_in_process([*command, "--out", str(tmp_path / "out")])
    refused(code, stderr, "unreadable.toml", fragment)
    assert not (tmp_path / "out").exists()


def test_a_preset_with_an_unknown_table_names_the_camera_among_the_known(tmp_path):
    preset = tmp_path / "p.toml"
    preset.write_text("[sspr]\nrt_scale = 2\n[camra]\nfov_y = 40.0\n")
    code, stderr = run_in_process(["render", "--preset", str(preset), "--out", str(tmp_path / "out"),
                                   "--size", "32x24"])
    refused(code, stderr, "'camra'", "camera")


def test_a_text_mesh_not_in_utf8_loads(tmp_path):
    """An OBJ with a Latin-1 comment is a valid mesh: trimesh reads it with charset-normalizer."""
    (tmp_path / "cafe.obj").write_bytes("# caf\u00e9\nv -1 0 -1\nv 1 0 -1\nv 0 1 -1\nf 1 2 3\n".encode("latin-1"))
    scene = tmp_path / "cafe.toml"
    scene.write_text(SCENE_HEAD + '[[objects]]\nname = "sign"\nmesh = "cafe.obj"\n')
    code, stderr = run_in_process(["render", str(scene), "--out", str(tmp_path / "out"), "--size", "32x24"])
    assert code == 0, stderr


def test_a_render_removes_what_an_earlier_run_left_and_it_does_not_write(tmp_path):
    out = tmp_path / "out"
    assert run_in_process(["render", "--out", str(out), "--size", "48x32", "--reference", "--dump"])[0] == 0
    assert {"reference.png", "error.png", "buffers.npz"} <= {p.name for p in out.iterdir()}
    (out / "notes.txt").write_text("mine")  # not a name render writes: left alone
    assert run_in_process(["render", "--out", str(out), "--size", "48x32"])[0] == 0
    assert sorted(p.name for p in out.iterdir()) == ["final.png", "notes.txt", "reflection.png", "render.json"]


@pytest.mark.parametrize("in_the_way", ["render.json", "buffers.npz"])
def test_a_directory_where_an_output_goes_leaves_the_earlier_run_whole(tmp_path, in_the_way):
    """A directory in place of a file the run writes (render.json) or would remove as stale (the
    dump of an earlier run) is refused before anything moves: the earlier run's files stay as
    they were, and none of this run's appears."""
    out = tmp_path / "out"
    assert run_in_process(["render", "--out", str(out), "--size", "48x32"])[0] == 0
    before = {path.name: path.read_bytes() for path in out.iterdir()}
    (out / in_the_way).unlink(missing_ok=True)
    (out / in_the_way).mkdir()
    code, stderr = run_in_process(["render", "hall", "--out", str(out), "--size", "32x24"])
    refused(code, stderr, f"{in_the_way} is there and is not a file")
    after = {path.name: path.read_bytes() for path in out.iterdir() if path.is_file()}
    assert after == {name: data for name, data in before.items() if name != in_the_way}
    assert not any(name.endswith(".partial") for name in os.listdir(out))


def test_a_screenshot_path_that_cannot_be_made_names_the_screenshot_flag(tmp_path):
    code, stderr = run_in_process(["view", "--frames", "1", "--screenshot", "/proc/no/such/s.png"])
    refused(code, stderr, "--screenshot /proc/no/such/s.png")


def ctrl_c_on_call(monkeypatch, module, name, call_number):
    """Make the call_number-th call of module.name deliver SIGINT to this process, as a
    terminal's Ctrl-C does, and then carry on."""
    original = getattr(module, name)
    calls = []

    def interrupted(*args, **kwargs):
        calls.append(None)
        if len(calls) == call_number:
            os.kill(os.getpid(), signal.SIGINT)
        return original(*args, **kwargs)
    monkeypatch.setattr(module, name, interrupted)


def stopped(*args):
    raise UserError("stopped where the run would start")


@pytest.mark.parametrize("command", ["bench", "tune", "hardcases", "gaps"])
def test_a_long_run_refuses_an_output_it_cannot_write_before_it_starts(tmp_path, monkeypatch, command):
    for module in (bench, tune, hardcases, gaps):
        monkeypatch.setattr(module, "run", lambda *args: pytest.fail("it ran before checking --out"))
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    args = {"bench": ["--quick", "--scenes", "default"], "tune": ["--trials", "1", "--size", "32x24"],
            "hardcases": [], "gaps": ["default", "--size", "32x24"]}[command]
    code, stderr = run_in_process([command, *args, "--out", str(blocker / "out")])
    refused(code, stderr, f"--out {blocker / 'out'}", "cannot create")
    # Where it can write, the check leaves no folder behind it.
    for module in (bench, tune, hardcases, gaps):
        monkeypatch.setattr(module, "run", stopped)
    run_in_process([command, *args, "--out", str(tmp_path / "new" / "out")])
    assert not (tmp_path / "new").exists()


def test_ctrl_c_in_bench_writes_a_report_marked_partial_and_exits_130(tmp_path, monkeypatch):
    ctrl_c_on_call(monkeypatch, bench, "time_frames", 3)
    out = tmp_path / "bench"
    code, stderr = run_in_process(["bench", "--quick", "--sizes", "32x24", "--scenes", "default", "--runs", "1",
                                   "--out", str(out)])
    assert code == 130 and stderr.count("\n") == 1 and "Traceback" not in stderr
    assert "stopped after 3 of" in stderr and str(out) in stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(bench.OUTPUTS)
    data = json.loads((out / "results.json").read_text())
    assert len(data["results"]) == 3 and data["partial"].startswith("stopped after 3 of")
    assert (out / "report.md").read_text().count("**Partial: stopped after 3 of") == 1


def test_ctrl_c_in_hardcases_writes_a_report_marked_partial(tmp_path, monkeypatch):
    ctrl_c_on_call(monkeypatch, hardcases, "run_case", 3)  # in the second case's first encoding
    out = tmp_path / "hard"
    code, stderr = run_in_process(["hardcases", "--out", str(out)])
    assert code == 130 and stderr.count("\n") == 1
    data = json.loads((out / "results.json").read_text())
    assert data["partial"] == f"stopped after 2 of {len(hardcases.CASES)} cases" and len(data["results"]) == 4


def test_ctrl_c_in_gaps_writes_the_poses_done_marked_partial(tmp_path, monkeypatch):
    ctrl_c_on_call(monkeypatch, metrics, "against_reference", 2)  # in the second pose
    out = tmp_path / "gaps"
    code, stderr = run_in_process(["gaps", "default", "hall", "--cameras", "3", "--size", "32x24", "--out", str(out)])
    assert code == 130 and stderr.count("\n") == 1
    data = json.loads((out / "results.json").read_text())
    assert data["partial"] == "stopped after 2 poses" and [len(entry["poses"]) for entry in data["scenes"]] == [2]


def test_ctrl_c_in_a_render_writes_nothing(tmp_path, monkeypatch):
    from sspr_gl.frame import Renderer

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(Renderer, "render", interrupted)
    code, stderr = run_in_process(["render", "--out", str(tmp_path / "out"), "--size", "32x24"])
    assert code == 130 and stderr == "sspr: interrupted: nothing written\n"
    assert not (tmp_path / "out").exists()


def test_ctrl_c_from_a_terminal_stops_a_bench_subprocess_with_one_line(tmp_path):
    """The real signal in a real process: the bench stops at its next measurement."""
    out = tmp_path / "bench"
    env = {**os.environ, "PYTHONFAULTHANDLER": ""}
    script = ("import os, signal, threading, sys\n"
              "from sspr_gl import cli\n"
              "threading.Timer(4.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
              f"sys.exit(cli.main(['bench', '--quick', '--runs', '2', '--out', {str(out)!r}]))\n")
    import subprocess
    import sys
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 130, done.stderr
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert "**Partial: stopped after" in (out / "report.md").read_text()


def test_sspr_view_refuses_a_screenshot_without_frames(tmp_path):
    done = run_sspr("view", "--screenshot", "x.png", cwd=tmp_path)
    refused(done.returncode, done.stderr, "--screenshot needs --frames")


def test_sspr_view_refuses_a_screenshot_where_a_folder_is_before_it_opens_a_window(tmp_path):
    (tmp_path / "shot.png").mkdir()
    no_display = {**os.environ, "DISPLAY": ""}  # a window it opened would fail for want of one
    done = run_sspr("view", "--frames", "1", "--screenshot", "shot.png", cwd=tmp_path, env=no_display)
    refused(done.returncode, done.stderr, "--screenshot shot.png", "something other than a file")


def test_sspr_view_refuses_a_screenshot_it_would_not_write_as_named(tmp_path):
    done = run_sspr("view", "--frames", "1", "--screenshot", "x.jpg", cwd=tmp_path)
    refused(done.returncode, done.stderr, "--screenshot x.jpg", ".png")
    assert not any(tmp_path.iterdir())
