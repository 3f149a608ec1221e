"""SSPR Project, the seed's DrawProjectBuffer (glsl/sspr_project.comp).

Reads: the full-size scene depth; the view, the plane and the SSPRRender parameters.
Writes: targets.projection, by imageAtomicMin of each source's hash into the 2x2 texels around
        its mirror image.
"""

import moderngl

from ...gl.context import upload_matrix
from ...params import Params
from ...view import FrameView
from ..compute import compute_shader, dispatch
from ..targets import FrameTargets
from .targets import SSPRTargets


class ProjectPass:
    def __init__(self, ctx: moderngl.Context):
        self.shader = compute_shader(ctx, "sspr_project.comp")

    def run(self, frame: FrameTargets, targets: SSPRTargets, view: FrameView, params: Params):
        if not view.sees_mirror:
            return
        shader = self.shader
        shader["view_proj"].write(upload_matrix(view.view_proj))
        shader["inv_view_proj"].write(upload_matrix(view.inv_view_proj))
        shader["plane_y"].value = view.plane_y
        shader["camera_forward_y"].value = view.camera.forward[1]
        shader["lr_stretch_threshold"].value = params.lr_stretch_threshold
        shader["lr_stretch_intensity"].value = params.lr_stretch_intensity
        shader["fade_vertical"].value = params.fade_vertical
        shader["fade_horizontal"].value = params.fade_horizontal
        frame.depth.use(0)
        targets.projection.bind_to_image(0, read=True, write=True)
        dispatch(shader, targets.size)
