"""Per-pass timing.

On a software rasterizer (Mesa llvmpipe) compute runs synchronously and time-elapsed queries read
0 for it, so a pass is timed as wall time around it plus ctx.finish(). The clock used is
recorded with the times, so a report always says what it measured.
"""

from __future__ import annotations

import time
from contextlib import contextmanager

import moderngl


class PassTimer:
    clock = "wall time around each pass with glFinish"

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.times_ms: dict[str, float] = {}

    @contextmanager
    def measure(self, name: str):
        self.ctx.finish()
        start = time.perf_counter()
        yield
        self.ctx.finish()
        self.times_ms[name] = (time.perf_counter() - start) * 1000.0


class NoTimer:
    """For the frames nobody times: no glFinish, so the GPU is never stalled."""

    @property
    def times_ms(self) -> dict[str, float]:
        return {}

    @contextmanager
    def measure(self, name: str):
        yield
