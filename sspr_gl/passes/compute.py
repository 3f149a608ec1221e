"""What every compute pass shares: the work-group sizes (given to the shaders as GROUP_SIZE and
LIST_GROUP_SIZE, so they are written only here), the dispatch over a 2D size or over a list one
pass made for the next (glsl/indirect_list.glsl), and shaders compiled per variant."""

import math
from dataclasses import dataclass

import moderngl
import numpy as np

from ..gl import shaders
from ..gl.uniforms import set_uniforms

GROUP_SIZE = 8  # a 2D pass's groups are GROUP_SIZE x GROUP_SIZE texels
LIST_GROUP_SIZE = GROUP_SIZE * GROUP_SIZE  # a pass over a list (glsl/indirect_list.glsl) runs as many in a group
LIST_ROW_GROUPS = 1024  # ... and its groups in rows of this many (GL promises 65535 along an axis)


def work_group_defines() -> dict[str, int]:
    """What every compute shader is compiled with (read when called, so that a test may change them)."""
    return {"GROUP_SIZE": GROUP_SIZE, "LIST_GROUP_SIZE": LIST_GROUP_SIZE, "LIST_ROW_GROUPS": LIST_ROW_GROUPS}


def compute_shader(ctx: moderngl.Context, name: str, defines: dict | None = None) -> moderngl.ComputeShader:
    return shaders.compute_shader(ctx, name, {**work_group_defines(), **(defines or {})})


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


def tiles_size(size: tuple[int, int]) -> tuple[int, int]:
    """The work groups of a 2D pass over `size`: its tiles of GROUP_SIZE x GROUP_SIZE texels."""
    return math.ceil(size[0] / GROUP_SIZE), math.ceil(size[1] / GROUP_SIZE)


def dispatch(shader: moderngl.ComputeShader, size: tuple[int, int]):
    """One invocation per texel of `size`; the shaders return early past the edge."""
    shader.run(*tiles_size(size))


# The barrier between the pass that appends to a list and the dispatch over it: the shaders read
# the list's storage, the dispatch its group counts.
AFTER_LIST = moderngl.SHADER_STORAGE_BARRIER_BIT | moderngl.COMMAND_BARRIER_BIT
# A part's header (glsl/indirect_list.glsl) as fill() starts it, empty: the group counts x, y, z
# of the indirect dispatch over it (groups in a row, rows, 1), and its length.
EMPTY_PART = (0, 0, 1, 0)
PART_HEADER_BYTES = len(EMPTY_PART) * 4


@dataclass(frozen=True)
class ListShape:
    """A list one pass appends to and the next dispatches over (glsl/indirect_list.glsl: its
    LIST_BINDING, LIST_ENTRY_UINTS and LIST_PARTS). The buffer itself is the owner's, so that the
    memory report sees it."""
    binding: int
    entry_uints: int
    parts: int = 1  # 1 or 2: part 0 fills from the front, part 1 from the back

    def __post_init__(self):
        if self.parts not in (1, 2):
            raise ValueError(f"a list has one part or two (from the front and from the back), not {self.parts}")

    @property
    def header_bytes(self) -> int:
        return self.parts * PART_HEADER_BYTES

    def bytes_for(self, capacity: int) -> int:
        return self.header_bytes + capacity * self.entry_uints * 4

    def make(self, ctx: moderngl.Context, capacity: int) -> moderngl.Buffer:
        """Room for `capacity` entries, all parts together."""
        return ctx.buffer(reserve=self.bytes_for(capacity))

    def empty(self, buffer: moderngl.Buffer) -> None:
        """Empty every part (a write from the CPU, which GL orders before the passes that follow)
        and bind the list for a shader to append to."""
        buffer.write(np.array(EMPTY_PART * self.parts, np.uint32).tobytes())
        buffer.bind_to_storage_buffer(self.binding)

    def fill(self, shader: moderngl.ComputeShader, buffer: moderngl.Buffer, size: tuple[int, int]) -> None:
        """Empty the list, then run the shader that appends to it over every texel of `size`."""
        self.empty(buffer)
        dispatch(shader, size)

    def run_over(self, shader: moderngl.ComputeShader, buffer: moderngl.Buffer, part: int = 0) -> None:
        """The groups the list counted for `part`: one per LIST_GROUP_SIZE entries (or per entry,
        for a list of tiles: glsl/sspr_tiles.glsl), LIST_ROW_GROUPS to a row (and the spare
        invocations of the last group and row, which the shader skips: list_entry()). A list of
        one part leaves `list_part` at its default, 0: a shader that runs over it and appends to
        another list reads none."""
        buffer.bind_to_storage_buffer(self.binding)
        if self.parts > 1:
            set_uniforms(shader, {"list_part": part})
        shader.run_indirect(buffer, offset=part * PART_HEADER_BYTES)

    def read(self, buffer: moderngl.Buffer) -> list[tuple[np.ndarray, np.ndarray]]:
        """Each part's header (groups x, y, z, length) and entries (length, entry_uints), for the
        dump."""
        headers = np.frombuffer(buffer.read(self.header_bytes), np.uint32).reshape(self.parts, -1).copy()
        entry_bytes = self.entry_uints * 4
        capacity = (buffer.size - self.header_bytes) // entry_bytes
        parts = []
        for part, header in enumerate(headers):
            length = int(header[3])
            first = 0 if part == 0 else capacity - length  # part 1 fills from the back
            data = buffer.read(length * entry_bytes, offset=self.header_bytes + first * entry_bytes) if length else b""
            parts.append((header, np.frombuffer(data, np.uint32).reshape(-1, self.entry_uints).copy()))
        return parts
