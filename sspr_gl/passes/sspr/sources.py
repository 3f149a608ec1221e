"""SSPR Sources: the list of sources Project runs over (glsl/sspr_sources.comp).

Reads: the full-size scene depth at each RT texel's sample; Project's view and parameters.
Writes: targets.sources: the RT texels whose sample reflects something (glsl/sspr_mirror.glsl's
        source_image), as its part EVERY_SOURCE, in the order the shader's atomics ran, behind
        the group counts of an indirect dispatch over it (glsl/indirect_list.glsl; Project's
        first dispatch lists the part EDGE_SOURCES). The list is emptied from the CPU first, a
        write GL orders before the pass.

Project, Pick and the dump's quadrilaterals run over the list (SOURCES_LIST.run_over), after the
barrier compute.AFTER_LIST.
"""

import moderngl

from ...gl.bindings import TextureUnit
from ...gl.uniforms import set_uniforms
from ..compute import ShaderVariants
from ..targets import FrameTargets
from .targets import SOURCES_LIST, SSPRTargets

# Project's uniforms (project.mirror_uniforms) that only a source's neighbourhood reads: whether
# it reflects does not depend on them.
NEIGHBOURHOOD_UNIFORMS = frozenset({"max_depth_step", "silhouette_search"})


class SourcesPass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_sources.comp")

    def run(self, frame: FrameTargets, targets: SSPRTargets, uniforms: dict):
        """`uniforms`: Project's (project.mirror_uniforms)."""
        shader = self.shaders(targets.layout.sample_defines())
        source_uniforms = {name: value for name, value in uniforms.items() if name not in NEIGHBOURHOOD_UNIFORMS}
        set_uniforms(shader, {"rt_size": targets.size, **source_uniforms})
        frame.depth.use(TextureUnit.SCENE_DEPTH)
        SOURCES_LIST.fill(shader, targets.sources, targets.size)
