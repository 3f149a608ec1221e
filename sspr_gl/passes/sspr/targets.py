"""The SSPR's own targets, at RT size: made once per size, never per frame."""

import math

import moderngl
import numpy as np

from ...errors import UserError
from ..targets import reflection_texture

# The hash keeps 12 bits for each source coordinate (glsl/sspr_hash.glsl).
MAX_RT_SIZE = 4096
EMPTY_HASH = 0xFFFFFFFF


def rt_size(size: tuple[int, int], rt_scale: int) -> tuple[int, int]:
    rt = (math.ceil(size[0] / rt_scale), math.ceil(size[1] / rt_scale))
    if max(rt) > MAX_RT_SIZE:
        raise UserError(f"the SSPR target would be {rt[0]}x{rt[1]}, but its hash holds texel "
                        f"coordinates up to {MAX_RT_SIZE}: use a larger rt_scale or a smaller size")
    return rt


def decode_sources(hashes: np.ndarray) -> np.ndarray:
    """The source texel (x, y) of each hash, -1 where empty: numpy's twin of hash_source() in
    glsl/sspr_hash.glsl, for the dump."""
    hashes = hashes.astype(np.uint32)
    source = np.stack([(hashes >> 8) & 0xFFF, hashes >> 20], axis=-1).astype(np.int32)
    source[hashes == EMPTY_HASH] = -1
    return source


class SSPRTargets:
    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]):
        self.size = size
        self.projection = ctx.texture(size, 1, dtype="u4")  # r32ui
        self.reflection = reflection_texture(ctx, size)

    def release(self):
        self.projection.release()
        self.reflection.release()
