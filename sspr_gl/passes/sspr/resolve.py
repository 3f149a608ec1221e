"""SSPR Resolve, the seed's GetReflect (glsl/sspr_resolve.comp).

Reads: targets.shown (it runs over the texels listed there, each with the source it shows:
       shown.py); the full-size scene colour; the fade widths; with color_read = surface, the full-size scene
       depth around each winner's sample and the mirror.
       With a temporal history, the full-size scene depth at each winner's sample and the
       mirrors of this frame and the last.
Writes: targets.reflection, premultiplied RGBA: the winning source's colour (at its sample, or
        where the texel's mirror ray meets its surface) times its fade (found from the source's
        position), and alpha = fade. Texels that show no source are not listed: they keep Clear's
        (0, 0, 0, 0), and with a history its motion off every screen.
        With a temporal history, targets.motion: where each texel's shown point was in the last
        frame's view (glsl/sspr_motion.glsl), which the temporal pass reads.
"""

import dataclasses

import moderngl

from ...gl.bindings import ImageUnit, TextureUnit
from ...gl.context import upload_matrix
from ...gl.uniforms import set_uniforms
from ...params import Params
from ...view import FrameView
from ..compute import ShaderVariants
from ..targets import FrameTargets
from .targets import SHOWN_LIST, SSPRTargets


@dataclasses.dataclass(frozen=True)
class Sampling:
    """Where a frame's sources sample the full-size depth and colour: at `offset` from the texel
    under their RT texel's centre, and whether the frame is jittered (Resolve then reads that one
    texel, where a frame without jitter averages the block bilinearly)."""
    offset: tuple[int, int] = (0, 0)
    jittered: bool = False

    def target_shift(self, rt_size: tuple[int, int], frame_size: tuple[int, int]) -> tuple[float, float]:
        """How far the target's texel grid moves with the samples, in RT texels: each texel then
        shows the point its sources sampled (glsl/sspr_mirror.glsl)."""
        return tuple(offset * rt / full for offset, rt, full in zip(self.offset, rt_size, frame_size, strict=True))


CENTRES = Sampling()  # a frame without jitter: every frame without a history


def surface_read_uniforms(params: Params, mirror: dict) -> dict:
    """What the surface read (color_read = surface) takes of Project's uniforms (`mirror`). It
    reads at the samples under an LR stretch, which moves images off the mirror's mapping the read
    inverts: a uniform, so that Resolve compiles no variant for the stretch."""
    if params.lr_stretches:
        return {"read_surface": False}
    return {"read_surface": True, **{name: mirror[name] for name in ("max_depth_step", "target_shift")}}


class ResolvePass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_resolve.comp")

    def run(self, frame: FrameTargets, targets: SSPRTargets, params: Params, view: FrameView,
            mirror: dict, sampling: Sampling = CENTRES, previous: FrameView | None = None):
        """`mirror`: Project's uniforms (mirror_uniforms); `previous`: the last frame's view,
        where a history is kept (None: its first frame)."""
        surface_read = params.color_read == "surface"
        history_motion = targets.layout.history is not None
        shader = self.shaders({**targets.layout.sample_defines(), "SURFACE_READ": int(surface_read),
                               "HISTORY_MOTION": int(history_motion)})
        set_uniforms(shader, {"rt_size": targets.size, "fade_vertical": params.fade_vertical,
                              "fade_horizontal": params.fade_horizontal,
                              **targets.layout.sampling_uniforms(sampling.offset),
                              "samples_jittered": sampling.jittered,
                              **(surface_read_uniforms(params, mirror) if surface_read else {}),
                              **({"mirror_clip_from_ndc": upload_matrix(view.mirror_clip_from_ndc)}
                                 if surface_read or history_motion else {}),
                              **({"history_clip_from_ndc": upload_matrix(view.history_clip_from_ndc(previous or view))}
                                 if history_motion else {})})
        if surface_read or history_motion:
            frame.depth.use(TextureUnit.SCENE_DEPTH)
        frame.color.use(TextureUnit.SCENE_COLOR)
        targets.reflection.bind_to_image(ImageUnit.OUTPUT, read=False, write=True)
        if history_motion:
            targets.motion.bind_to_image(ImageUnit.OUTPUT_EXTRA, read=False, write=True)
        SHOWN_LIST.run_over(shader, targets.shown)
