"""Reversed-Z depth: a 32-bit float depth buffer holding 1 at the near plane and 0 at the far one.

Why: a perspective depth buffer spends its precision near the camera. With the usual [-1, 1]
depth in 24-bit fixed point (moderngl's only depth texture), a point 10^4 units away with the
near plane at 0.01 is placed only to within hundreds of units, and the world position rebuilt
from it is wrong by as much. Floats are dense near 0: mapping the far plane to 0 (reversed-Z)
with a [0, 1] clip range gives every distance about the same relative precision, 2^-24.

moderngl makes neither a float depth texture nor the [0, 1] clip range, so two raw GL calls
do: glTexImage2D re-specifies a moderngl depth texture as GL_DEPTH_COMPONENT32F, and
glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE) makes NDC z the stored depth (gl/raw.py).
"""

import ctypes

import moderngl

from .raw import gl_function, no_collection

NEAR_DEPTH = 1.0
BACKGROUND_DEPTH = 0.0  # the clear value: the far plane, where nothing was drawn
DEPTH_FUNC = ">"        # nearer is larger

GL_TEXTURE_2D = 0x0DE1
GL_DEPTH_COMPONENT = 0x1902
GL_DEPTH_COMPONENT32F = 0x8CAC
GL_FLOAT = 0x1406
GL_LOWER_LEFT = 0x8CA1
GL_ZERO_TO_ONE = 0x935F


def use_reversed_z(ctx: moderngl.Context) -> None:
    """Make clip-space z in [0, 1] the stored depth, and nearer mean larger, for the whole context."""
    gl_function("glClipControl", ctypes.c_uint, ctypes.c_uint)(GL_LOWER_LEFT, GL_ZERO_TO_ONE)
    ctx.depth_func = DEPTH_FUNC


def float_depth_texture(ctx: moderngl.Context, size: tuple[int, int]) -> moderngl.Texture:
    """A depth texture with 32-bit float storage, sampled as plain depth values (no compare)."""
    texture = ctx.depth_texture(size)
    tex_image_2d = gl_function("glTexImage2D", ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                               ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p)
    with no_collection():  # glTexImage2D re-specifies what is bound: nothing may bind in between
        texture.use(0)
        tex_image_2d(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, size[0], size[1], 0, GL_DEPTH_COMPONENT, GL_FLOAT, None)
    texture.compare_func = ""  # with compare on, reads are undefined
    texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
    return texture
