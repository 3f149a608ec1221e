"""Screen Space Planar Reflection: Clear -> Sources -> Project -> (Pick) -> Tiles -> Shown ->
Resolve, at RT size ceil(W/s) x ceil(H/s), then Temporal with a history (temporal.py; Tiles again
before it for a history at the screen's size). Sources lists the RT texels whose sample reflects
something, and Project and Pick run over that list; Tiles lists the tiles near those Project wrote
into, and Shown runs over those and lists the texels that show a source, which Resolve runs over;
the temporal pass runs over the history's tiles near them (compute.py's lists: the passes run
only where there is work). Where the camera does not see the mirror, only Clear runs: nothing
reflects, and what it cleared is the frame's.

Like every reflection method (see passes/__init__.py), it takes the frame's colour and depth and
gives one texture: premultiplied RGBA in the main camera's screen space. `encoding` picks what
the projection buffer holds (glsl/sspr_hash.glsl; Pick runs for the exact encoding only) and
`projection_buffer` where it lives (an image or a storage buffer, glsl/sspr_projection.glsl).

Memory barriers follow from what each pass wrote and how the next one reads it; only shader
writes need them. Clear, and the emptying of each list, are the driver's own clears and a
buffer write from the CPU, which GL orders before later commands like any non-shader write, so
no pass needs a barrier after them. A pass that runs over a list reads it through storage loads
and its dispatch's group counts as an indirect command: compute.AFTER_LIST (SHADER_STORAGE and
COMMAND) follows each list's pass. Pick reads what Project's atomics wrote, and Shown what
Project's or Pick's did, through image or buffer loads, so each is preceded by the barrier for
that storage: SHADER_IMAGE_ACCESS for the image, SHADER_STORAGE for the buffer. The same
SHADER_IMAGE_ACCESS orders Project's image stores of its written tiles before the Tiles passes'
loads. After Resolve, the floor pass samples the reflection (TEXTURE_FETCH), and a dump's
read-back and the next frame's clears and list writes must see this frame's shader writes
(TEXTURE_UPDATE, BUFFER_UPDATE). The temporal pass samples Resolve's image writes, the reflection
and the motion (TEXTURE_FETCH, the same barrier); the floor pass and the next frame's temporal
pass sample its image writes (TEXTURE_FETCH again), and before it writes, the texture it writes
must be done with as the last frame's history (SHADER_IMAGE_ACCESS, which also orders earlier
reads before later image stores). After it the same bit orders its reads of the motion before the next
frame's Resolve stores there. The scene pass draws colour and depth through a framebuffer before
the passes sample them; GL orders framebuffer writes before later texture fetches, so that needs
no barrier.
"""

import moderngl
import numpy as np

from ...params import Params
from ...view import FrameView
from ..compute import AFTER_LIST
from ..targets import FrameTargets, remade
from .clear import ClearPass
from .pick import PickPass
from .project import ProjectPass, mirror_defines, mirror_uniforms
from .quads import QuadsPass
from .resolve import ResolvePass
from .shown import ShownPass
from .sources import SourcesPass
from .targets import (
    EMPTY_HASH,
    MARGIN_KEY,
    Layout,
    SSPRTargets,
    decode_exact_sources,
    decode_sources,
    rt_size,
    sample_stride,
    walk_reach,
)
from .temporal import History, TemporalPass, history_size
from .tiles import SHARED_REACH, SHOWN_REACH, TEMPORAL_REACH, TilesPass

__all__ = ["SSPR", "SSPRTargets", "decode_exact_sources", "decode_sources", "rt_size"]


