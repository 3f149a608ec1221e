"""The contract every reflection method keeps.

A reflection method takes the frame's colour and depth (and the scene pass, if it re-draws the
scene) and gives one texture: premultiplied RGBA in the main camera's screen space, alpha = how
much reflection is there. The floor pass, the dump, the metrics and the bench treat them alike,
so a new method is one new module and one entry in passes.REFLECTION_METHODS.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Protocol, runtime_checkable

import moderngl
import numpy as np

if TYPE_CHECKING:
    from ..params import Params
    from ..timing import Timer
    from ..view import FrameView
    from .scene_pass import ScenePass
    from .targets import FrameTargets


@runtime_checkable
class ReflectionMethod(Protocol):
    name: ClassVar[str]                        # its `method` parameter value
    bench_settings: ClassVar[tuple[dict, ...]]  # the parameter changes `sspr bench` measures it at

    def __init__(self, ctx: moderngl.Context, scene_pass: ScenePass): ...

    def run(self, frame: FrameTargets, view: FrameView, params: Params, timer: Timer) -> moderngl.Texture:
        """Make this frame's reflection; each pass inside `timer.measure` under its own name."""

    def dump(self) -> dict[str, np.ndarray]:
        """Its own arrays of the last frame, for buffers.npz."""

    def release_targets(self) -> None:
        """Free its GPU memory until it runs again (its shaders stay), and forget its history."""

    def reset_history(self) -> None:
        """Forget what earlier frames left it (a temporal history), so that its next frame is as
        a first frame would be."""
