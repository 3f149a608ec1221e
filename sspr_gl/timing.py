"""Per-pass timing, with the clock that is right for the device.

- A GPU: GL_TIME_ELAPSED queries around each pass, a ring of them per pass, each read back a few
  frames after it was issued, so timing does not stall the pipeline.
- A software rasterizer (Mesa llvmpipe): it runs compute synchronously and its time-elapsed
  queries read 0 for compute, so a pass is timed as wall time around it with glFinish on both
  sides.

Every timer keeps each pass's time for every frame it saw; `medians()` is what reports use, and
every report also names the timer's `clock`.
"""

from __future__ import annotations

import statistics
import time
from collections import defaultdict
from contextlib import contextmanager

import moderngl

from .gl.context import is_software_renderer


class WallTimer:
    clock = "wall time around each pass with glFinish (software renderer: GPU queries read 0 for compute)"

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.samples_ms: dict[str, list[float]] = defaultdict(list)

    @contextmanager
    def measure(self, name: str):
        self.ctx.finish()
        start = time.perf_counter()
        yield
        self.ctx.finish()
        self.samples_ms[name].append((time.perf_counter() - start) * 1000.0)

    def end_frame(self):
        pass

    def medians(self) -> dict[str, float]:
        return {name: statistics.median(values) for name, values in self.samples_ms.items()}


class QueryTimer:
    clock = "GL_TIME_ELAPSED queries, a ring per pass read frames later"
    RING = 4

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.frame = 0
        self.queries: dict[str, list[moderngl.Query]] = {}
        self.pending: list[tuple[str, moderngl.Query]] = []
        self.samples_ms: dict[str, list[float]] = defaultdict(list)

    @contextmanager
    def measure(self, name: str):
        if name not in self.queries:  # made on a pass's first frame, then reused round the ring
            self.queries[name] = [self.ctx.query(time=True) for _ in range(self.RING)]
        query = self.queries[name][self.frame % self.RING]
        with query:
            yield
        self.pending.append((name, query))

    def end_frame(self):
        self.frame += 1
        reused = {id(ring[self.frame % self.RING]) for ring in self.queries.values()}
        self._read(lambda query: id(query) in reused)  # issued RING - 1 frames ago: done by now

    def _read(self, which):
        still = []
        for name, query in self.pending:
            if which(query):
                self.samples_ms[name].append(query.elapsed / 1e6)
            else:
                still.append((name, query))
        self.pending = still

    def medians(self) -> dict[str, float]:
        self._read(lambda query: True)
        return {name: statistics.median(values) for name, values in self.samples_ms.items()}


class NoTimer:
    """For the frames nobody times: no glFinish, no queries."""

    @contextmanager
    def measure(self, name: str):
        yield

    def end_frame(self):
        pass


def timer_for(ctx: moderngl.Context) -> WallTimer | QueryTimer:
    return WallTimer(ctx) if is_software_renderer(ctx) else QueryTimer(ctx)
