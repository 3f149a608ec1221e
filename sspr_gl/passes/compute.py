"""What every compute pass shares: the work-group sizes (given to the shaders as GROUP_SIZE and
LIST_GROUP_SIZE, so they are written only here), the dispatch over a 2D size or over a list one
pass made for the next (glsl/indirect_list.glsl), and shaders compiled per variant."""

import math

import moderngl
import numpy as np

from ..gl import shaders

GROUP_SIZE = 8  # a 2D pass's groups are GROUP_SIZE x GROUP_SIZE texels
LIST_GROUP_SIZE = GROUP_SIZE * GROUP_SIZE  # a pass over a list (glsl/sspr_sources.glsl) runs as many in a group


def compute_shader(ctx: moderngl.Context, name: str, defines: dict | None = None) -> moderngl.ComputeShader:
    return shaders.compute_shader(ctx, name, {"GROUP_SIZE": GROUP_SIZE, "LIST_GROUP_SIZE": LIST_GROUP_SIZE,
                                              **(defines or {})})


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


# What a list (glsl/indirect_list.glsl) holds before its entries: the group counts x, y, z of the
# indirect dispatch over it, and its length; as reset_list starts them, empty.
LIST_HEADER = np.array([0, 1, 1, 0], np.uint32)
# The barrier between the pass that appends to a list and the dispatch over it: the shaders read
# the list's storage, the dispatch its group counts.
AFTER_LIST = moderngl.SHADER_STORAGE_BARRIER_BIT | moderngl.COMMAND_BARRIER_BIT


def list_buffer(ctx: moderngl.Context, capacity: int, entry_uints: int) -> moderngl.Buffer:
    """Room for `capacity` entries of `entry_uints` uints each, behind the header."""
    return ctx.buffer(reserve=LIST_HEADER.nbytes + capacity * entry_uints * 4)


def reset_list(buffer: moderngl.Buffer) -> None:
    """Empty the list: a write from the CPU, which GL orders before the passes that follow."""
    buffer.write(LIST_HEADER.tobytes())


def read_list(buffer: moderngl.Buffer, entry_uints: int) -> tuple[np.ndarray, np.ndarray]:
    """The header (groups x, y, z, length) and the entries (length, entry_uints), for the dump."""
    header = np.frombuffer(buffer.read(LIST_HEADER.nbytes), np.uint32).copy()
    length = int(header[3])
    entries = buffer.read(length * entry_uints * 4, offset=LIST_HEADER.nbytes) if length else b""  # GL maps no 0 bytes
    return header, np.frombuffer(entries, np.uint32).reshape(-1, entry_uints).copy()


def run_over_list(shader: moderngl.ComputeShader, buffer: moderngl.Buffer, binding: int) -> None:
    """One invocation per entry, LIST_GROUP_SIZE to a group (and a last group's spare ones, which
    the shader skips: list_entry())."""
    buffer.bind_to_storage_buffer(binding)
    shader.run_indirect(buffer)
