"""The viewer's window: glfw with an OpenGL 4.3 core context, imgui's own glfw platform backend,
and the loop that draws a Viewer frame into its canvas and shows it.

Reads: the window's events (imgui's glfw backend turns them into imgui input; the Viewer takes
       what imgui does not want). Writes: the window, and with `screenshot` a PNG of the last frame.
Under Xvfb the window runs on Mesa llvmpipe through GLX, which is how the tests see it.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import glfw
import moderngl
from imgui_bundle import imgui, implot  # before glfw: it points pyglfw at imgui_bundle's own libglfw

from ..errors import UserError
from ..gl import shaders
from ..gl.bindings import TextureUnit
from ..gl.context import GL_VERSION
from ..gl.uniforms import set_uniforms
from .app import Viewer
from .display import SHOW
from .state import ViewerState


def run(state: ViewerState, size: tuple[int, int], frames: int | None = None,
        screenshot: Path | None = None) -> None:
    """Open the window and draw until it is closed, or for `frames` frames; then write
    `screenshot` (the last frame, UI included) if given."""
    window = _open_window(size, vsync=frames is None)
    ctx = moderngl.create_context(require=GL_VERSION)
    # A Renderer replaced by a scene switch releases its GPU objects as it is collected; targets
    # replaced on a resize are released explicitly (remade), which "auto" then leaves alone.
    ctx.gc_mode = "auto"
    imgui.create_context()
    implot.create_context()
    imgui.get_io().set_ini_filename("")  # no imgui.ini left in the working directory
    imgui.backends.glfw_init_for_opengl(ctypes.cast(window, ctypes.c_void_p).value, True)
    viewer = Viewer(ctx, state)
    present = shaders.program(ctx, "viewer_quad.vert", "viewer_show.frag")
    set_uniforms(present, {"show": SHOW["image"]})
    present_triangle = ctx.vertex_array(present, [])
    try:
        drawn = 0
        while not glfw.window_should_close(window) and (frames is None or drawn < frames):
            glfw.poll_events()
            width, height = glfw.get_framebuffer_size(window)
            if width == 0 or height == 0:  # minimised
                glfw.wait_events()
                continue
            imgui.backends.glfw_new_frame()
            imgui.new_frame()
            canvas = viewer.frame((width, height))
            # moderngl's screen keeps the size it was made at, so the viewport is set here.
            ctx.screen.use()
            ctx.viewport = (0, 0, width, height)
            canvas.use(TextureUnit.SHOWN)
            present_triangle.render(moderngl.TRIANGLES, vertices=3)
            glfw.swap_buffers(window)
            drawn += 1
        if screenshot is not None:
            viewer.save_screenshot(screenshot, "--screenshot")
    finally:
        imgui.backends.glfw_shutdown()
        viewer.release()
        ctx.gc_mode = None  # what is collected after the context is gone must not call GL
        implot.destroy_context()
        imgui.destroy_context()
        glfw.terminate()


def _open_window(size: tuple[int, int], vsync: bool):
    glfw.ERROR_REPORTING = "ignore"  # failures become one UserError below, with glfw's own reason
    if not glfw.init():
        raise UserError(f"cannot open a window ({_glfw_reason()}): set DISPLAY, or run the viewer "
                        "under xvfb-run -a")
    glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, GL_VERSION // 100)
    glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, GL_VERSION // 10 % 10)
    glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
    glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
    window = glfw.create_window(*size, "sspr-gl viewer", None, None)
    if not window:
        glfw.terminate()
        raise UserError(f"cannot open a window with an OpenGL {GL_VERSION // 100}.{GL_VERSION // 10 % 10} "
                        f"core context ({_glfw_reason()}): install Mesa's GL drivers, or run ./setup.sh")
    glfw.make_context_current(window)
    glfw.swap_interval(1 if vsync else 0)
    return window


def _glfw_reason() -> str:
    code, description = glfw.get_error()
    return description.decode(errors="replace") if description else f"glfw error {code}"
