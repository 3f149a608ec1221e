"""What every compute pass shares: the work-group size (given to the shaders as GROUP_SIZE, so it
is written only here) and the dispatch over a 2D size."""

import math

import moderngl

from ..gl import shaders

GROUP_SIZE = 8


def compute_shader(ctx: moderngl.Context, name: str) -> moderngl.ComputeShader:
    return shaders.compute_shader(ctx, name, {"GROUP_SIZE": GROUP_SIZE})


def dispatch(shader: moderngl.ComputeShader, size: tuple[int, int]):
    """One invocation per texel of `size`; the shaders return early past the edge."""
    shader.run(math.ceil(size[0] / GROUP_SIZE), math.ceil(size[1] / GROUP_SIZE))
