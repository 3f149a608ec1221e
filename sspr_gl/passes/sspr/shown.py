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
from ..compute import ShaderVariants
from .targets import SHOWN_LIST, TILES_LIST, SSPRTargets

# How many texels a hole looks for a filled one (glsl/sspr_winner.glsl). Two hold the sliver an RT
# coarser than the screen leaves between an object and its reflection; the gap to the ceiling and
# the holes came out the same with four (docs/design.md).
HOLE_MARCH = 2


def winner_uniforms(view: FrameView) -> dict:
    """What glsl/sspr_winner.glsl reads: how a texel finds the source it shows."""
    return {"down_clip": tuple(view.clip_from_world @ (0.0, -1.0, 0.0, 0.0)), "hole_march": HOLE_MARCH}


class ShownPass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_shown.comp")

    def run(self, targets: SSPRTargets, view: FrameView):
        shader = self.shaders(targets.layout.projection_defines())
        set_uniforms(shader, {"rt_size": targets.size, **winner_uniforms(view)})
        targets.bind_projection()
        SHOWN_LIST.empty(targets.shown)
        TILES_LIST.run_over(shader, targets.shown_tiles)
