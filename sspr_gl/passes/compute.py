"""What every compute pass shares: the work-group size (given to the shaders as GROUP_SIZE, so it
is written only here), the dispatch over a 2D size, and shaders compiled per variant."""

import math

import moderngl

from ..gl import shaders

GROUP_SIZE = 8


def compute_shader(ctx: moderngl.Context, name: str, defines: dict | None = None) -> moderngl.ComputeShader:
    return shaders.compute_shader(ctx, name, {"GROUP_SIZE": GROUP_SIZE, **(defines or {})})


class ShaderVariants:
    """One compute shader file, compiled once for each set of defines it is asked for (on first
    use, so a frame after the first compiles nothing)."""

    def __init__(self, ctx: moderngl.Context, name: str):
        self.ctx = ctx
        self.name = name
        self.compiled: dict[tuple, moderngl.ComputeShader] = {}

    def __call__(self, defines: dict[str, int]) -> moderngl.ComputeShader:
        key = tuple(sorted(defines.items()))
        if key not in self.compiled:
            self.compiled[key] = compute_shader(self.ctx, self.name, defines)
        return self.compiled[key]


def dispatch(shader: moderngl.ComputeShader, size: tuple[int, int]):
    """One invocation per texel of `size`; the shaders return early past the edge."""
    shader.run(math.ceil(size[0] / GROUP_SIZE), math.ceil(size[1] / GROUP_SIZE))
