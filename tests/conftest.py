"""One GL context for the whole session (as moderngl's own tests do), made through the backend
SSPR_GL_BACKEND names (egl by default: `SSPR_GL_BACKEND=osmesa pytest` runs the suite on OSMesa),
current, free of GL errors and with its state reset around every test that uses it; numpy set
to raise on any floating-point error. Shared helpers are in support.py."""

import textwrap

import numpy as np
import pytest
from support import reset_state

from sspr_gl.errors import UserError
from sspr_gl.frame import Renderer
from sspr_gl.gl.context import create_headless_context
from sspr_gl.scene import load_scene


@pytest.fixture(scope="session")
def ctx():
    try:
        context = create_headless_context()
    except UserError as error:
        pytest.fail(f"no OpenGL 4.3 context: {error}")  # fail, never skip: the suite needs GL
    # As moderngl's own tests do: GPU objects go when their Python objects are collected, so the
    # renderers a test (a fuzz) makes do not pile up over the session.
    context.gc_mode = "auto"
    return context


@pytest.fixture(autouse=True)
def gl_clean(request):
    """A test that touches GL must leave no GL error behind, and must not start with one."""
    if "ctx" not in request.fixturenames:
        yield
        return
    context = request.getfixturevalue("ctx")
    # Current again: an in-process `sspr render` makes a context of its own, and releasing it
    # leaves none current (OSMesa) or the released one (EGL).
    context.__enter__()
    assert context.error == "GL_NO_ERROR"
    reset_state(context)
    yield
    assert context.error == "GL_NO_ERROR"
    reset_state(context)


@pytest.fixture(autouse=True)
def numpy_raises():
    with np.errstate(all="raise", under="ignore"):  # underflow to 0 is exact enough; NaN and inf are not
        yield


@pytest.fixture
def write_scene(tmp_path):
    """Write a scene file from TOML text and return its path."""
    def write(text: str, name: str = "scene.toml"):
        path = tmp_path / name
        path.write_text(textwrap.dedent(text))
        return path
    return write


@pytest.fixture(scope="session")
def renderers(ctx):
    """Renderers for the shipped scenes, made once per session."""
    cache = {}

    def get(name: str) -> Renderer:
        if name not in cache:
            cache[name] = Renderer(ctx, load_scene(name))
        return cache[name]
    return get
