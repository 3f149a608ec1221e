"""The ceiling: the best any screen-space method can show from the frame's own colour image.

Reads: the planar reference's depth (what the ideal mirror shows at each pixel) and the frame's
       full-size scene colour.
Writes: a full-size reflection (premultiplied RGBA, alpha 1 where the mirror shows geometry whose
        image lands on the screen): the main colour image read where the mirror's point projects
        into the main view, nearest or bilinear (glsl/ceiling.comp).

It keeps the ReflectionMethod protocol, so Renderer.render(method=CeilingReflection(...)) draws a
whole frame with it through the same floor pass as every method: its final image is what a method
that knew the exact inverse mapping would make. On the pixels the main camera really sees (the
metrics' `available` mask) its error against the truth is what no screen-space method can avoid;
a method's gap is its PSNR under the ceiling's there. It is a measuring instrument, not a method
a user picks: it re-renders the scene for the mirror's depth, as the planar reference does.
"""

from __future__ import annotations

import moderngl
import numpy as np

from ..gl.bindings import ImageUnit, TextureUnit
from ..gl.context import upload_matrix
from ..gl.uniforms import set_uniforms
from ..params import Params
from ..passes.compute import ShaderVariants, dispatch
from ..passes.planar import PlanarReflection
from ..passes.scene_pass import ScenePass
from ..passes.targets import FrameTargets, reflection_texture, remade
from ..timing import Timer
from ..view import FrameView

FILTERS = ("nearest", "bilinear")


class CeilingReflection:
    name = "ceiling"
    bench_settings = ()  # not a method of the bench's: the bench measures every method against it

    def __init__(self, ctx: moderngl.Context, scene_pass: ScenePass, filter: str = "bilinear"):
        self.ctx = ctx
        self.filter = filter
        self.mirror = PlanarReflection(ctx, scene_pass)
        self.shaders = ShaderVariants(ctx, "ceiling.comp")
        self.reflection: moderngl.Texture | None = None

    def run(self, frame: FrameTargets, view: FrameView, params: Params, timer: Timer) -> moderngl.Texture:
        self.mirror.run(frame, view, params, timer)
        self.reflection = remade(self.reflection, frame.size, lambda size: reflection_texture(self.ctx, size))
        shader = self.shaders({"CEILING_BILINEAR": int(self.filter == "bilinear")})
        set_uniforms(shader, {"mirror_clip_from_ndc": upload_matrix(view.mirror_clip_from_ndc)})
        self.mirror.targets.depth.use(TextureUnit.MIRROR_DEPTH)
        frame.color.use(TextureUnit.SCENE_COLOR)
        self.reflection.bind_to_image(ImageUnit.OUTPUT, read=False, write=True)
        with timer.measure("ceiling"):
            dispatch(shader, frame.size)
        self.ctx.memory_barrier(moderngl.TEXTURE_FETCH_BARRIER_BIT | moderngl.TEXTURE_UPDATE_BARRIER_BIT)
        return self.reflection

    def dump(self) -> dict[str, np.ndarray]:
        return self.mirror.dump()

    def release_targets(self) -> None:
        self.mirror.release_targets()
        if self.reflection is not None:
            self.reflection.release()
            self.reflection = None
