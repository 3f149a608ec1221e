"""SSPR Resolve, the seed's GetReflect (glsl/sspr_resolve.comp).

Reads: the winner layer of targets.projection (the hash, or the exact encoding's picked source);
       the full-size scene colour; the fade widths; with color_read = surface, the full-size scene
       depth around each winner's sample and the mirror.
       With a temporal history, the full-size scene depth at each winner's sample and the
       mirrors of this frame and the last.
Writes: targets.reflection, premultiplied RGBA: the winning source's colour (at its sample, or
        where the texel's mirror ray meets its surface) times its fade (found from the source's
        position), and alpha = fade. Texels no source reached keep Clear's (0, 0, 0, 0), and with a
        history its motion off every screen.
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
from ..compute import ShaderVariants, dispatch
from ..targets import FrameTargets
from .targets import SSPRTargets

# How many texels a hole looks for a filled one (glsl/sspr_winner.glsl). Two hold the sliver an RT
# coarser than the screen leaves between an object and its reflection; the gap to the ceiling and
# the holes came out the same with four (docs/design.md).
HOLE_MARCH = 2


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


def surface_read_uniforms(params: Params, mirror: dict | None) -> dict:
    """What the surface read (color_read = surface) takes of Project's uniforms (`mirror`, None
    where nothing was projected). It reads at the samples under an LR stretch, which moves images
    off the mirror's mapping the read inverts: a uniform, so that the stretch compiles nothing."""
    if mirror is None or params.lr_stretch_intensity > 0.0:
        return {"read_surface": False}
    return {"read_surface": True, **{name: mirror[name] for name in ("max_depth_step", "target_shift")}}


def winner_uniforms(view: FrameView) -> dict:
    """What glsl/sspr_winner.glsl reads: how Resolve finds the source a texel shows."""
    return {"down_clip": tuple(view.clip_from_world @ (0.0, -1.0, 0.0, 0.0)), "hole_march": HOLE_MARCH}


class ResolvePass:
    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, "sspr_resolve.comp")

    def run(self, frame: FrameTargets, targets: SSPRTargets, params: Params, view: FrameView,
            sampling: Sampling = CENTRES, mirror: dict | None = None, previous: FrameView | None = None):
        """`mirror`: Project's uniforms (mirror_uniforms), None where nothing was projected;
        `previous`: the last frame's view, where a history is kept (None: its first frame)."""
        surface_read = params.color_read == "surface"
        history_motion = targets.layout.history is not None
        shader = self.shaders({**targets.layout.defines(), "SURFACE_READ": int(surface_read),
                               "HISTORY_MOTION": int(history_motion)})
        set_uniforms(shader, {"rt_size": targets.size, "fade_vertical": params.fade_vertical,
                              "fade_horizontal": params.fade_horizontal,
                              **targets.layout.sampling_uniforms(sampling.offset),
                              "samples_jittered": sampling.jittered, **winner_uniforms(view),
                              **(surface_read_uniforms(params, mirror) if surface_read else {}),
                              **({"mirror_clip_from_ndc": upload_matrix(view.mirror_clip_from_ndc)}
                                 if surface_read or history_motion else {}),
                              **({"history_clip_from_ndc": upload_matrix(view.history_clip_from_ndc(previous or view))}
                                 if history_motion else {})})
        if surface_read or history_motion:
            frame.depth.use(TextureUnit.SCENE_DEPTH)
        frame.color.use(TextureUnit.SCENE_COLOR)
        targets.bind_projection()
        targets.reflection.bind_to_image(ImageUnit.OUTPUT, read=False, write=True)
        if history_motion:
            targets.motion.bind_to_image(ImageUnit.OUTPUT_EXTRA, read=False, write=True)
        dispatch(shader, targets.size)
