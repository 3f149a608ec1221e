"""Scene pass: rasterizes the objects (not the floor) into the full-size colour and depth.

Reads: the scene's objects, uploaded once as one vertex buffer in world space.
Writes: targets.color (RGBA8) and targets.depth (24-bit), cleared to the background first.
The floor is left out on purpose: the SSPR passes must see what stands on it, not the floor
itself, as in the seed, where the reflective surface is drawn after the reflection is made.
"""

import moderngl
import numpy as np

from ..gl import shaders
from ..gl.context import upload_matrix
from ..scene import Scene
from ..view import FrameView
from .targets import FrameTargets


def bake(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """One interleaved float32 array (position, normal, colour) and one uint32 index array for
    every object. Vertices are split at edges sharper than 30 degrees (trimesh's smooth_shaded),
    so a box has flat faces and a sphere a smooth one."""
    vertices, indices, offset = [], [], 0
    for obj in scene.objects:
        mesh = obj.mesh.smooth_shaded
        color = np.broadcast_to(np.asarray(obj.color, "f4"), (len(mesh.vertices), 3))
        vertices.append(np.hstack([mesh.vertices, mesh.vertex_normals, color]).astype("f4"))
        indices.append(mesh.faces.astype("u4") + offset)
        offset += len(mesh.vertices)
    if not vertices:
        return np.zeros((0, 9), "f4"), np.zeros((0, 3), "u4")
    return np.concatenate(vertices), np.concatenate(indices)


def set_light(program: moderngl.Program, scene: Scene):
    program["light_direction"].value = scene.light.direction
    program["light_color"].value = scene.light.color
    program["ambient"].value = scene.light.ambient


class ScenePass:
    def __init__(self, ctx: moderngl.Context, scene: Scene):
        self.ctx = ctx
        self.scene = scene
        self.program = shaders.program(ctx, "scene.vert", "scene.frag")
        set_light(self.program, scene)
        vertices, indices = bake(scene)
        self.vertex_array = None
        if len(indices):
            self.vertex_array = ctx.vertex_array(
                self.program,
                [(ctx.buffer(vertices), "3f 3f 3f", "in_position", "in_normal", "in_color")],
                index_buffer=ctx.buffer(indices), index_element_size=4)

    def run(self, targets: FrameTargets, view: FrameView):
        targets.framebuffer.use()
        targets.framebuffer.clear(*self.scene.background, 1.0, depth=1.0)
        if self.vertex_array is None:
            return
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        self.program["view_proj"].write(upload_matrix(view.view_proj))
        self.vertex_array.render(moderngl.TRIANGLES)
