"""SSPR Pick, the exact encoding's second projection pass (glsl/sspr_pick.comp).

Reads: the full-size scene depth and layer 0 of targets.projection (the least height that
       reached each texel); the same view and parameters as Project.
Writes: layer 1 of targets.projection, by atomic min: the source whose height that is.
"""

import moderngl

from ..compute import ShaderVariants, dispatch, set_uniforms
from ..targets import FrameTargets
from .targets import SSPRTargets


class PickPass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_pick.comp")

    def run(self, frame: FrameTargets, targets: SSPRTargets, uniforms: dict):
        shader = self.shaders(targets.layout.defines())
        set_uniforms(shader, {"rt_size": targets.size, **uniforms})
        frame.depth.use(0)
        targets.bind_projection()
        dispatch(shader, targets.size)
