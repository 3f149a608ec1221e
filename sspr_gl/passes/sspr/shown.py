"""SSPR Shown: the list of texels Resolve runs over (glsl/sspr_shown.comp).

Reads: targets.shown_tiles (it runs over the texels of the tiles listed there: tiles.py); the
       winner layer of targets.projection (the hash, or the exact encoding's picked source); the
       view (where a hole looks for a winner: glsl/sspr_winner.glsl).
Writes: targets.shown: each RT texel that shows a source (its own winner, or the one a hole's
        march found) with that source, in the order the shader's atomics ran, behind the group
        counts of an indirect dispatch over them (glsl/indirect_list.glsl). The list is emptied
        from the CPU first, a write GL orders before the pass.

Resolve runs over the list (SHOWN_LIST.run_over), after the barrier compute.AFTER_LIST.
"""

import moderngl

from ...gl.uniforms import set_uniforms
from ...view import FrameView
from .. import compute
from ..compute import ShaderVariants
from .targets import SHOWN_LIST, TILES_LIST, SSPRTargets

# How many texels a hole looks for a filled one (glsl/sspr_winner.glsl). Two hold the sliver an RT
# coarser than the screen leaves between an object and its reflection; the gap to the ceiling and
# the holes came out the same with four (docs/design.md).
HOLE_MARCH = 2
# How many texels of a column of its tile one invocation finds the winners of and lists with one
# atomic (glsl/sspr_shown.comp; a divisor of compute.GROUP_SIZE; docs/design.md, "Only where
# there is work").
SHOWN_TEXELS_PER_INVOCATION = 4


def winner_uniforms(view: FrameView) -> dict:
    """What glsl/sspr_winner.glsl reads: how a texel finds the source it shows."""
    return {"down_clip": tuple(view.clip_from_world @ (0.0, -1.0, 0.0, 0.0)), "hole_march": HOLE_MARCH}


def shown_defines() -> dict[str, int]:
    """What glsl/sspr_shown.comp is compiled for besides the projection's layout: a work group is
    a tile, SHOWN_TEXELS_PER_INVOCATION texels to an invocation."""
    rows, left_over = divmod(compute.GROUP_SIZE, SHOWN_TEXELS_PER_INVOCATION)
    if left_over:
        raise ValueError(f"a tile's {compute.GROUP_SIZE} rows do not split into invocations of "
                         f"{SHOWN_TEXELS_PER_INVOCATION} texels")
    return {"SHOWN_TEXELS_PER_INVOCATION": SHOWN_TEXELS_PER_INVOCATION, "SHOWN_INVOCATION_ROWS": rows}


class ShownPass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_shown.comp")

    def run(self, targets: SSPRTargets, view: FrameView):
        shader = self.shaders({**targets.layout.projection_defines(), **shown_defines()})
        set_uniforms(shader, {"rt_size": targets.size, **winner_uniforms(view)})
        targets.bind_projection()
        SHOWN_LIST.empty(targets.shown)
        TILES_LIST.run_over(shader, targets.shown_tiles)
