"""SSPR temporal history (glsl/sspr_temporal.comp), when temporal_history > 0.

Reads: targets.history_tiles (it runs over the pixels of the tiles listed there, those near a
       reflection: tiles.py; for a history at the RT's size the RT's own); Resolve's reflection
       of this frame and targets.motion (where each texel's shown point was in the last frame's
       view, as Resolve found it from the texel's source; Clear's MOTION_OFF_SCREEN where nothing
       shows, where a pixel at a reflection's outline between the samples reads a neighbouring
       texel's instead); targets.history and targets.history_samples, the last frame's blend and
       how many samples' worth each of its pixels holds.
Writes: targets.blended (half-float RGBA) and targets.blended_samples: this frame's reflection
        blended with the last one's, reprojected through the mirror and clamped to this frame's
        neighbourhood; where the viewer shows it, targets.rejection (how much of the history the
        clamp cut away). Then each pair swaps, so the blend is the next frame's history. Far
        from every reflection of this frame the blend keeps Clear's 0: there the history's
        samples' worth starts again, and the rejection view shows nothing cut.

The history is at the RT's size, or with temporal_upsampling at the screen's (`history_size`):
temporal upsampling, where each pixel gathers what the RT's samples show near it as they move
over the content.

The history is kept only while it belongs to the frame: a cut (the camera turned or moved more
than a frame of any real camera path would), a resize and any change of a parameter the
reflection depends on drop it (`History.usable`). A frame without usable history (the first, or
a single `sspr render`) shows Resolve's reflection, bit for bit, and only seeds the history.

With temporal_jitter at RT scales above 1 each frame of a history samples its sources at another
full-size texel of their RT texel's block and moves the RT's texel grid with them (`Sampling`:
Sources, Project, Pick and Resolve read it), so that the history averages the whole block where one frame
sees one texel of it.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import moderngl
import numpy as np

from ...gl.bindings import ImageUnit, TextureUnit
from ...gl.uniforms import set_uniforms
from ...params import SPECS, Params
from ...view import FrameView
from ..compute import ShaderVariants
from ..floor import FLOOR_PARAMS
from ..targets import FrameTargets
from .resolve import CENTRES, Sampling
from .targets import TILES_LIST, SSPRTargets

# A frame whose camera turned or moved more than this since the last is a cut: a 60 Hz pan at
# 15 degrees a frame is 900 degrees a second, a dolly by a quarter of the distance to what the
# camera looks at in a frame crosses the scene in a few frames.
CUT_DEGREES = 15.0
CUT_DISTANCE = 0.25  # of the last camera's distance to its target
# A clamped history that still differs from this frame's texel by this much (in any channel) at a
# sample is dropped, and trusted in proportion below it; between the samples the difference counts
# less (glsl/sspr_temporal.comp).
HISTORY_DOUBT = 0.5
# How far from an RT texel's sample, in pixels, this frame still counts in full at RT scales
# above 1: its share falls as exp(-(distance / SAMPLE_SPREAD)^2) (glsl/sspr_temporal.comp).
SAMPLE_SPREAD = 1.0


def history_size(params: Params, rt_size: tuple[int, int], frame_size: tuple[int, int]) -> tuple[int, int]:
    """The history's size: the screen's with temporal upsampling, else the RT's."""
    return frame_size if params.temporal_upsampling == "on" else rt_size


def history_key(params: Params) -> Params:
    """What must not change for the history to stay: every parameter but the floor pass's own and
    the history's weight."""
    return params.replace(temporal_history=0.0, **{name: SPECS[name].default for name in FLOOR_PARAMS})


def is_cut(before: FrameView, now: FrameView) -> bool:
    turned = math.degrees(math.acos(float(np.clip(np.dot(before.camera.forward, now.camera.forward), -1.0, 1.0))))
    reach = float(np.linalg.norm(np.subtract(before.camera.target, before.camera.position)))
    moved = float(np.linalg.norm(np.subtract(now.camera.position, before.camera.position)))
    return turned > CUT_DEGREES or moved > CUT_DISTANCE * reach


