"""SSPR Resolve, the seed's GetReflect (glsl/sspr_resolve.comp).

Reads: targets.projection; the full-size scene colour.
Writes: targets.reflection, premultiplied RGBA: the winning source's colour times its fade, and
        alpha = fade. Texels no source reached keep Clear's (0, 0, 0, 0).
"""

import moderngl

from ..compute import compute_shader, dispatch
from ..targets import FrameTargets
from .targets import SSPRTargets


class ResolvePass:
    def __init__(self, ctx: moderngl.Context):
        self.shader = compute_shader(ctx, "sspr_resolve.comp")

    def run(self, frame: FrameTargets, targets: SSPRTargets):
        frame.color.use(0)
        targets.projection.bind_to_image(0, read=True, write=False)
        targets.reflection.bind_to_image(1, read=False, write=True)
        dispatch(self.shader, targets.size)
