"""Planar reflection, the ground truth: the scene drawn again from the camera mirrored about
the plane, clipped below the plane with gl_ClipDistance, at full size. It is what an ideal
mirror shows, and a reflection method of its own (the right one for simple scenes).

Reads: the scene pass's vertex buffers and program (the same geometry and lighting; lighting
       uses the unmirrored normals, because a mirror shows each surface as lit in the world).
Writes: its own colour + depth at full size. The colour is the reflection: premultiplied RGBA,
        alpha 1 where the mirror shows geometry, 0 where it shows background.
"""

import moderngl
import numpy as np

from ..gl.depth import BACKGROUND_DEPTH
from ..gl.readback import read_depth
from ..params import Params
from ..view import FrameView, mirror_matrix
from .scene_pass import ScenePass
from .targets import FrameTargets, remade


class PlanarReflection:
    name = "planar"
    bench_settings = ({},)  # always full size

    def __init__(self, ctx: moderngl.Context, scene_pass: ScenePass):
        self.ctx = ctx
        self.scene_pass = scene_pass
        self.targets: FrameTargets | None = None

    def run(self, frame: FrameTargets, view: FrameView, params: Params, timer) -> moderngl.Texture:
        self.targets = remade(self.targets, frame.size, lambda size: FrameTargets(self.ctx, size))
        with timer.measure("planar"):
            if view.sees_mirror:
                self.scene_pass.draw(self.targets.framebuffer, view.clip_from_world @ mirror_matrix(view.plane_y),
                                     (0.0, 0.0, 0.0, 0.0), clip_plane=(0.0, 1.0, 0.0, -view.plane_y))
            else:
                self.targets.framebuffer.use()
                self.targets.framebuffer.clear(0.0, 0.0, 0.0, 0.0, depth=BACKGROUND_DEPTH)
        return self.targets.color

    def release_targets(self):
        if self.targets is not None:
            self.targets.release()
            self.targets = None

    def reset_history(self):
        pass  # each frame stands alone

    def dump(self) -> dict[str, np.ndarray]:
        return {"mirror_depth": read_depth(self.targets.depth)}
