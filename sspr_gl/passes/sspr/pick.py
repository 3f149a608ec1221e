"""SSPR Pick, the exact encoding's second projection pass (glsl/sspr_pick.comp).

Reads: targets.sources (both parts: the second is Project's), the full-size scene depth, layer 0
       of targets.projection (the least height that reached each texel) and targets.walk_reach
       (the silhouette walk's reach Project kept); the same view and parameters as Project.
Writes: layer 1 of targets.projection, by atomic min: the source whose height that is.
"""

from .project import ProjectPass


class PickPass(ProjectPass):
    """Runs over the same sources with the same inputs as Project, and reads the silhouette walk's
    reach Project kept; only its shader differs."""
    shader_file = "sspr_pick.comp"
    keeps_walk = False
    lists_edges = False  # it reads the sources at an edge Project listed, behind the barrier after Project
    marks_tiles = False  # it writes only where Project did
