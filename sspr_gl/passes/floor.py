"""Floor pass: the reflective floor with the SSPR_Bump material (glsl/floor.vert, floor.frag).

Reads: a reflection texture (premultiplied RGBA in screen space, from any reflection method);
       the noise texture; the SSPR_Bump parameters and FinalColor.
Writes: the floor into targets.framebuffer, depth-tested against the scene. After it,
        targets.color is the final image.
"""

import moderngl
import numpy as np

from .. import textures
from ..gl import shaders
from ..gl.bindings import TextureUnit
from ..gl.context import upload_matrix
from ..gl.uniforms import set_uniforms
from ..params import Params
from ..scene import Scene
from ..view import FrameView
from .scene_pass import light_uniforms
from .targets import FrameTargets


def load_noise(ctx: moderngl.Context, path) -> moderngl.Texture:
    """A tiling RGBA8 texture from an image file; only its R and G channels are used."""
    pixels = textures.read_rgba(path, "noise_texture")
    texture = ctx.texture(pixels.shape[1::-1], 4, np.ascontiguousarray(pixels[::-1]).tobytes())
    texture.build_mipmaps()
    texture.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    return texture


# The parameters only this pass reads: what it composites, not what the reflection holds.
FLOOR_PARAMS = ("noise_texture", "noise_intensity", "sspr_intensity", "final_color")


class FloorPass:
    def __init__(self, ctx: moderngl.Context, scene: Scene):
        self.ctx = ctx
        self.program = shaders.program(ctx, "floor.vert", "floor.frag")
        set_uniforms(self.program, {**light_uniforms(scene), "floor_height": scene.floor.height,
                                    "floor_extent": scene.floor.extent, "floor_color": scene.floor.color,
                                    "noise_tile": scene.floor.noise_tile})
        self.vertex_array = ctx.vertex_array(self.program, [])
        self.noise_name = None
        self.noise: moderngl.Texture | None = None

    def _use_noise(self, params: Params):
        # Compared by name, so that a frame looks nothing up on disk unless the name changed.
        if params.noise_texture != self.noise_name:
            noise = load_noise(self.ctx, params.noise_texture_path())  # first: a bad file keeps the old
            if self.noise is not None:
                self.noise.release()
            self.noise, self.noise_name = noise, params.noise_texture

    def run(self, targets: FrameTargets, view: FrameView, reflection: moderngl.Texture, params: Params):
        self._use_noise(params)
        set_uniforms(self.program, {
            "clip_from_world": upload_matrix(view.clip_from_world),
            "viewport_size": targets.size,
            "noise_intensity": params.noise_intensity,
            "sspr_intensity": params.sspr_intensity,
            "final_color": params.final_color,
        })
        reflection.use(TextureUnit.REFLECTION)
        self.noise.use(TextureUnit.NOISE)
        targets.framebuffer.use()
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        self.vertex_array.render(moderngl.TRIANGLE_STRIP, vertices=4)
