"""Per-pass timing, with the clock that is right for the device.

- A GPU: GL_TIME_ELAPSED queries around each pass, a ring of them per pass, each read back a few
  frames after it was issued, so timing does not stall the pipeline.
- A software rasterizer (Mesa llvmpipe): it runs compute synchronously and its time-elapsed
  queries read 0 for compute, so a pass is timed as wall time around it with glFinish on both
  sides.

Every timer keeps each pass's time for every frame it saw; `medians()` is what reports use, and
every report also names the timer's `clock`. `time_frames` is how the bench and the tuner time a
setting.
"""

from __future__ import annotations

import contextlib
import cProfile
import gc
import pstats
import statistics
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import moderngl

from .gl import raw
from .gl.context import is_software_renderer

if TYPE_CHECKING:
    from .frame import Renderer
    from .params import Params
    from .scene import Camera


# The passes every frame has, whatever its reflection method; every other pass a timer sees is the
# method's.
FRAME_PASSES = ("scene", "floor")


@runtime_checkable
class Timer(Protocol):
    """What a frame is timed with: each pass runs inside `measure(name)`, and `end_frame` follows
    every frame."""
    clock: str  # what the times are, in words, for every report that shows them

    def measure(self, name: str) -> contextlib.AbstractContextManager[None]: ...

    def end_frame(self) -> None: ...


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
    clock = "not timed"

    @contextmanager
    def measure(self, name: str) -> Iterator[None]:
        yield

    def end_frame(self):
        pass


def timer_for(ctx: moderngl.Context) -> WallTimer | QueryTimer:
    return WallTimer(ctx) if is_software_renderer(ctx) else QueryTimer(ctx)


def time_frames(renderer: Renderer, size: tuple[int, int], params: Params, warmup: int, runs: int,
                camera: Camera | None = None, beside: dict[str, Callable[[], None]] | None = None) -> dict:
    """Median per-pass times of `runs` frames after `warmup` untimed ones; the reflection method's
    share of them, and the whole frame's. Each of `beside` (name -> a call) runs after every
    frame and is timed on its own, so that it and the frame are timed under the same load."""
    timer, beside_timer = timer_for(renderer.ctx), timer_for(renderer.ctx)
    for run in range(warmup + runs):
        timed = run >= warmup
        renderer.draw(size, params, camera, timer=timer if timed else None)
        for name, call in (beside or {}).items():
            with beside_timer.measure(name) if timed else contextlib.nullcontext():
                call()
        beside_timer.end_frame()
    passes = timer.medians()
    return {
        "passes_ms": passes,
        "reflection_ms": sum(ms for name, ms in passes.items() if name not in FRAME_PASSES),
        "frame_ms": sum(passes.values()),
        **({"beside_ms": beside_timer.medians()} if beside else {}),
    }


# What a frame may call in moderngl that makes a GPU object (a texture, a buffer, a compiled
# shader...): none should run once a renderer is warm.
GL_OBJECT_MAKERS = frozenset({"texture", "texture_array", "depth_texture", "texture_cube", "texture3d",
                              "buffer", "renderbuffer", "depth_renderbuffer", "framebuffer", "vertex_array",
                              "simple_vertex_array", "program", "compute_shader", "query", "sampler"})
SHADER_COMPILERS = frozenset({"program", "compute_shader"})


def cpu_side_per_frame(draw, frames: int) -> dict:
    """The Python work of `frames` calls of `draw` (warm frames, no timer), under cProfile.

    Every call into moderngl's C extension (module `mgl`: uniform writes, binds, dispatches,
    draws) and every raw GL call (gl/raw.py: the driver's clears) is counted as GL time: on a
    software renderer the GPU work runs inside those calls and cannot be told apart from the
    driver's own CPU cost, so it is all left out. What is left, the time spent in Python frames
    and in other C calls (numpy), is the per-frame CPU cost of the renderer's own code; the
    profiler's overhead makes it an upper bound, and so do the software renderer's threads where
    they share the CPU with it. Also counts the function calls per frame (which no contention
    changes: the same at every size when no Python work scales with pixels) and the moderngl
    calls that make a GPU object or compile a shader. The garbage collector is run before and held
    off during the frames: a collection inside them runs the finalizers of whatever earlier code
    left behind (moderngl's objects release themselves in Python), which is not this frame's work
    and would make the count differ from run to run."""
    gc.collect()
    collecting = gc.isenabled()
    gc.disable()
    profile = cProfile.Profile()
    profile.enable()
    try:
        for _ in range(frames):
            draw()
    finally:
        profile.disable()
        if collecting:
            gc.enable()
    total_s = gl_s = 0.0
    calls_made = made = compiled = 0
    for (file, _, function), (_, calls, own_s, _, _) in pstats.Stats(profile).stats.items():
        total_s += own_s
        calls_made += calls
        if file == "~" and "'mgl." in function or file == raw.__file__:
            gl_s += own_s
        elif file.endswith(("moderngl/__init__.py", "moderngl\\__init__.py")) and function in GL_OBJECT_MAKERS:
            made += calls
            compiled += calls if function in SHADER_COMPILERS else 0
    return {"frames": frames, "python_ms": (total_s - gl_s) * 1000.0 / frames, "gl_calls_ms": gl_s * 1000.0 / frames,
            "calls_per_frame": calls_made / frames, "gl_objects_made": made, "shaders_compiled": compiled}
