"""SSPR Project, the seed's DrawProjectBuffer (glsl/sspr_project.comp, glsl/sspr_mirror.glsl).

Reads: the full-size scene depth; the view, the plane and the SSPRRender parameters.
Writes: layer 0 of targets.projection, by atomic min of each source's key into the target texels
        its mirrored quadrilateral covers: the seed's hash, or (exact) its height above the plane.
"""

import moderngl

from ...gl.bindings import TextureUnit
from ...gl.context import upload_matrix
from ...gl.uniforms import set_uniforms
from ...params import Params
from ...view import FrameView
from ..compute import ShaderVariants, dispatch
from ..targets import FrameTargets
from .targets import SSPRTargets

# A point on the plane, rebuilt in float32 from its depth, lands within about this fraction of its
# distance from the eye above or below it; a source lower than that is taken to be on the plane
# (it would only reflect onto itself). The depth is a float32 (relative precision 2^-24) and its
# unprojection a few float32 products: 2e-6 of the distance is some thirty times their error, and
# a thousandth of a pixel's footprint at 1000 pixels and 60 degrees.
MIN_HEIGHT_PER_DISTANCE = 2e-6
# Two neighbouring sources are on one surface when their distances from the eye differ by at most
# this many pixel footprints (the width an RT texel covers at that distance): a surface steps
# tan(angle from facing the camera) footprints per texel, so 16 admit surfaces turned up to 86
# degrees away, and an occluder stands a great many footprints in front of what it hides.
CONTINUITY_FOOTPRINTS = 16.0


def mirror_uniforms(view: FrameView, params: Params, rt_size: tuple[int, int]) -> dict:
    """What glsl/sspr_mirror.glsl reads: Project and Pick set the same."""
    footprint_per_distance = 2.0 / (view.clip_from_eye[1, 1] * rt_size[1])  # clip_from_eye[1, 1] = 1 / tan(fov / 2)
    return {
        "mirror_clip_from_ndc": upload_matrix(view.mirror_clip_from_ndc),
        "relative_y_from_ndc": tuple(view.relative_from_clip[1]),
        "relative_w_from_ndc": tuple(view.relative_from_clip[3]),
        "camera_height": view.camera_height,
        "camera_forward_y": view.camera.forward[1],
        "lr_stretch_threshold": params.lr_stretch_threshold,
        "lr_stretch_intensity": params.lr_stretch_intensity,
        "min_height_per_distance": MIN_HEIGHT_PER_DISTANCE,
        "max_depth_step": CONTINUITY_FOOTPRINTS * footprint_per_distance,
    }


class ProjectPass:
    shader_file = "sspr_project.comp"

    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, self.shader_file)

    def run(self, frame: FrameTargets, targets: SSPRTargets, uniforms: dict):
        shader = self.shaders(targets.layout.defines())
        set_uniforms(shader, {"rt_size": targets.size, **uniforms})
        frame.depth.use(TextureUnit.SCENE_DEPTH)
        targets.bind_projection()
        dispatch(shader, targets.size)
