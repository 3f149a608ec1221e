"""One frame, wired: scene pass -> reflection method -> floor pass.

The Renderer owns the GPU side of one scene. It uploads the scene once and keeps its targets,
re-making them only when the size changes; each reflection method is made on its first use and
re-makes its own targets only when its size does, so only the methods in use hold memory. A
frame itself sets state, uniforms and dispatches, and creates no GPU object.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from .gl.depth import use_reversed_z
from .gl.readback import read_depth, read_rgba
from .params import Params
from .passes import REFLECTION_METHODS, ReflectionMethod
from .passes.floor import FloorPass
from .passes.scene_pass import ScenePass
from .passes.targets import FrameTargets, remade
from .scene import Camera, Scene
from .timing import FRAME_PASSES, NoTimer, Timer
from .view import FrameView

SCENE_PASS, FLOOR_PASS = FRAME_PASSES


@dataclass
class Frame:
    """What a frame leaves to read back. Arrays are in OpenGL texel order (row 0 = bottom)."""
    view: FrameView
    params: Params
    final: np.ndarray             # float32 (H, W, 4), the composited image
    reflection: np.ndarray        # float32 (h, w, 4), premultiplied, at the method's size
    buffers: dict[str, np.ndarray] | None = None  # the --dump arrays, when asked for

    @property
    def reflection_size(self) -> tuple[int, int]:
        return self.reflection.shape[1], self.reflection.shape[0]


class Renderer:
    def __init__(self, ctx: moderngl.Context, scene: Scene):
        self.ctx = ctx
        self.scene = scene
        self.scene_pass = ScenePass(ctx, scene)
        self.floor_pass = FloorPass(ctx, scene)
        self.methods: dict[str, ReflectionMethod] = {}
        self.targets: FrameTargets | None = None
        self.reflection: moderngl.Texture | None = None  # the last frame's, for the viewer to show

    def use_scene(self, scene: Scene):
        """Draw `scene` from now on: this renderer's scene with its objects moved, nothing else
        changed (see ScenePass.upload)."""
        self.scene_pass.upload(scene)
        self.scene = scene

    def method(self, name: str) -> ReflectionMethod:
        if name not in self.methods:
            self.methods[name] = REFLECTION_METHODS[name](self.ctx, self.scene_pass)
        return self.methods[name]

    def keep_only_methods(self, names) -> None:
        """Release the targets of every method not in `names`: a caller that switches method
        (the viewer) keeps only the memory of what it still draws."""
        for name, method in self.methods.items():
            if name not in names:
                method.release_targets()

    def draw(self, size: tuple[int, int], params: Params | None = None, camera: Camera | None = None,
             *, timer: Timer | None = None, method: ReflectionMethod | None = None) -> FrameView:
        """Draw one frame at `size` (width, height) and read nothing back: for timing and for
        showing. The scene's own params and camera unless given; a `timer` (see timing.py) times
        each pass, and without one nothing waits on the GPU. `method` draws the reflection with a
        method object of the caller's instead of the one `params.method` names."""
        view, _, _ = self._draw(size, params or self.scene.params, camera, timer, method, dump=False)
        return view

    def render(self, size: tuple[int, int], params: Params | None = None, camera: Camera | None = None,
               *, timer: Timer | None = None, method: ReflectionMethod | None = None, dump: bool = False) -> Frame:
        """Draw one frame as `draw` does and read back the final image and the reflection, and
        with `dump` every buffer the passes read and wrote."""
        params = params or self.scene.params
        view, reflection, buffers = self._draw(size, params, camera, timer, method, dump)
        return Frame(view=view, params=params, final=read_rgba(self.targets.color),
                     reflection=read_rgba(reflection), buffers=buffers)

    def _draw(self, size, params: Params, camera, timer, method, dump):
        timer = timer or NoTimer()
        view = FrameView.of(camera or self.scene.camera, size, self.scene.plane_height(params))
        targets = self.targets = remade(self.targets, size, lambda size: FrameTargets(self.ctx, size))
        method = method or self.method(params.method)
        # Every frame sets the GL state it depends on, so that what else shares the context (the
        # viewer's UI, a test) cannot change how it draws.
        use_reversed_z(self.ctx)

        with timer.measure(SCENE_PASS):
            self.scene_pass.run(targets, view)
        reflection = self.reflection = method.run(targets, view, params, timer)
        buffers = self._dump_buffers(targets, view, method, reflection) if dump else None
        with timer.measure(FLOOR_PASS):
            self.floor_pass.run(targets, view, reflection, params)
        timer.end_frame()
        return view, reflection, buffers

    def _dump_buffers(self, targets: FrameTargets, view: FrameView, method, reflection) -> dict[str, np.ndarray]:
        """Everything the passes read and wrote, read back before the floor is drawn over the colour."""
        return {
            "color": read_rgba(targets.color),
            "depth": read_depth(targets.depth),
            "reflection": read_rgba(reflection),
            "view": view.eye_from_world.astype(np.float32),
            "proj": view.clip_from_eye.astype(np.float32),
            "plane_y": np.float32(view.plane_y),
            "rt_size": np.array(reflection.size, np.int32),
            **method.dump(),
        }
