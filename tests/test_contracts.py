"""The contracts the code keeps: every reflection method is a ReflectionMethod, uniforms are set
strictly, binding points are named once, the public API is importable, and ruff is clean."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from support import reset_state

import sspr_gl
from sspr_gl import resources
from sspr_gl.gl import bindings, shaders
from sspr_gl.gl.uniforms import set_uniforms
from sspr_gl.passes import REFLECTION_METHODS, ReflectionMethod
from sspr_gl.timing import NoTimer, QueryTimer, Timer, WallTimer

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("name", REFLECTION_METHODS)
def test_every_reflection_method_keeps_the_protocol(renderers, name):
    renderer = renderers("default")
    renderer.draw((32, 24), renderer.scene.params.replace(method=name))
    method = renderer.method(name)
    assert isinstance(method, ReflectionMethod) and method.name == name
    assert method.bench_settings and all(isinstance(settings, dict) for settings in method.bench_settings)
    assert all(isinstance(array, np.ndarray) for array in method.dump().values())
    method.release_targets()


def test_every_timer_keeps_the_protocol(ctx):
    for timer in (WallTimer(ctx), QueryTimer(ctx), NoTimer()):
        assert isinstance(timer, Timer) and isinstance(timer.clock, str) and timer.clock


def test_an_unknown_uniform_raises_and_an_optional_one_may_be_missing(ctx):
    shader = shaders.compute_shader(ctx, "bandwidth_baseline.comp", {"GROUP_SIZE": 8})
    set_uniforms(shader, {"rt_size": (4, 4)})
    with pytest.raises(KeyError, match="no active uniform 'rt_sise'.*rt_size"):
        set_uniforms(shader, {"rt_sise": (4, 4)})
    set_uniforms(shader, {"rt_size": (4, 4), "fade_vertical": 0.5}, optional=frozenset({"fade_vertical"}))
    shader.release()


LITERAL_BINDING = re.compile(r"binding\s*=\s*\d")


def test_no_shader_writes_a_binding_number_and_every_binding_name_is_defined():
    """A shared include may take its binding from its includer (indirect_list.glsl's
    LIST_BINDING): every file that defines such a name defines it as one of gl/bindings.py's."""
    paths = [path for path in sorted(resources.glsl_dir().glob("*"))
             if path.suffix in (".glsl", ".comp", ".vert", ".frag")]
    aliases: dict[str, set[str]] = {}
    for path in paths:
        for alias, value in re.findall(r"^#define\s+(\w+)\s+(\w+)\s*$", path.read_text(), re.MULTILINE):
            aliases.setdefault(alias, set()).add(value)
    for path in paths:
        text = path.read_text()
        assert not LITERAL_BINDING.search(text), f"{path.name} writes a binding number: name it in gl/bindings.py"
        for name in re.findall(r"binding\s*=\s*(\w+)", text):
            names = aliases.get(name, {name})
            assert names <= bindings.glsl_defines().keys(), f"{path.name}: {name} is not in gl/bindings.py"


def test_binding_points_are_distinct_within_each_kind():
    for kind in bindings.PREFIXES:
        values = [member.value for member in kind]
        assert len(values) == len(set(values)), kind


def test_the_public_api():
    assert {"Renderer", "Frame", "Scene", "Camera", "Params", "parse_params", "load_scene",
            "create_headless_context", "UserError"} <= set(sspr_gl.__all__)
    params = sspr_gl.parse_params(["rt_scale=1", "final_color=1,0.5,0.25"])
    assert params.rt_scale == 1 and params.final_color == (1.0, 0.5, 0.25)
    assert sspr_gl.parse_params([], params) == params
    with pytest.raises(sspr_gl.UserError, match="rt_scale"):
        sspr_gl.parse_params(["rt_scale=3"])


def test_ruff_is_clean():
    ruff = shutil.which("ruff", path=str(Path(sys.executable).parent)) or shutil.which("ruff")
    assert ruff, "ruff is one of the test extras: pip install -e '.[test]'"
    done = subprocess.run([ruff, "check", "--quiet", str(ROOT)], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stdout + done.stderr


def test_a_renderer_draws_the_same_after_the_context_state_is_reset(ctx, renderers):
    """Every frame sets the state it needs (reversed-Z among it): what else changed it between
    frames (the viewer's UI, a test's reset) does not change the frame."""
    renderer = renderers("hall")
    before = renderer.render((64, 48)).final
    reset_state(ctx)
    ctx.depth_func = "<="
    after = renderer.render((64, 48)).final
    np.testing.assert_array_equal(before, after)
