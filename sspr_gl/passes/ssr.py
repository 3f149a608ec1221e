"""SSR: screen-space ray-marched reflection of the floor (glsl/ssr.comp), the peer that SSPR
replaces, on the same colour and depth and at the same RT size rule.

Reads: the full-size scene depth and colour; the view, the plane and the ssr_* parameters.
Writes: its reflection at RT size: premultiplied RGBA, alpha 1 where a ray hit, 0 where it
        missed or the floor is hidden. Every texel is written, so there is no clear pass.
"""

import moderngl
import numpy as np

from ..gl.context import upload_matrix
from ..params import Params
from ..view import FrameView
from .compute import compute_shader, dispatch
from .scene_pass import ScenePass
from .targets import FrameTargets, reflection_texture, remade, scaled_size


class ScreenSpaceRayMarch:
    name = "ssr"
    # The default budget, and one that reaches twice as far in as many steps.
    bench_settings = ({"rt_scale": 1}, {"rt_scale": 2}, {"rt_scale": 2, "ssr_stride": 4.0})

    def __init__(self, ctx: moderngl.Context, scene_pass: ScenePass):  # reads colour and depth only
        self.ctx = ctx
        self.shader = compute_shader(ctx, "ssr.comp")
        self.reflection: moderngl.Texture | None = None

    def run(self, frame: FrameTargets, view: FrameView, params: Params, timer) -> moderngl.Texture:
        size = scaled_size(frame.size, params.rt_scale)
        self.reflection = remade(self.reflection, size, lambda size: reflection_texture(self.ctx, size))
        shader = self.shader
        shader["view"].write(upload_matrix(view.view))
        shader["proj"].write(upload_matrix(view.proj))
        shader["inv_proj"].write(upload_matrix(np.linalg.inv(view.proj)))
        shader["plane_y"].value = view.plane_y
        shader["near"].value = view.camera.near
        shader["max_steps"].value = params.ssr_max_steps
        shader["stride"].value = params.ssr_stride
        shader["thickness"].value = params.ssr_thickness
        shader["max_distance"].value = params.ssr_max_distance
        frame.depth.use(0)
        frame.color.use(1)
        self.reflection.bind_to_image(0, read=False, write=True)
        with timer.measure("ssr"):
            dispatch(shader, size)
        # The floor pass samples the reflection; a dump reads it back.
        self.ctx.memory_barrier(moderngl.TEXTURE_FETCH_BARRIER_BIT | moderngl.TEXTURE_UPDATE_BARRIER_BIT)
        return self.reflection

    def release_targets(self):
        if self.reflection is not None:
            self.reflection.release()
            self.reflection = None

    def dump(self) -> dict[str, np.ndarray]:
        return {}
