"""SSPR Project, the seed's DrawProjectBuffer (glsl/sspr_project.comp, glsl/sspr_mirror.glsl).

Reads: the full-size scene depth; the view, the plane and the SSPRRender parameters.
Writes: layer 0 of targets.projection, by atomic min of each source's key into the 2x2 texels
        around its mirror image: the seed's hash, or (exact) its height above the plane.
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

# Which pass reads the fade depends on the encoding: the seed's Project puts it in the hash and
# its Resolve decodes it; the exact encoding's Resolve computes it and its Project and Pick never do.
FADE_UNIFORMS = frozenset({"fade_vertical", "fade_horizontal"})


def mirror_uniforms(view: FrameView, params: Params) -> dict:
    """What glsl/sspr_mirror.glsl and glsl/sspr_fade.glsl read: Project and Pick set the same."""
    return {
        "mirror_clip_from_ndc": upload_matrix(view.mirror_clip_from_ndc),
        "relative_y_from_ndc": tuple(view.relative_from_clip[1]),
        "relative_w_from_ndc": tuple(view.relative_from_clip[3]),
        "camera_height": view.camera_height,
        "camera_forward_y": view.camera.forward[1],
        "lr_stretch_threshold": params.lr_stretch_threshold,
        "lr_stretch_intensity": params.lr_stretch_intensity,
        "fade_vertical": params.fade_vertical,
        "fade_horizontal": params.fade_horizontal,
    }


class ProjectPass:
    shader_file = "sspr_project.comp"
    reads_fade = {"seed": True, "exact": False}

    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, self.shader_file)

    def run(self, frame: FrameTargets, targets: SSPRTargets, uniforms: dict):
        shader = self.shaders(targets.layout.defines())
        unread = frozenset() if self.reads_fade[targets.layout.encoding] else FADE_UNIFORMS
        set_uniforms(shader, {"rt_size": targets.size, **uniforms}, optional=unread)
        frame.depth.use(TextureUnit.SCENE_DEPTH)
        targets.bind_projection()
        dispatch(shader, targets.size)
