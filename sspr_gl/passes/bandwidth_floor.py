"""The bandwidth floor (glsl/bandwidth_floor.comp): the bench's yardstick for the SSPR, not a
pass of any frame.

Reads: the full-size scene depth, one texel under each RT texel (screen.glsl full_texel_under,
       the rule the SSPR passes follow).
Writes: one uint per RT texel to its own r32ui image.

A compute pass over the RT size can do no less than this: read what lies under each texel and
write one word. `sspr bench` times it beside the SSPR's passes at the same RT size, and the
ratio of the two says how far the SSPR is from what memory traffic alone costs. It lives with
the passes because it is one (same dispatch, same texel rule); only the bench makes it.
"""

import moderngl

from .compute import compute_shader, dispatch
from .targets import FrameTargets, remade


class BandwidthFloor:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.shader = compute_shader(ctx, "bandwidth_floor.comp")
        self.output: moderngl.Texture | None = None

    def run(self, frame: FrameTargets, rt_size: tuple[int, int]):
        self.output = remade(self.output, rt_size, lambda size: self.ctx.texture(size, 1, dtype="u4"))  # r32ui
        self.shader["rt_size"].value = rt_size
        frame.depth.use(0)
        self.output.bind_to_image(0, read=False, write=True)
        dispatch(self.shader, rt_size)
        self.ctx.memory_barrier(moderngl.TEXTURE_UPDATE_BARRIER_BIT)  # before a test reads it back

    def release(self):
        if self.output is not None:
            self.output.release()
