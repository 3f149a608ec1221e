"""Screen Space Planar Reflection: Clear -> Project -> Resolve, at RT size ceil(W/s) x ceil(H/s).

Like every reflection method (see passes/__init__.py), it takes the frame's colour and depth and
gives one texture: premultiplied RGBA in the main camera's screen space.

Memory barriers follow from what each pass wrote and how the next one reads it:
- Clear imageStores both images; Project's atomics must see projection's clear value and
  Resolve's stores must land after reflection's: SHADER_IMAGE_ACCESS before Project.
- Project's atomics -> Resolve's imageLoad of projection: SHADER_IMAGE_ACCESS.
- Resolve's imageStore -> the floor pass samples reflection (TEXTURE_FETCH); a dump reads both
  images back (TEXTURE_UPDATE).
The scene pass draws colour and depth through a framebuffer before Project and Resolve sample
them; GL orders framebuffer writes before later texture fetches, so that needs no barrier.
"""

import moderngl
import numpy as np

from ...gl.readback import read_uint
from ...params import Params
from ...view import FrameView
from ..targets import FrameTargets, remade
from .clear import ClearPass
from .project import ProjectPass
from .resolve import ResolvePass
from .targets import SSPRTargets, decode_sources, rt_size

__all__ = ["SSPR", "SSPRTargets", "decode_sources", "rt_size"]


class SSPR:
    name = "sspr"
    bench_settings = ({"rt_scale": 1}, {"rt_scale": 2}, {"rt_scale": 4})

    def __init__(self, ctx: moderngl.Context, scene_pass):  # reads colour and depth only, not the scene
        self.ctx = ctx
        self.clear = ClearPass(ctx)
        self.project = ProjectPass(ctx)
        self.resolve = ResolvePass(ctx)
        self.targets: SSPRTargets | None = None

    def run(self, frame: FrameTargets, view: FrameView, params: Params, timer) -> moderngl.Texture:
        self.targets = remade(self.targets, rt_size(frame.size, params.rt_scale),
                              lambda size: SSPRTargets(self.ctx, size))
        with timer.measure("sspr_clear"):
            self.clear.run(self.targets)
        self.ctx.memory_barrier(moderngl.SHADER_IMAGE_ACCESS_BARRIER_BIT)
        with timer.measure("sspr_project"):
            self.project.run(frame, self.targets, view, params)
        self.ctx.memory_barrier(moderngl.SHADER_IMAGE_ACCESS_BARRIER_BIT)
        with timer.measure("sspr_resolve"):
            self.resolve.run(frame, self.targets)
        self.ctx.memory_barrier(moderngl.TEXTURE_FETCH_BARRIER_BIT | moderngl.TEXTURE_UPDATE_BARRIER_BIT)
        return self.targets.reflection

    def dump(self) -> dict[str, np.ndarray]:
        hashes = read_uint(self.targets.projection)
        return {"hash": hashes, "source": decode_sources(hashes)}
