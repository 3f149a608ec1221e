"""SSR: screen-space ray-marched reflection of the floor (glsl/ssr.comp), the peer that SSPR
replaces, on the same colour and depth and at the same RT size rule.

Reads: the full-size scene depth and colour; the view, the plane and the ssr_* parameters.
Writes: its reflection at RT size: premultiplied RGBA, alpha 1 where a ray hit, 0 where it
        missed or the floor is hidden. Every texel is written, so there is no clear pass.
"""

import moderngl
import numpy as np

from ..gl.bindings import ImageUnit, TextureUnit
from ..gl.context import upload_matrix
from ..gl.uniforms import set_uniforms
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
        set_uniforms(self.shader, {
            "eye_from_world": upload_matrix(view.eye_from_world),
            "clip_from_eye": upload_matrix(view.clip_from_eye),
            "eye_from_clip": upload_matrix(np.linalg.inv(view.clip_from_eye)),
            "plane_y": view.plane_y,
            "near": view.camera.near,
            "max_steps": params.ssr_max_steps,
            "stride": params.ssr_stride,
            "thickness": params.ssr_thickness,
            "max_distance": params.ssr_max_distance,
        })
        frame.depth.use(TextureUnit.SCENE_DEPTH)
        frame.color.use(TextureUnit.SCENE_COLOR)
        self.reflection.bind_to_image(ImageUnit.OUTPUT, read=False, write=True)
        with timer.measure("ssr"):
            dispatch(self.shader, size)
        # The floor pass samples the reflection; a dump reads it back.
        self.ctx.memory_barrier(moderngl.TEXTURE_FETCH_BARRIER_BIT | moderngl.TEXTURE_UPDATE_BARRIER_BIT)
        return self.reflection

    def release_targets(self):
        if self.reflection is not None:
            self.reflection.release()
            self.reflection = None

    def reset_history(self):
        pass  # each frame stands alone

    def dump(self) -> dict[str, np.ndarray]:
        return {}
