"""Fuzzing the two doors bad input comes through: scene files and command-line flags. Whatever
hypothesis makes, the answer is a scene (or exit status 0) or one UserError line (exit status 2):
never a traceback, a numpy warning, unbounded memory, or NaN or infinity in what is written."""

import json
import math
import string
import tracemalloc

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from support import run_in_process

from sspr_gl.errors import UserError
from sspr_gl.frame import Renderer
from sspr_gl.params import SPECS
from sspr_gl.scene import primitives
from sspr_gl.scene.loader import load_scene_text

MEMORY_LIMIT = 300 * 2**20  # bytes Python may allocate while loading one fuzzed scene

NUMBERS = st.one_of(
    st.integers(-10, 10), st.integers(-2**63, 2**63 - 1), st.sampled_from([0, 1, 2, 3, 6, 12, 48, 10**8]),
    st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([1e39, -1e39, 1e-300, 1e300, 0.0, -0.0, 5e-324]),
    st.floats(-10.0, 10.0))
VALUES = st.recursive(
    st.one_of(NUMBERS, st.booleans(), st.text(string.printable, max_size=12),
              st.sampled_from(["box", "sphere", "torus", "none", "ripples", "exact", "ssbo", "planar"])),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(string.ascii_lowercase, max_size=6),
                                                                inner, max_size=3),
    max_leaves=8)
CAMERA_KEYS = ("position", "target", "up", "fov_y", "near", "far")
SHAPE_KEYS = sorted({key for shape in primitives.SHAPES.values() for key in shape.defaults})


def vector(low, high, size=3):
    return st.lists(st.floats(low, high), min_size=size, max_size=size)


def valid_object(name):
    shape = st.sampled_from(sorted(primitives.SHAPES))
    return st.fixed_dictionaries({"name": st.just(name), "shape": shape},
                                 optional={"position": vector(-3, 3), "rotation": vector(-180, 180),
                                           "scale": st.floats(0.1, 3), "color": vector(0, 1),
                                           "radius": st.floats(0.05, 1), "height": st.floats(0.1, 2),
                                           "sections": st.integers(6, 64), "subdivisions": st.integers(0, 4)})


# A scene a user could have written, which the mutations below then break in one to three places.
VALID_SCENES = st.fixed_dictionaries(
    {"camera": st.fixed_dictionaries({"position": vector(-8, 8), "target": vector(-2, 2)},
                                     optional={"fov_y": st.floats(10, 120), "near": st.floats(0.01, 1),
                                               "far": st.floats(20, 500)}),
     "light": st.fixed_dictionaries({"direction": vector(-1, 1)})},
    optional={"floor": st.fixed_dictionaries({}, optional={
                  "height": st.floats(-2, 2), "extent": vector(1, 50, 2), "noise_intensity": st.floats(0, 0.1)}),
              "sspr": st.fixed_dictionaries({}, optional={
                  "rt_scale": st.sampled_from([1, 2, 4, 8]), "encoding": st.sampled_from(["seed", "exact"]),
                  "fade_vertical": st.floats(0, 1), "follow_offset": st.floats(-1, 1)}),
              "objects": st.lists(st.sampled_from(["a", "b", "c"]), unique=True, max_size=3).flatmap(
                  lambda names: st.tuples(*(valid_object(name) for name in names)).map(list))})


def paths(document, prefix=()):
    """Every (path, value) in a nested document of dicts and lists."""
    items = document.items() if isinstance(document, dict) else enumerate(document)
    for key, value in items:
        yield (*prefix, key), value
        if isinstance(value, (dict, list)):
            yield from paths(value, (*prefix, key))


@st.composite
def fuzzed_scenes(draw):
    document = draw(VALID_SCENES)
    for _ in range(draw(st.integers(0, 3))):
        targets = list(paths(document))
        kind = draw(st.sampled_from(["replace", "add", "delete"]))
        if not targets:
            kind = "add"
        if kind == "add":
            parent = draw(st.sampled_from([document, *(v for _, v in targets if isinstance(v, dict))]))
            key = draw(st.sampled_from([*CAMERA_KEYS, *SHAPE_KEYS, "bogus", "objects", "noise_texture", "mesh",
                                        *SPECS]))
            parent[key] = draw(VALUES)
            continue
        path, _ = draw(st.sampled_from(targets))
        parent = document
        for key in path[:-1]:
            parent = parent[key]
        if kind == "replace":
            parent[path[-1]] = draw(VALUES)
        elif isinstance(parent, dict):
            del parent[path[-1]]
        else:
            parent.pop(path[-1])
    return document


