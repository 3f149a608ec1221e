"""SSPR Tiles: the tiles of a grid that the Shown pass (the RT's) or the temporal pass (the
history's) runs over (glsl/sspr_tiles.comp).

Reads: targets.written_tiles, the RT's tiles Project wrote a key into.
Writes: a list of targets (TILES_LIST): the grid's tiles of GROUP_SIZE x GROUP_SIZE texels whose
        RT texels lie within a reach of a written tile, behind the group counts of an indirect
        dispatch with one group a tile (glsl/indirect_list.glsl). The list is emptied from the CPU
        first, a write GL orders before the pass.

Past the reach, the pass over the grid could only write what Clear did: a texel shows a source
only within HOLE_MARCH of one Project wrote into, and the temporal pass blends nothing but 0
where its texel and the texels around it show nothing (sspr_temporal.comp). The pass over the
list runs after the barrier compute.AFTER_LIST.
"""

import moderngl

from ...gl.bindings import ImageUnit
from ...gl.uniforms import set_uniforms
from ..compute import ShaderVariants, tiles_size
from .shown import HOLE_MARCH
from .targets import TILES_LIST, SSPRTargets

# How far, in RT texels, what a pass reads around the texel under a pixel reaches: the Shown
# pass reads only the texel's own winner (beyond the hole march), the temporal pass its texel's
# neighbours (its box, the bilinear read, the outline's motion).
SHOWN_REACH = HOLE_MARCH
TEMPORAL_REACH = HOLE_MARCH + 1
# A history at the RT's size runs over the RT's tiles, listed once with the reach both passes
# need: the temporal pass's and a texel more, as the jitter moves the history's grid by less than
# a texel against the RT's.
SHARED_REACH = max(SHOWN_REACH, TEMPORAL_REACH + 1)


class TilesPass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_tiles.comp")

    def run(self, targets: SSPRTargets, tiles: moderngl.Buffer, grid_size: tuple[int, int], reach: int,
            target_shift: tuple[float, float] = (0.0, 0.0)):
        """List into `tiles` the tiles of a grid of `grid_size` over the RT (its own texels, or a
        history's pixels, under the RT's grid moved by `target_shift`) within `reach` RT texels of
        a written tile."""
        shader = self.shaders({})
        set_uniforms(shader, {"rt_size": targets.size, "grid_size": grid_size, "reach": reach,
                              "target_shift": target_shift})
        targets.written_tiles.bind_to_image(ImageUnit.WRITTEN_TILES, read=True, write=False)
        TILES_LIST.fill(shader, tiles, tiles_size(grid_size))
