"""SSPR Project, the seed's DrawProjectBuffer (glsl/sspr_project.comp, glsl/sspr_mirror.glsl).

Reads: targets.sources (it runs over the sources listed there: sources.py); the full-size scene
       depth (around occluding edges, up to silhouette_search texels along them); the view, the
       plane and the SSPRRender parameters.
Writes: layer 0 of targets.projection, by atomic min of each source's key into the target texels
        its mirrored quadrilateral covers: the seed's hash, or (exact) its height above the plane;
        targets.written_tiles: 1 in each tile it writes into (tiles.py lists the tiles near them).
"""

from typing import NamedTuple

import moderngl
import numpy as np

from ...gl.bindings import ImageUnit, TextureUnit
from ...gl.context import upload_matrix
from ...gl.uniforms import set_uniforms
from ...params import Params
from ...view import FrameView
from ..compute import AFTER_LIST, ShaderVariants
from ..targets import FrameTargets
from .resolve import CENTRES, Sampling
from .targets import EDGE_SOURCES, EVERY_SOURCE, SOURCES_LIST, Layout, SSPRTargets

# A source this close to the plane, in RT texel footprints at its distance, is taken to be on it:
# its mirror image lies within a tenth of a texel of itself, so it could only reflect onto itself
# (geometry lying in the plane: a ground mesh). What lifts such geometry is the depth buffer:
# float32 rebuilds a point to about 1e-7 of its distance, but the rasterizer's depth at the edge
# of a large face in the plane was seen 4e-6 of it off. The grazing views of
# tests/test_hard_cases.py need at least 1e-4 footprints; at this margin over that, the contact
# lines of the shipped scenes lose nothing measurable.
SELF_REFLECTION_FOOTPRINTS = 0.05
# Two neighbouring sources are on one surface when their distances from the eye differ by at most
# this many pixel footprints (the width an RT texel covers at that distance): a surface steps
# tan(angle from facing the camera) footprints per texel, so 16 admit surfaces turned up to 86
# degrees away, and an occluder stands a great many footprints in front of what it hides.
CONTINUITY_FOOTPRINTS = 16.0
# ... and when their images land at most this many target texels apart: a larger quadrilateral is
# a surface seen so edge-on that one source says nothing about the texels between. So no corner
# lies farther from a source's image than this, and an image farther off the target covers nothing
# on it (image_ndc_range).
MAX_IMAGE_STEP = 12.0


def mirror_defines(params: Params) -> dict[str, object]:
    """What glsl/sspr_mirror.glsl is compiled for: Project and Pick the same."""
    return {"SILHOUETTE_SEARCH": int(params.silhouette_search > 0), "MAX_IMAGE_STEP": MAX_IMAGE_STEP,
            "LR_STRETCH": int(params.lr_stretches)}


def image_ndc_range(rt_size: tuple[int, int], target_shift) -> dict:
    """The NDC range a source's mirror image may lie in and still reach the target
    (glsl/sspr_mirror.glsl's reflects): MAX_IMAGE_STEP target texels past each edge of its grid,
    which target_shift moves (target texel = (ndc / 2 + 1 / 2) * rt_size - target_shift)."""
    size, shift = np.asarray(rt_size, float), np.asarray(target_shift, float)
    return {"image_ndc_low": tuple((shift - MAX_IMAGE_STEP) / size * 2.0 - 1.0),
            "image_ndc_high": tuple((size + MAX_IMAGE_STEP + shift) / size * 2.0 - 1.0)}


