"""The viewer's display modes: one frame drawn by the Renderer, then the chosen texture shown in
a framebuffer (the window's, or an offscreen one) through a full-screen triangle.

Reads: the Renderer's FrameTargets (final image), the method's reflection, the SSPR projection
       buffer (decoded by glsl/viewer_hash.frag), and for the reference modes the planar final.
Writes: the whole of the given framebuffer.

Modes (state.DISPLAY_MODES): the final image; the reflection alone (unpremultiplied: with a
temporal history, the history itself); the decoded hash; where the history was rejected (red: how
much of it the clamp cut away, full red where something shows and no history was used); and,
drawn only while one of them is on, the planar reference, the error heat map against it (per
pixel on the GPU: tools/metrics.py's FLIP is far too slow per frame), the split screen,
the ceiling (the best any screen-space method could show from this frame's colour) and the
ceiling's own error against the reference: what no screen-space method can get right. Where the
method's error view is bright and the ceiling's is dark, the method is at fault.
"""

from __future__ import annotations

import moderngl

from ..frame import Renderer
from ..gl import shaders
from ..gl.bindings import TextureUnit
from ..gl.uniforms import set_uniforms
from ..passes.sspr import SSPRTargets
from ..passes.targets import remade
from ..timing import NoTimer
from ..tools.ceiling import CeilingReflection
from .state import NEEDS_CEILING, NEEDS_REFERENCE, ViewerState

SHOW = {"image": 0, "unpremultiply": 1, "split": 2, "error": 3}  # glsl/viewer_show.frag
ERROR_FULL_SCALE = 0.25  # RGB distance (0 .. 1) at the top of the heat map's ramp
CEILING_FILTER = "nearest"  # the metrics report the better of the two; nearest is, nearly always


def release_held(texture: moderngl.Texture | None) -> None:
    """Release `texture` if there is one; the caller then holds None."""
    if texture is not None:
        texture.release()


def sspr_targets(renderer: Renderer) -> SSPRTargets:
    """The SSPR's targets of the last frame, projection buffer and its layout: the one place that
    knows where they live."""
    return renderer.method("sspr").targets


class Display:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.show_program = shaders.program(ctx, "viewer_quad.vert", "viewer_show.frag")
        set_uniforms(self.show_program, {"error_full_scale": ERROR_FULL_SCALE})
        self.show_triangle = ctx.vertex_array(self.show_program, [])
        self.hash_triangles = {}  # per encoding and storage, each made on first use
        self.reference: moderngl.Texture | None = None  # the planar final image, made on first use
        self.ceiling: moderngl.Texture | None = None    # the ceiling's final image, made on first use
        self.ceiling_method: CeilingReflection | None = None  # for the renderer shown last

    def draw(self, renderer: Renderer, state: ViewerState, framebuffer: moderngl.Framebuffer, timer):
        """Render the frame at the framebuffer's size and show the state's display mode in it."""
        size = framebuffer.size
        mode = state.shown_mode
        renderer.keep_only_methods({state.params.method, *(["planar"] if mode in NEEDS_REFERENCE else [])})
        if state.params.method == "sspr":
            renderer.method("sspr").record_rejection = mode == "rejection"  # its r8 target only while shown
        if mode in NEEDS_REFERENCE:
            renderer.draw(size, state.params.replace(method="planar"), state.camera, timer=NoTimer())
            self.reference = remade(self.reference, size, lambda size: self.ctx.texture(size, 4))
            self.ctx.copy_framebuffer(self.reference, renderer.targets.framebuffer)
        else:
            release_held(self.reference)
            self.reference = None
        if mode in NEEDS_CEILING:
            renderer.draw(size, state.params, state.camera, timer=NoTimer(), method=self._ceiling_of(renderer))
            self.ceiling = remade(self.ceiling, size, lambda size: self.ctx.texture(size, 4))
            self.ctx.copy_framebuffer(self.ceiling, renderer.targets.framebuffer)
        else:
            self._release_ceiling()
        renderer.draw(size, state.params, state.camera, timer=timer)
        final = renderer.targets.color

        framebuffer.use()
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        if mode == "hash":
            self._draw_hash(sspr_targets(renderer), size)
            return
        image, other, show = {
            "final": (final, None, "image"),
            "reflection": (renderer.reflection, None, "unpremultiply"),
            "rejection": (sspr_targets(renderer).rejection if mode == "rejection" else None, None, "image"),
            "reference": (self.reference, None, "image"),
            "error": (final, self.reference, "error"),
            "split": (final, self.reference, "split"),
            "ceiling": (self.ceiling, None, "image"),
            "ceiling_error": (self.ceiling, self.reference, "error"),
        }[mode]
        image.use(TextureUnit.SHOWN)
        if other is not None:
            other.use(TextureUnit.SHOWN_OTHER)
        set_uniforms(self.show_program, {"show": SHOW[show], "viewport_size": size})
        self.show_triangle.render(moderngl.TRIANGLES, vertices=3)

    def _ceiling_of(self, renderer: Renderer) -> CeilingReflection:
        if self.ceiling_method is None or self.ceiling_method.mirror.scene_pass is not renderer.scene_pass:
            self._release_ceiling()  # another scene's
            self.ceiling_method = CeilingReflection(self.ctx, renderer.scene_pass, CEILING_FILTER)
        return self.ceiling_method

    def _release_ceiling(self) -> None:
        """Out of the ceiling views the ceiling holds no memory (its shaders stay, as a method's do)."""
        if self.ceiling_method is not None:
            self.ceiling_method.release_targets()
        release_held(self.ceiling)
        self.ceiling = None

    def _draw_hash(self, targets: SSPRTargets, size: tuple[int, int]):
        layout = targets.layout
        variant = tuple(layout.projection_defines().values())
        if variant not in self.hash_triangles:
            program = shaders.program(self.ctx, "viewer_quad.vert", "viewer_hash.frag", layout.projection_defines())
            self.hash_triangles[variant] = self.ctx.vertex_array(program, [])
        triangle = self.hash_triangles[variant]
        set_uniforms(triangle.program, {"viewport_size": size, "rt_size": layout.size})
        targets.bind_projection()
        # The SSPR passes wrote it with image or buffer atomics; this reads it with loads.
        self.ctx.memory_barrier(moderngl.SHADER_IMAGE_ACCESS_BARRIER_BIT | moderngl.SHADER_STORAGE_BARRIER_BIT)
        triangle.render(moderngl.TRIANGLES, vertices=3)
