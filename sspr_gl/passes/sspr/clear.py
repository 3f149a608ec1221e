"""SSPR Clear (glsl/sspr_clear.comp).

Reads: nothing.
Writes: targets.projection <- the empty hash 0xFFFFFFFF (Project keeps the minimum);
        targets.reflection <- (0, 0, 0, 0).
"""

import moderngl

from ..compute import compute_shader, dispatch
from .targets import SSPRTargets


class ClearPass:
    def __init__(self, ctx: moderngl.Context):
        self.shader = compute_shader(ctx, "sspr_clear.comp")

    def run(self, targets: SSPRTargets):
        targets.projection.bind_to_image(0, read=False, write=True)
        targets.reflection.bind_to_image(1, read=False, write=True)
        dispatch(self.shader, targets.size)