def toml_text(document) -> str | None:
    """The document as TOML, or None where TOML cannot say it (NaN keys, None values)."""
    try:
        return tomli_w.dumps(document)
    except (TypeError, ValueError):
        return None


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                  HealthCheck.too_slow])
@given(document=fuzzed_scenes())
def test_a_fuzzed_scene_loads_or_is_refused_in_bounded_memory(ctx, document):
    text = toml_text(document)
    if text is None:
        return
    tracemalloc.start()
    try:
        scene = load_scene_text(text, "fuzzed.toml")
    except UserError as error:
        event("refused")
        assert str(error).startswith("fuzzed.toml") or str(error).startswith("camera:") or "follow_target" in str(error)
        assert "\n" not in str(error)
        return
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        assert peak < MEMORY_LIMIT, f"{peak / 2**20:.0f} MiB to load a fuzzed scene"
    event("loaded and rendered")
    frame = Renderer(ctx, scene).render((32, 24), dump=True)
    for name, array in frame.buffers.items():
        assert np.all(np.isfinite(array.astype(np.float64))), name
    assert np.isfinite(frame.final).all()


FLAG_VALUES = st.one_of(
    st.sampled_from(["-3.1,0.9,2.2", "0,1,5", "1e300,0,0", "nan,0,0", "1,2", "", "-", "--", "-1", "0", "x"]),
    st.text(string.printable, max_size=10),
    st.builds(lambda *v: ",".join(map(str, v)), st.floats(allow_nan=True), st.floats(-9, 9), st.floats(-9, 9)))
RENDER_FLAGS = {
    "--size": st.one_of(st.sampled_from(["32x24", "17x9", "0x10", "-5x10", "wide", "40000x2", "8x8"]), FLAG_VALUES),
    "--camera-pos": FLAG_VALUES, "--camera-target": FLAG_VALUES, "--camera-up": FLAG_VALUES,
    "--fov": st.one_of(st.sampled_from(["1e-300", "45", "179", "180", "-5", "nan"]), FLAG_VALUES),
    "--set": st.one_of(
        st.builds(lambda name, value: f"{name}={value}", st.sampled_from(sorted(SPECS)), FLAG_VALUES),
        st.sampled_from(["rt_scale=8", "encoding=exact", "method=ssr", "follow_target=red_box", "bloom=1"]),
        FLAG_VALUES),
    "--preset": st.sampled_from(["", "nowhere.toml", "/proc/version"]),
    "--gl-backend": st.sampled_from(["egl", "vulkan", ""]),
}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                 HealthCheck.too_slow])
@given(scene=st.sampled_from([None, "default", "hall", "nosuch", "missing/scene.toml", "-x", ""]),
       flags=st.lists(st.sampled_from(sorted(RENDER_FLAGS)).flatmap(
           lambda flag: st.tuples(st.just(flag), RENDER_FLAGS[flag])), max_size=4),
       dump=st.booleans())
def test_fuzzed_render_flags_exit_0_or_2_with_one_line(tmp_path_factory, scene, flags, dump):
    out = tmp_path_factory.mktemp("fuzz") / "out"
    argv = ["render", *([scene] if scene is not None else []), "--out", str(out)]
    if not any(flag == "--size" for flag, _ in flags):
        argv += ["--size", "32x24"]
    for flag, value in flags:
        argv += [flag, value]
    if dump:
        argv.append("--dump")
    code, stderr = run_in_process(argv)
    event(f"exit status {code}")
    assert code in (0, 2), (argv, stderr)
    assert "Traceback" not in stderr and "Warning" not in stderr, (argv, stderr)
    if code == 2:
        assert stderr.count("\n") == 1, (argv, stderr)
        assert not out.exists() or not any(out.iterdir()), argv
        return
    record = json.loads((out / "render.json").read_text(), parse_constant=lambda name: pytest.fail(name))
    assert all(math.isfinite(v) for row in record["matrices"]["view"] + record["matrices"]["proj"] for v in row)
    if dump:
        with np.load(out / "buffers.npz") as buffers:
            for name in buffers.files:
                assert np.all(np.isfinite(buffers[name].astype(np.float64))), name
