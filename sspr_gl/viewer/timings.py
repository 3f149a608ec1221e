"""Rolling per-pass and frame times for the viewer's plot.

Reads: the frame timer's samples (timing.py: wall time with glFinish on software renderers, GPU
       queries elsewhere, as timing.timer_for picks) and the time between frames.
Writes: nothing on the GPU; it takes the timer's samples as they come, so the timer keeps none.
"""

from __future__ import annotations

from collections import deque

import numpy as np

HISTORY_FRAMES = 240


class TimingHistory:
    def __init__(self, timer):
        self.timer = timer
        self.passes: dict[str, deque] = {}
        self.frame_ms: deque = deque(maxlen=HISTORY_FRAMES)

    @property
    def clock(self) -> str:
        return self.timer.clock

    def take(self, frame_ms: float | None):
        """After each frame: the frame's time (None for the first) and the timer's new samples."""
        if frame_ms is not None:
            self.frame_ms.append(frame_ms)
        for name, samples in self.timer.samples_ms.items():
            self.passes.setdefault(name, deque(maxlen=HISTORY_FRAMES)).extend(samples)
            samples.clear()

    def series(self) -> dict[str, np.ndarray]:
        """Each pass's times and the frame time, oldest first, in ms."""
        lines = {name: np.array(values, np.float64) for name, values in self.passes.items()}
        lines["frame"] = np.array(self.frame_ms, np.float64)
        return lines
