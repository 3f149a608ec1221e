"""Dear ImGui's draw data, drawn with moderngl (glsl/imgui.vert, imgui.frag).

Reads: imgui's draw data after imgui.render(), and its texture requests (imgui 1.92: the backend
       creates, updates and destroys the textures imgui asks for, the font atlas among them).
Writes: the UI, alpha-blended, into any framebuffer: the window's, or an offscreen one in tests.

It makes its GPU objects once (one program, one vertex and one index buffer that grow in place,
one vertex array), and textures only when imgui asks, so a frame makes none.
"""

from __future__ import annotations

import ctypes

import moderngl
import numpy as np
from imgui_bundle import imgui

from ..gl import shaders
from ..gl.bindings import TextureUnit
from ..gl.context import upload_matrix
from ..gl.uniforms import set_uniforms

INDEX_TYPE_SIZES = (2, 4)


class ImguiRenderer:
    def __init__(self, ctx: moderngl.Context):
        if imgui.INDEX_SIZE not in INDEX_TYPE_SIZES:
            raise RuntimeError(f"imgui index size {imgui.INDEX_SIZE} is not 2 or 4")
        self.ctx = ctx
        self.program = shaders.program(ctx, "imgui.vert", "imgui.frag")
        self.vertices = ctx.buffer(reserve=1 << 16, dynamic=True)
        self.indices = ctx.buffer(reserve=1 << 16, dynamic=True)
        # ImDrawVert: position (2 floats), uv (2 floats), colour (4 normalized bytes).
        self.vertex_array = ctx.vertex_array(
            self.program, [(self.vertices, "2f 2f 4f1", "in_position", "in_uv", "in_color")],
            index_buffer=self.indices, index_element_size=imgui.INDEX_SIZE)
        self.textures: dict[int, moderngl.Texture] = {}  # by GL name, which imgui keeps as its id
        imgui.get_io().backend_flags |= imgui.BackendFlags_.renderer_has_textures
        platform = imgui.get_platform_io()
        platform.renderer_texture_max_width = platform.renderer_texture_max_height = \
            ctx.info["GL_MAX_TEXTURE_SIZE"]

    def render(self, draw_data: imgui.ImDrawData, framebuffer: moderngl.Framebuffer):
        for texture in imgui.get_platform_io().textures:
            if texture.status != imgui.ImTextureStatus.ok:
                self._update_texture(texture)
        width, height = framebuffer.size
        if width == 0 or height == 0:
            return
        left, top = draw_data.display_pos
        display_w, display_h = draw_data.display_size
        scale_x, scale_y = width / display_w, height / display_h

        framebuffer.use()
        ctx = self.ctx
        ctx.enable_only(moderngl.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD
        ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA, moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)
        set_uniforms(self.program, {"projection": upload_matrix(ortho(left, top, display_w, display_h))})
        for draw_list in draw_data.cmd_lists:
            self._upload(self.vertices, draw_list.vtx_buffer.data_address(),
                         draw_list.vtx_buffer.size() * imgui.VERTEX_SIZE)
            self._upload(self.indices, draw_list.idx_buffer.data_address(),
                         draw_list.idx_buffer.size() * imgui.INDEX_SIZE)
            for command in draw_list.cmd_buffer:
                x0, y0, x1, y1 = command.clip_rect
                x0, x1 = max((x0 - left) * scale_x, 0), min((x1 - left) * scale_x, width)
                y0, y1 = max((y0 - top) * scale_y, 0), min((y1 - top) * scale_y, height)
                if x1 <= x0 or y1 <= y0 or command.elem_count == 0:
                    continue
                # imgui's clip rectangles count from the top; GL's scissor from the bottom.
                framebuffer.scissor = (int(x0), int(height - y1), int(x1 - x0), int(y1 - y0))
                self.textures[command.tex_ref.get_tex_id()].use(TextureUnit.UI)
                self.vertex_array.render(moderngl.TRIANGLES, vertices=command.elem_count,
                                         first=command.idx_offset)
        framebuffer.scissor = None
        ctx.disable(moderngl.BLEND)

    @staticmethod
    def _upload(buffer: moderngl.Buffer, address: int, size: int):
        if size > buffer.size:
            buffer.orphan(max(size, 2 * buffer.size))  # the same GL buffer, grown
        buffer.write(ctypes.string_at(address, size))

    def _update_texture(self, data: imgui.ImTextureData):
        status = data.status
        if status == imgui.ImTextureStatus.want_create:
            pixels = data.get_pixels_array()
            texture = self.ctx.texture((data.width, data.height), 4, pixels.tobytes())
            texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
            texture.repeat_x = texture.repeat_y = False
            self.textures[texture.glo] = texture
            data.set_tex_id(texture.glo)
            data.set_status(imgui.ImTextureStatus.ok)
        elif status == imgui.ImTextureStatus.want_updates:
            texture = self.textures[data.get_tex_id()]
            pixels = np.asarray(data.get_pixels_array()).reshape(data.height, data.width, 4)
            for rect in data.updates:
                block = np.ascontiguousarray(pixels[rect.y:rect.y + rect.h, rect.x:rect.x + rect.w])
                texture.write(block.tobytes(), viewport=(rect.x, rect.y, rect.w, rect.h))
            data.set_status(imgui.ImTextureStatus.ok)
        elif status == imgui.ImTextureStatus.want_destroy and data.unused_frames > 0:
            self.textures.pop(data.get_tex_id()).release()
            data.set_tex_id(0)
            data.set_status(imgui.ImTextureStatus.destroyed)

    def release(self):
        for texture in self.textures.values():
            texture.release()
        for resource in (self.vertex_array, self.vertices, self.indices, self.program):
            resource.release()


def ortho(left: float, top: float, width: float, height: float) -> np.ndarray:
    """Display pixels (x right, y down from `top`) -> clip space, for column vectors."""
    matrix = np.eye(4)
    matrix[0, 0], matrix[1, 1], matrix[2, 2] = 2.0 / width, -2.0 / height, -1.0
    matrix[0, 3] = -1.0 - 2.0 * left / width
    matrix[1, 3] = 1.0 + 2.0 * top / height
    return matrix