class SSPR:
    name = "sspr"
    bench_settings = ({"rt_scale": 1}, {"rt_scale": 2}, {"rt_scale": 4}, {"rt_scale": 1, "silhouette_search": 0},
                      {"rt_scale": 1, "color_read": "sample"},
                      {"rt_scale": 1, "encoding": "exact"}, {"rt_scale": 2, "encoding": "exact"},
                      {"rt_scale": 2, "projection_buffer": "ssbo"}, {"rt_scale": 2, "temporal_history": 0.8})

    def __init__(self, ctx: moderngl.Context, scene_pass):  # reads colour and depth only, not the scene
        self.ctx = ctx
        self.clear = ClearPass()
        self.sources = SourcesPass(ctx)
        self.project = ProjectPass(ctx)
        self.pick = PickPass(ctx)
        self.quads = QuadsPass(ctx)  # the dump's only
        self.tiles = TilesPass(ctx)
        self.shown = ShownPass(ctx)
        self.resolve = ResolvePass(ctx)
        self.temporal = TemporalPass(ctx)
        self.history = History()
        self.record_rejection = False  # the viewer's view of where the history was rejected sets it
        self.targets: SSPRTargets | None = None
        self.projected: tuple | None = None  # the last frame's Project inputs, for the dump's quadrilaterals

    def run(self, frame: FrameTargets, view: FrameView, params: Params, timer) -> moderngl.Texture:
        size = rt_size(frame.size, params.rt_scale, params.encoding)
        keeps_history = params.temporal_history > 0.0
        layout = Layout(size, params.encoding, params.projection_buffer, sample_stride(size, frame.size),
                        walk_reach(params), history=history_size(params, size, frame.size) if keeps_history else None)
        targets = remade(self.targets, layout, lambda layout: SSPRTargets(self.ctx, layout),
                         made_for=lambda targets: targets.layout)
        if targets is not self.targets:
            self.history.reset()
        self.targets = targets
        targets.keep_rejection(keeps_history and self.record_rejection)
        sampling = self.history.start_frame(view, params)
        between_passes = moderngl.SHADER_IMAGE_ACCESS_BARRIER_BIT | (
            moderngl.SHADER_STORAGE_BARRIER_BIT if layout.storage == "ssbo" else 0)

        with timer.measure("sspr_clear"):
            self.clear.run(self.targets)
        self.projected = None
        previous = self.history.view
        if view.sees_mirror:
            defines = mirror_defines(params)
            uniforms = mirror_uniforms(view, params, layout, sampling)
            self.projected = (frame, defines, uniforms)
            with timer.measure("sspr_sources"):
                self.sources.run(frame, self.targets, uniforms)
            self.ctx.memory_barrier(AFTER_LIST)
            with timer.measure("sspr_project"):
                self.project.run(frame, self.targets, defines, uniforms)
            if layout.encoding == "exact":
                self.ctx.memory_barrier(between_passes)
                with timer.measure("sspr_pick"):
                    self.pick.run(frame, self.targets, defines, uniforms)
            self.ctx.memory_barrier(between_passes)
            with timer.measure("sspr_tiles"):
                # A history at the RT's size runs over these tiles too (tiles.py).
                self.tiles.run(self.targets, self.targets.shown_tiles, size,
                               SHARED_REACH if layout.history == size else SHOWN_REACH)
            self.ctx.memory_barrier(AFTER_LIST)
            with timer.measure("sspr_shown"):
                self.shown.run(self.targets, view)
            self.ctx.memory_barrier(AFTER_LIST)
            with timer.measure("sspr_resolve"):
                self.resolve.run(frame, self.targets, params, view, uniforms, sampling, previous)
        # With a history, the temporal pass's image stores also overwrite the texture the last
        # frame's passes sampled.
        self.ctx.memory_barrier(moderngl.TEXTURE_FETCH_BARRIER_BIT | moderngl.TEXTURE_UPDATE_BARRIER_BIT
                                | moderngl.BUFFER_UPDATE_BARRIER_BIT
                                | (moderngl.SHADER_IMAGE_ACCESS_BARRIER_BIT if keeps_history else 0))
        if not keeps_history:
            return self.targets.reflection
        with timer.measure("sspr_temporal"):
            if view.sees_mirror:
                if layout.screen_history:  # its own tiles
                    self.tiles.run(self.targets, self.targets.screen_tiles, layout.history, TEMPORAL_REACH,
                                   sampling.target_shift(size, frame.size))
                    self.ctx.memory_barrier(AFTER_LIST)
                self.temporal.run(frame, self.targets, params, previous, sampling)
            else:
                self.targets.swap_history()  # Clear made the blend: nothing reflects
        self.ctx.memory_barrier(moderngl.TEXTURE_FETCH_BARRIER_BIT | moderngl.TEXTURE_UPDATE_BARRIER_BIT
                                | moderngl.SHADER_IMAGE_ACCESS_BARRIER_BIT)
        self.history.remember(view, params)
        # Without a history the blend is Resolve's reflection itself: show that, bit for bit.
        return self.targets.history if previous is not None else self.targets.reflection

    def reset_history(self) -> None:
        self.history.reset()  # its textures stay: the next frame only seeds them

    def release_targets(self):
        if self.targets is not None:
            self.targets.release()
            self.targets = None
        self.history.reset()

    def dump(self) -> dict[str, np.ndarray]:
        layers = self.targets.read_projection()
        quads = {}
        if self.projected is not None:
            frame, defines, uniforms = self.projected
            quads = {**self.targets.read_lists(), **self.quads.read(frame, self.targets, defines, uniforms)}
        reached = layers[0] != EMPTY_HASH
        margin = reached & (layers[0] >= MARGIN_KEY)  # won by a source's margin (glsl/sspr_hash.glsl)
        if self.targets.layout.encoding == "seed":
            return {"hash": layers[0], "source": decode_sources(layers[0]), "margin": margin, **quads}
        heights = (layers[0] & ~np.uint32(MARGIN_KEY)).view(np.float32)
        heights[~reached] = -1.0  # as "source" is -1 there: nothing reached the texel
        return {"height": heights, "source": decode_exact_sources(layers[1]), "margin": margin, **quads}
