"""One frame, wired: scene pass -> reflection method -> floor pass.

The Renderer owns the GPU side of one scene. It uploads the scene once and keeps its targets,
re-making them only when the size changes (the SSPR re-makes its own when the RT size does); a
frame itself sets uniforms and dispatches, and creates no GPU object.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from .params import Params
from .passes.floor import FloorPass
from .passes.scene_pass import ScenePass
from .passes.sspr import SSPR, decode_sources
from .passes.targets import FrameTargets
from .scene import Camera, Scene
from .timing import NoTimer, PassTimer
from .view import FrameView


@dataclass
class Frame:
    """What a frame leaves to read back. Arrays are in OpenGL texel order (row 0 = bottom)."""
    view: FrameView
    params: Params
    rt_size: tuple[int, int]
    final: np.ndarray             # float32 (H, W, 4), the composited image
    reflection: np.ndarray        # float32 (h, w, 4), premultiplied
    times_ms: dict[str, float]
    buffers: dict[str, np.ndarray] | None = None  # the --dump arrays, when asked for


def read_rgba(texture: moderngl.Texture) -> np.ndarray:
    width, height = texture.size
    return np.frombuffer(texture.read(), np.uint8).reshape(height, width, 4).astype(np.float32) / 255.0


class Renderer:
    def __init__(self, ctx: moderngl.Context, scene: Scene):
        self.ctx = ctx
        self.scene = scene
        self.scene_pass = ScenePass(ctx, scene)
        self.sspr = SSPR(ctx)
        self.floor_pass = FloorPass(ctx, scene)
        self.targets: FrameTargets | None = None

    def _targets(self, size: tuple[int, int]) -> FrameTargets:
        if self.targets is None or self.targets.size != size:
            new = FrameTargets(self.ctx, size)
            # moderngl re-binds the current framebuffer after making one; the current one must
            # never be a released one, so bind the new targets before releasing the old.
            new.framebuffer.use()
            if self.targets is not None:
                self.targets.release()
            self.targets = new
        return self.targets

    def render(self, size: tuple[int, int], params: Params | None = None, camera: Camera | None = None,
               *, timed: bool = True, dump: bool = False) -> Frame:
        """Render one frame at `size` (width, height); the scene's own params and camera unless given."""
        params = params or self.scene.params
        view = FrameView.of(camera or self.scene.camera, size, self.scene.plane_height(params))
        targets = self._targets(size)
        timer = PassTimer(self.ctx) if timed else NoTimer()

        with timer.measure("scene"):
            self.scene_pass.run(targets, view)
        reflection = self.sspr.run(targets, view, params, timer)
        buffers = self._dump_buffers(targets, view) if dump else None
        with timer.measure("floor"):
            self.floor_pass.run(targets, view, reflection, params)

        return Frame(view=view, params=params, rt_size=self.sspr.targets.size,
                     final=read_rgba(targets.color), reflection=read_rgba(reflection),
                     times_ms=timer.times_ms, buffers=buffers)

    def _dump_buffers(self, targets: FrameTargets, view: FrameView) -> dict[str, np.ndarray]:
        """Everything the passes read and wrote, read back before the floor is drawn over the colour."""
        width, height = targets.size
        rt = self.sspr.targets
        hashes = np.frombuffer(rt.projection.read(), np.uint32).reshape(rt.size[1], rt.size[0])
        return {
            "color": read_rgba(targets.color),
            "depth": np.frombuffer(targets.depth.read(), np.float32).reshape(height, width).copy(),
            "hash": hashes.copy(),
            "source": decode_sources(hashes),
            "reflection": read_rgba(rt.reflection),
            "view": view.view.astype(np.float32),
            "proj": view.proj.astype(np.float32),
            "plane_y": np.float32(view.plane_y),
            "rt_size": np.array(rt.size, np.int32),
        }
