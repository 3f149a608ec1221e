"""SSPR Project, the seed's DrawProjectBuffer (glsl/sspr_project.comp, glsl/sspr_mirror.glsl).

Reads: the full-size scene depth; the view, the plane and the SSPRRender parameters.
Writes: layer 0 of targets.projection, by atomic min of each source's key into the 2x2 texels
        around its mirror image: the seed's hash, or (exact) its height above the plane.
"""

import moderngl

from ...gl.context import upload_matrix
from ...params import Params
from ...view import FrameView
from ..compute import ShaderVariants, dispatch, set_uniforms
from ..targets import FrameTargets
from .targets import SSPRTargets


def mirror_uniforms(view: FrameView, params: Params) -> dict:
    """What glsl/sspr_mirror.glsl and glsl/sspr_fade.glsl read: Project and Pick set the same."""
    return {
        "mirror_clip_from_ndc": upload_matrix(view.mirror_clip_from_ndc),
        "camera_y_from_ndc": tuple(view.camera_from_clip[1]),
        "camera_w_from_ndc": tuple(view.camera_from_clip[3]),
        "camera_height": view.camera_height,
        "camera_forward_y": view.camera.forward[1],
        "lr_stretch_threshold": params.lr_stretch_threshold,
        "lr_stretch_intensity": params.lr_stretch_intensity,
        "fade_vertical": params.fade_vertical,
        "fade_horizontal": params.fade_horizontal,
    }


class ProjectPass:
    shader_file = "sspr_project.comp"

    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, self.shader_file)

    def run(self, frame: FrameTargets, targets: SSPRTargets, uniforms: dict):
        shader = self.shaders(targets.layout.defines())
        set_uniforms(shader, {"rt_size": targets.size, **uniforms})
        frame.depth.use(0)
        targets.bind_projection()
        dispatch(shader, targets.size)
