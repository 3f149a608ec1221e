"""Scene pass: rasterizes the objects (not the floor) into the full-size colour and depth.

Reads: the scene's objects, uploaded once as one vertex buffer in world space.
Writes: targets.color (RGBA8) and targets.depth (reversed-Z float), cleared to the background first.
The floor is left out on purpose: the SSPR passes must see what stands on it, not the floor
itself, as in the seed, where the reflective surface is drawn after the reflection is made.
The planar reference draws the same buffers again through `draw`, mirrored and clipped.
"""

import moderngl
import numpy as np

from ..gl import shaders
from ..gl.context import upload_matrix
from ..gl.depth import BACKGROUND_DEPTH
from ..gl.uniforms import set_uniforms
from ..scene import Scene
from ..view import FrameView
from .targets import FrameTargets

GL_CLIP_DISTANCE0 = 0x3000  # moderngl has no name for it


def scene_origin(scene: Scene) -> np.ndarray:
    """Where the vertices are stored from: the centre of the objects' bounds (float64). Stored
    from the world origin, a scene far from it (y = 10^5) keeps its vertices to float32's 2^-7
    units there, and transforming them in float32 cancels a translation as large: its depth came
    out noisy by a hundredth of a unit, which SSPR reads as steps between neighbours."""
    if not scene.objects:
        return np.zeros(3)
    bounds = np.array([obj.mesh.bounds for obj in scene.objects])
    return (bounds[:, 0].min(axis=0) + bounds[:, 1].max(axis=0)) / 2.0


def bake(scene: Scene, origin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One interleaved float32 array (position from `origin`, normal, colour) and one uint32 index
    array for every object. Vertices are split at edges sharper than 30 degrees (trimesh's
    smooth_shaded), so a box has flat faces and a sphere a smooth one."""
    vertices, indices, offset = [], [], 0
    for obj in scene.objects:
        mesh = obj.mesh.smooth_shaded
        color = np.broadcast_to(np.asarray(obj.color, "f4"), (len(mesh.vertices), 3))
        vertices.append(np.hstack([mesh.vertices - origin, mesh.vertex_normals, color]).astype("f4"))
        indices.append(mesh.faces.astype("u4") + offset)
        offset += len(mesh.vertices)
    if not vertices:
        return np.zeros((0, 9), "f4"), np.zeros((0, 3), "u4")
    return np.concatenate(vertices), np.concatenate(indices)


def light_uniforms(scene: Scene) -> dict:
    """What glsl/lighting.glsl reads."""
    return {"light_direction": scene.light.direction, "light_color": scene.light.color,
            "ambient": scene.light.ambient}


class ScenePass:
    def __init__(self, ctx: moderngl.Context, scene: Scene):
        self.ctx = ctx
        self.scene = scene
        self.program = shaders.program(ctx, "scene.vert", "scene.frag")
        set_uniforms(self.program, light_uniforms(scene))
        self.origin = scene_origin(scene)
        vertices, indices = bake(scene, self.origin)
        self.vertex_array = None
        if len(indices):
            self.vertices = ctx.buffer(vertices)
            self.vertex_array = ctx.vertex_array(
                self.program, [(self.vertices, "3f 3f 3f", "in_position", "in_normal", "in_color")],
                index_buffer=ctx.buffer(indices), index_element_size=4)

    def upload(self, scene: Scene):
        """Take `scene`: the same objects, moved. Their vertices are rewritten in place, so no
        GPU object is made (the viewer moves an object while it is dragged)."""
        vertices, _ = bake(scene, self.origin)
        if self.vertex_array is not None:
            self.vertices.write(vertices)
        self.scene = scene

    def run(self, targets: FrameTargets, view: FrameView):
        self.draw(targets.framebuffer, view.clip_from_world, (*self.scene.background, 1.0))

    def draw(self, framebuffer: moderngl.Framebuffer, clip_from_world: np.ndarray, clear_color,
             clip_plane: tuple[float, float, float, float] | None = None):
        """Clear `framebuffer` to `clear_color` and draw the objects through `clip_from_world`, keeping
        only what lies on the positive side of `clip_plane` (a, b, c, d: ax + by + cz + d >= 0)."""
        framebuffer.use()
        framebuffer.clear(*clear_color, depth=BACKGROUND_DEPTH)
        if self.vertex_array is None:
            return
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        world_from_stored = np.eye(4)
        world_from_stored[:3, 3] = self.origin
        plane = np.asarray(clip_plane or (0.0, 0.0, 0.0, 1.0), float) @ world_from_stored  # the plane's row vector
        set_uniforms(self.program, {"clip_from_stored": upload_matrix(clip_from_world @ world_from_stored),
                                    "clip_plane": tuple(plane)})
        if clip_plane is not None:
            self.ctx.enable_direct(GL_CLIP_DISTANCE0)
        self.vertex_array.render(moderngl.TRIANGLES)
        if clip_plane is not None:
            self.ctx.disable_direct(GL_CLIP_DISTANCE0)
