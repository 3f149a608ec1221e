"""The viewer without its window: one call draws a whole frame, scene and UI, into a canvas.

Reads: imgui's input state for the frame (the window layer, or a test, starts the imgui frame).
Writes: the canvas, a framebuffer of the window's size (re-made only when that changes), which
the window layer then shows; screenshots read the canvas, so they hold exactly what is shown.

It owns the Renderer, the views, the imgui renderer, the timings and the panel's actions.
"""

from __future__ import annotations

import time
from pathlib import Path

import moderngl
import numpy as np
from imgui_bundle import imgui

from .. import resources
from ..errors import UserError
from ..frame import Renderer
from ..gl.framebuffers import framebuffer, release_framebuffer
from ..gl.readback import read_rgba
from ..output import write_outputs, write_png
from ..passes.targets import remade
from ..scene import scene_name
from ..timing import timer_for
from .display import Display
from .imgui_renderer import ImguiRenderer
from .panel import draw_panel
from .state import ViewerState
from .timings import TimingHistory

FLY_KEYS = {imgui.Key.w: (1, 0, 0), imgui.Key.s: (-1, 0, 0), imgui.Key.d: (0, 1, 0),
            imgui.Key.a: (0, -1, 0), imgui.Key.e: (0, 0, 1), imgui.Key.q: (0, 0, -1)}


class Canvas:
    """Colour (RGBA8) and a framebuffer at the window's size."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]):
        self.size = size
        self.color = ctx.texture(size, 4)
        self.framebuffer = framebuffer(ctx, [self.color])

    def release(self):
        release_framebuffer(self.framebuffer.ctx, self.framebuffer)
        self.color.release()


class Viewer:
    def __init__(self, ctx: moderngl.Context, state: ViewerState):
        self.ctx = ctx
        self.state = state
        self.renderer = Renderer(ctx, state.scene)
        self.display = Display(ctx)
        self.ui = ImguiRenderer(ctx)
        self.history = TimingHistory(timer_for(ctx))
        self.canvas: Canvas | None = None
        self.fly = False
        self.message = ""
        self.preset_path = "preset.toml"
        self.screenshot_path = "screenshot.png"
        self.screenshot_wanted = False
        self._last_frame: float | None = None

    # What the panel shows and does.
    @property
    def size(self) -> tuple[int, int]:
        return self.canvas.size if self.canvas else (0, 0)

    @property
    def reflection_size(self) -> tuple[int, int]:
        return self.renderer.reflection.size if self.renderer.reflection else (0, 0)

    @property
    def plane_y(self) -> float:
        return self.state.scene.plane_height(self.state.params)

    def scene_names(self) -> list[str]:
        names = resources.shipped_scene_names()
        return names if self.scene_name() in names else [*names, self.scene_name()]

    def scene_name(self) -> str:
        return scene_name(self.state.scene.path)

    def switch_scene(self, name: str):
        self.state.switch_scene(name)
        self.renderer = Renderer(self.ctx, self.state.scene)  # the old one's objects go as it is collected (window.py)
        self.message = f"scene {self.scene_name()}"

    def move_object(self, name: str, height: float):
        self.state.move_object(name, height)
        self.renderer.use_scene(self.state.scene)

    def save_preset(self):
        self.state.save_preset(Path(self.preset_path))
        self.message = f"wrote {self.preset_path}"

    def load_preset(self):
        self.state.load_preset(Path(self.preset_path))
        self.message = f"loaded {self.preset_path}"

    def request_screenshot(self):
        self.screenshot_wanted = True

    # The frame.
    def frame(self, size: tuple[int, int]) -> moderngl.Texture:
        """Draw one frame at `size` with the UI, inside an imgui frame the caller has begun
        (imgui.new_frame) and this call ends (imgui.render). Returns the canvas colour."""
        now = time.perf_counter()
        self._handle_input()
        draw_panel(self)
        self.canvas = remade(self.canvas, size, lambda size: Canvas(self.ctx, size))
        self.display.draw(self.renderer, self.state, self.canvas.framebuffer, self.history.timer)
        imgui.render()
        self.ui.render(imgui.get_draw_data(), self.canvas.framebuffer)
        self.history.take(None if self._last_frame is None else (now - self._last_frame) * 1000.0)
        self._last_frame = now
        if self.screenshot_wanted:
            self.screenshot_wanted = False
            try:
                self.save_screenshot(Path(self.screenshot_path))
            except UserError as error:  # the panel's path: shown as its message
                self.message = str(error)
        return self.canvas.color

    def save_screenshot(self, path: Path, flag: str = "screenshot"):
        """The canvas as a PNG; `flag` names what gave the path, for a message."""
        pixels = read_rgba(self.canvas.color)
        write_outputs(path.parent, {path.name: lambda temporary: write_png(temporary, pixels[..., :3])},
                      flag=f"{flag} {path}:")
        self.message = f"wrote {path}"

    def _handle_input(self):
        io = imgui.get_io()
        if not io.want_capture_keyboard:
            if imgui.is_key_pressed(imgui.Key.f, repeat=False):
                self.fly = not self.fly
            if imgui.is_key_pressed(imgui.Key.f12, repeat=False):
                self.request_screenshot()
            if self.fly:
                move = sum((np.array(axes) for key, axes in FLY_KEYS.items() if imgui.is_key_down(key)),
                           np.zeros(3))
                if move.any():
                    self.state.rig.fly(*move, io.delta_time, fast=io.key_shift)
        if io.want_capture_mouse:
            return
        dx, dy = io.mouse_delta
        rig = self.state.rig
        if imgui.is_mouse_down(imgui.MouseButton_.left) and (dx or dy):
            (rig.look if self.fly else rig.orbit)(dx, dy)
        elif (imgui.is_mouse_down(imgui.MouseButton_.right) or imgui.is_mouse_down(imgui.MouseButton_.middle)) \
                and (dx or dy):
            rig.pan(dx, dy, max(int(io.display_size.y), 1))
        if io.mouse_wheel:
            rig.zoom(io.mouse_wheel)

    def release(self):
        """Release what the viewer made for itself (the Renderer's objects stay with it)."""
        self.ui.release()
        if self.canvas:
            self.canvas.release()

