"""SSPR Sources: the list of sources Project runs over (glsl/sspr_sources.comp).

Reads: the full-size scene depth at each RT texel's sample; Project's view and parameters.
Writes: targets.sources: the RT texels whose sample reflects something (glsl/sspr_mirror.glsl's
        sample_reflects), as its part EVERY_SOURCE, in the order the shader's atomics ran, behind
        the group counts of an indirect dispatch over it (glsl/indirect_list.glsl; Project's
        first dispatch lists the part EDGE_SOURCES). The list is emptied from the CPU first, a
        write GL orders before the pass.

Project, Pick and the dump's quadrilaterals run over the list (SOURCES_LIST.run_over), after the
barrier compute.AFTER_LIST.
"""

import math

import moderngl

from ...gl.bindings import TextureUnit
from ...gl.uniforms import set_uniforms
from ..compute import ShaderVariants
from ..targets import FrameTargets
from .project import MAX_IMAGE_STEP
from .targets import SOURCES_LIST, SSPRTargets

# One invocation tests a block of SOURCE_BLOCK x SOURCE_BLOCK texels and appends those that reflect
# with one atomic (glsl/sspr_sources.comp): 2, whose four depths one gather reads where the RT is
# the screen, was faster than 4 texels in a row, and those than 1, 2, 8 or 16 (docs/design.md,
# "Only where there is work").
SOURCE_BLOCK = 2

# Of Project's uniforms (project.mirror_uniforms), those whether a source reflects depends on
# (glsl/sspr_mirror.glsl's sample_reflects); sample_offset only where the samples can move.
SOURCE_TEST_UNIFORMS = frozenset({"mirror_clip_from_ndc", "height_w_from_ndc", "min_height_per_distance",
                                  "image_ndc_low", "image_ndc_high", "sample_offset"})


class SourcesPass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_sources.comp")

    def run(self, frame: FrameTargets, targets: SSPRTargets, uniforms: dict):
        """`uniforms`: Project's (project.mirror_uniforms)."""
        shader = self.shaders({**targets.layout.sample_defines(), "MAX_IMAGE_STEP": MAX_IMAGE_STEP,
                               "SOURCE_BLOCK": SOURCE_BLOCK})
        source_uniforms = {name: value for name, value in uniforms.items() if name in SOURCE_TEST_UNIFORMS}
        set_uniforms(shader, {"rt_size": targets.size, **source_uniforms})
        frame.depth.use(TextureUnit.SCENE_DEPTH)
        SOURCES_LIST.fill(shader, targets.sources, tuple(math.ceil(side / SOURCE_BLOCK) for side in targets.size))
