"""The passes of a frame, one module each, and the reflection methods.

A reflection method takes the frame's colour and depth (and the scene pass, if it re-draws the
scene) and gives one texture: premultiplied RGBA in the main camera's screen space, alpha = how
much reflection is there. The floor pass, the dump, the metrics and the bench treat them alike,
so a new method is one new module and one entry here. Each is made as Method(ctx, scene_pass)
and has `run(frame_targets, view, params, timer) -> texture`, `dump() -> dict` (its own arrays
for buffers.npz), `release_targets()` (its memory, until it runs again; its shaders stay) and
`bench_settings` (the parameter changes the bench measures it at).
"""

from .planar import PlanarReflection
from .ssr import ScreenSpaceRayMarch
from .sspr import SSPR

REFLECTION_METHODS = {method.name: method for method in (SSPR, PlanarReflection, ScreenSpaceRayMarch)}
