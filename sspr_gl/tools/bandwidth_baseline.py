"""The bandwidth baseline (glsl/bandwidth_baseline.comp): the bench's yardstick for the SSPR, not
a pass of any frame.

Reads: the full-size scene depth, one texel under each RT texel (screen.glsl full_texel_under,
       the rule the SSPR passes follow, compiled for the same sample stride).
Writes: one uint per RT texel to its own r32ui image.

A compute pass over the RT size can do no less than this: read what lies under each texel and
write one word. `sspr bench` times it beside the SSPR's passes at the same RT size, and the
ratio of the two says how far the SSPR is from what memory traffic alone costs.
"""

import moderngl

from ..gl.bindings import ImageUnit, TextureUnit
from ..gl.uniforms import set_uniforms
from ..passes.compute import ShaderVariants, dispatch
from ..passes.sspr.targets import sample_stride
from ..passes.targets import FrameTargets, remade


class BandwidthBaseline:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.shaders = ShaderVariants(ctx, "bandwidth_baseline.comp")
        self.output: moderngl.Texture | None = None

    def run(self, frame: FrameTargets, rt_size: tuple[int, int]):
        self.output = remade(self.output, rt_size, lambda size: self.ctx.texture(size, 1, dtype="u4"))  # r32ui
        shader = self.shaders({"SAMPLE_STRIDE": sample_stride(rt_size, frame.size)})
        set_uniforms(shader, {"rt_size": rt_size})
        frame.depth.use(TextureUnit.SCENE_DEPTH)
        self.output.bind_to_image(ImageUnit.OUTPUT, read=False, write=True)
        dispatch(shader, rt_size)
        self.ctx.memory_barrier(moderngl.TEXTURE_UPDATE_BARRIER_BIT)  # before a test reads it back

    def release(self):
        if self.output is not None:
            self.output.release()