def mirror_uniforms(view: FrameView, params: Params, layout: Layout, sampling: Sampling = CENTRES) -> dict:
    """What glsl/sspr_mirror.glsl reads: Project and Pick set the same."""
    rt_size = layout.size
    target_shift = sampling.target_shift(rt_size, view.size)
    footprint_per_distance = view.footprint_per_distance(rt_size[1])
    return {
        "mirror_clip_from_ndc": upload_matrix(view.mirror_clip_from_ndc),
        "relative_y_from_ndc": tuple(view.relative_from_clip[1]),
        "relative_w_from_ndc": tuple(view.relative_from_clip[3]),
        "camera_height": view.camera_height,
        **({"camera_forward_y": view.camera.forward[1], "lr_stretch_threshold": params.lr_stretch_threshold,
            "lr_stretch_intensity": params.lr_stretch_intensity} if params.lr_stretches else {}),
        "min_height_per_distance": SELF_REFLECTION_FOOTPRINTS * footprint_per_distance,
        "height_w_from_ndc": tuple(view.height_w_from_ndc),
        **image_ndc_range(rt_size, target_shift),
        "max_depth_step": CONTINUITY_FOOTPRINTS * footprint_per_distance,
        **layout.sampling_uniforms(sampling.offset),
        "target_shift": target_shift,
        **({"silhouette_search": params.silhouette_search} if params.silhouette_search > 0 else {}),
    }


class Dispatch(NamedTuple):
    """One dispatch of a pass over the sources: the list's part it runs over, and whether it is
    compiled without the code for edges (glsl/sspr_mirror.glsl's DEFER_EDGES)."""
    part: int
    defer_edges: bool


# The rows a source's height comes from (glsl/sspr_mirror.glsl's height_above_plane). Whether a
# source stands off the plane does not need them (height_w_from_ndc): Project reads them for its
# key in the exact encoding and for the LR stretch, the dump's quadrilaterals for the heights.
HEIGHT_UNIFORMS = frozenset({"relative_y_from_ndc", "relative_w_from_ndc", "camera_height"})


class ProjectPass:
    shader_file = "sspr_project.comp"
    reads_height = False  # besides the key and the stretch (the dump's quadrilaterals write it: quads.py)
    keeps_walk = True  # where the layout keeps the silhouette walk's reach: it writes it (Pick reads it)
    lists_edges = True  # its first dispatch lists the sources at an edge (EDGE_SOURCES), for the second
    marks_tiles = True  # it marks the tiles it writes into (targets.written_tiles)
    # Over every source with the edges deferred, then over the sources at an edge with their code.
    dispatches = (Dispatch(EVERY_SOURCE, defer_edges=True), Dispatch(EDGE_SOURCES, defer_edges=False))

    def __init__(self, ctx: moderngl.Context):
        self.shaders = ShaderVariants(ctx, self.shader_file)

    def run(self, frame: FrameTargets, targets: SSPRTargets, defines: dict, uniforms: dict):
        layout = targets.layout
        walk_reach = (1 if self.keeps_walk else 2) if layout.walk_reach else 0
        frame.depth.use(TextureUnit.SCENE_DEPTH)
        targets.bind_projection()
        if self.marks_tiles:
            targets.written_tiles.bind_to_image(ImageUnit.WRITTEN_TILES, read=False, write=True)
        if layout.walk_reach:
            targets.walk_reach.bind_to_image(ImageUnit.WALK_REACH, read=not self.keeps_walk, write=self.keeps_walk)
        for part, defer_edges in self.dispatches:
            shader = self.shaders({**layout.defines(), **defines, "WALK_REACH": walk_reach,
                                   "DEFER_EDGES": int(defer_edges)})
            # Deferring the edges, or reading the kept reach, the shader walks nowhere: it has no
            # search length.
            optional = {"silhouette_search"} if walk_reach == 2 or defer_edges else set()
            if not (self.reads_height or layout.encoding == "exact" or defines["LR_STRETCH"]):
                optional |= HEIGHT_UNIFORMS
            set_uniforms(shader, {"rt_size": targets.size, **uniforms}, optional=frozenset(optional))
            if part == EDGE_SOURCES and self.lists_edges:
                self.shaders.ctx.memory_barrier(AFTER_LIST)  # the first dispatch listed them
            SOURCES_LIST.run_over(shader, targets.sources, part)
