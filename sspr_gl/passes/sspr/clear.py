"""SSPR Clear (glsl/sspr_clear.comp).

Reads: nothing.
Writes: every layer of targets.projection <- the empty value 0xFFFFFFFF (the passes after it
        keep minimums); targets.reflection <- (0, 0, 0, 0).
"""

import moderngl

from ..compute import ShaderVariants, dispatch
from .targets import SSPRTargets


class ClearPass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_clear.comp")

    def run(self, targets: SSPRTargets):
        shader = self.shaders(targets.layout.defines())
        shader["rt_size"].value = targets.size
        targets.bind_projection()
        targets.reflection.bind_to_image(1, read=False, write=True)
        dispatch(shader, targets.size)