@functools.cache
def bayer(size: int) -> np.ndarray:
    """The ordered-dither matrix of a power-of-two size: each cell's rank, so that every run of
    ranks is spread over the block."""
    if size == 1:
        return np.zeros((1, 1), int)
    half = bayer(size // 2)
    return np.block([[4 * half, 4 * half + 2], [4 * half + 3, 4 * half + 1]])


def sample_offset(frame: int, rt_scale: int) -> tuple[int, int]:
    """Where, in full-size texels from the one under its centre, each RT texel samples in the
    `frame`-th frame of a history: none in the first (so a history's first frame is a frame
    without one), then every texel of the RT texel's block once in each rt_scale^2 frames, in the
    ordered-dither order from there, so that the history gathers what one sample misses."""
    if rt_scale == 1:
        return (0, 0)
    ranks = bayer(rt_scale)
    centre = rt_scale // 2
    wanted = (ranks[centre, centre] + frame) % rt_scale ** 2
    y, x = np.argwhere(ranks == wanted)[0]
    return (int(x) - centre, int(y) - centre)


@dataclasses.dataclass
class History:
    """The view and parameters the history was made with (None after a reset), and how many
    frames it has gathered."""
    view: FrameView | None = None
    key: Params | None = None
    frames: int = 0

    def usable(self, view: FrameView, params: Params) -> bool:
        return (self.view is not None and self.key == history_key(params) and self.view.size == view.size
                and not is_cut(self.view, view))

    def start_frame(self, view: FrameView, params: Params) -> Sampling:
        """Begin a frame: drop the history where it is not usable for it (which starts the jitter
        over), and say where the frame samples."""
        if not (params.temporal_history > 0.0 and self.usable(view, params)):
            self.reset()
        if params.temporal_jitter == "off" or params.rt_scale == 1 or self.frames == 0:
            return CENTRES
        return Sampling(sample_offset(self.frames, params.rt_scale), jittered=True)

    def remember(self, view: FrameView, params: Params) -> None:
        self.view, self.key, self.frames = view, history_key(params), self.frames + 1

    def reset(self) -> None:
        self.view = self.key = None
        self.frames = 0


def every_pixel_on_its_sample(targets: SSPRTargets, shift: tuple[float, float]) -> bool:
    """Whether each history pixel lies on its texel's sample (a history at the RT's size, its grid
    unmoved): the shader then compiles with ON_SAMPLES, reads less, and needs no spread."""
    return targets.layout.history == targets.size and not any(shift)


class TemporalPass:
    shader_file = "sspr_temporal.comp"

    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, self.shader_file)

    def run(self, frame: FrameTargets, targets: SSPRTargets, params: Params, previous: FrameView | None,
            sampling: Sampling) -> None:
        """Blend into targets.blended and swap it with targets.history. With no previous view the
        blend is this frame's reflection alone."""
        shift = sampling.target_shift(targets.size, frame.size)
        on_samples = every_pixel_on_its_sample(targets, shift)
        # It reads no projection buffer and no source's sample: the layout compiles nothing in it.
        shader = self.shaders({"RECORD_REJECTION": int(targets.rejection is not None), "ON_SAMPLES": int(on_samples)})
        set_uniforms(shader, {
            "rt_size": targets.size,
            "history_weight": params.temporal_history if previous is not None else 0.0,
            "most_samples": params.temporal_history / (1.0 - params.temporal_history),
            "history_doubt": HISTORY_DOUBT, "target_shift": shift,
            **({} if on_samples else {"sample_spread": SAMPLE_SPREAD}),
        })
        targets.reflection.use(TextureUnit.REFLECTION)
        targets.history.use(TextureUnit.HISTORY)
        targets.history_samples.use(TextureUnit.HISTORY_SAMPLES)
        targets.motion.use(TextureUnit.MOTION)
        frame.depth.use(TextureUnit.SCENE_DEPTH)
        targets.blended.bind_to_image(ImageUnit.OUTPUT, read=False, write=True)
        targets.blended_samples.bind_to_image(ImageUnit.OUTPUT_THIRD, read=False, write=True)
        if targets.rejection is not None:
            targets.rejection.bind_to_image(ImageUnit.OUTPUT_EXTRA, read=False, write=True)
        TILES_LIST.run_over(shader, targets.history_tiles)
        targets.swap_history()
