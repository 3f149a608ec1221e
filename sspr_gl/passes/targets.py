"""The targets the passes share: the frame's full-size colour and depth, and the texture type
every reflection method hands to the floor pass. Made once per size, never per frame."""

import math

import moderngl

from ..gl.depth import float_depth_texture
from ..gl.framebuffers import framebuffer, release_framebuffer


class FrameTargets:
    """Colour (RGBA8) and depth (32-bit float, reversed-Z: see gl/depth.py) at full size.
    The scene pass draws into them, the reflection methods read them, and the floor pass
    then draws the floor into the same framebuffer: the colour becomes the final image."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]):
        self.size = size
        self.color = ctx.texture(size, 4)
        self.color.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.color.repeat_x = self.color.repeat_y = False
        self.depth = float_depth_texture(ctx, size)
        self.framebuffer = framebuffer(ctx, [self.color], self.depth)

    def release(self):
        release_framebuffer(self.framebuffer.ctx, self.framebuffer)
        self.color.release()
        self.depth.release()


def reflection_texture(ctx: moderngl.Context, size: tuple[int, int], dtype: str = "f1",
                       components: int = 4) -> moderngl.Texture:
    """A reflection (premultiplied RGBA; RGBA8 unless `dtype` says otherwise), or what a history
    keeps beside one (`components`), filtered bilinearly and clamped at the screen edge when the
    floor pass looks it up or a history is reprojected."""
    texture = ctx.texture(size, components, dtype=dtype)
    texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
    texture.repeat_x = texture.repeat_y = False
    return texture


def scaled_size(size: tuple[int, int], rt_scale: int) -> tuple[int, int]:
    """The RT size of a method that works at 1/rt_scale of the frame: ceil(W/s) x ceil(H/s)."""
    return math.ceil(size[0] / rt_scale), math.ceil(size[1] / rt_scale)


def remade(current, wanted, make, made_for=lambda target: target.size):
    """`current` if it was made for `wanted` (its size, unless `made_for` says what else to
    compare); otherwise `make(wanted)`, with `current` released."""
    if current is not None and made_for(current) == wanted:
        return current
    new = make(wanted)
    if current is not None:
        current.release()
    return new
