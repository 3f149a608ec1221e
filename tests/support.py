"""What the tests share, besides the fixtures in conftest.py: running the CLI, counting GPU
objects, and the scenes several tests build on. Tests import from here, never from each other."""

import contextlib
import io
import re
import subprocess
import sys

import moderngl
import numpy as np

from sspr_gl import cli, resources
from sspr_gl.frame import Renderer
from sspr_gl.scene import load_scene


def glsl_constant(file: str, name: str) -> float:
    """The value of `const <type> NAME = ...;` in glsl/`file`: what a test checks a Python twin or a
    bound against."""
    match = re.search(rf"\b{name} = ([0-9.]+);", (resources.glsl_dir() / file).read_text())
    assert match, f"no constant {name} in {file}"
    return float(match.group(1))


def run_sspr(*args, cwd=None, env=None, timeout=120):
    """The `sspr` command in a fresh interpreter."""
    return subprocess.run([sys.executable, "-m", "sspr_gl", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, env=env, timeout=timeout)


def run_in_process(argv):
    """cli.main in this process (no interpreter start-up); returns (exit code, stderr)."""
    stderr = io.StringIO()
    with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = cli.main(argv)
        except SystemExit as exit_:
            code = exit_.code
    return code, stderr.getvalue()


def render_dump(ctx, path, size, **changes):
    """One frame of the scene file at `path` with its own parameters and `changes`, dumped, by a
    renderer of its own (it compiles its shaders afresh)."""
    scene = load_scene(path)
    return Renderer(ctx, scene).render(size, scene.params.replace(**changes), dump=True)


def reset_state(ctx):
    """The context's fixed-function state back to GL's defaults, as moderngl's own conftest does:
    what a test (or a frame) leaves set must not reach the next test. A Renderer sets what it
    needs at the start of every frame, so a reset never changes how it draws."""
    ctx.blend_func = moderngl.DEFAULT_BLENDING
    ctx.blend_equation = moderngl.FUNC_ADD
    ctx.enable_only(moderngl.NOTHING)
    ctx.depth_func = "<"
    ctx.front_face = "ccw"
    ctx.cull_face = "back"
    ctx.wireframe = False
    ctx.polygon_offset = 0.0, 0.0


GPU_FACTORIES = ("buffer", "texture", "texture_array", "depth_texture", "framebuffer", "renderbuffer", "program",
                 "compute_shader", "vertex_array", "query", "sampler")


def record_gpu_objects(ctx, monkeypatch, record):
    """Call record(factory name, object) for every GPU object made through the context."""
    context_type = type(ctx)
    for name in GPU_FACTORIES:
        original = getattr(context_type, name)

        def recording(self, *args, _original=original, _name=name, **kwargs):
            made = _original(self, *args, **kwargs)
            record(_name, made)
            return made
        monkeypatch.setattr(context_type, name, recording)


# A unit box on the floor, seen from the front and above; its front face is the plane z = 0.5.
# Fades and LR stretch are off so that only the mirror geometry decides where texels land.
BOX_SCENE = """
    [camera]
    position = [0.0, 1.6, 4.0]
    target = [0.0, 0.3, 0.0]
    fov_y = 50.0
    [light]
    direction = [0.0, -1.0, -0.5]
    [floor]
    extent = [20.0, 20.0]
    [sspr]
    lr_stretch_intensity = 0.0
    fade_vertical = 0.0
    fade_horizontal = 0.0
    [[objects]]
    name = "box"
    shape = "box"
    size = [1.0, 1.0, 1.0]
    position = [0.0, 0.5, 0.0]
    color = [0.9, 0.1, 0.1]
    {extra}
"""
# A tall wall behind the box: its sources compete with the box's for the box's mirror image.
WALL = """
    [[objects]]
    name = "wall"
    shape = "box"
    size = [4.0, 3.0, 0.2]
    position = [0.0, 1.5, -1.5]
    color = [0.1, 0.1, 0.9]
"""
FRONT_FACE = np.array([[-0.5, 0.0, 0.5], [0.5, 0.0, 0.5], [0.5, 1.0, 0.5], [-0.5, 1.0, 0.5]])
