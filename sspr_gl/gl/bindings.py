"""Binding points, named once for Python and GLSL.

The shader loader (gl/shaders.py) defines every name below in every shader, as
TEXTURE_<NAME>, IMAGE_<NAME> and STORAGE_<NAME>, so a shader writes
`layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth;` and the pass binds
`depth.use(TextureUnit.SCENE_DEPTH)`: the number lives here and nowhere else. Texture units,
image units and storage-buffer bindings are separate name spaces in GL.
"""

from enum import IntEnum


class TextureUnit(IntEnum):
    SCENE_DEPTH = 0    # the frame's full-size depth (reversed-Z float)
    SCENE_COLOR = 1    # the frame's full-size colour, before the floor is drawn over it
    MIRROR_DEPTH = 2   # the planar reference's depth: what the ideal mirror shows
    REFLECTION = 3     # a reflection method's result, as the floor pass samples it
    NOISE = 4          # SSPR_Bump's distortion noise
    HISTORY = 5        # the SSPR's reflection of the frame before
    SHOWN = 6          # what a viewer display mode shows ...
    SHOWN_OTHER = 7    # ... and what it compares it with
    UI = 8             # imgui's textures
    HISTORY_SAMPLES = 9  # how many samples' worth each pixel of the SSPR's history holds
    MOTION = 10        # where each SSPR texel's shown point was in the last frame's view (Resolve's)


class ImageUnit(IntEnum):
    PROJECTION = 0     # the SSPR projection buffer, as an r32ui image array
    OUTPUT = 1         # a compute pass's result image
    OUTPUT_EXTRA = 2   # a second result image of the same pass
    OUTPUT_THIRD = 3   # a third result image of the same pass
    WALK_REACH = 4     # the SSPR silhouette walk's reach per source, Project's for Pick (exact encoding)
    WRITTEN_TILES = 5  # which tiles of the SSPR target Project wrote into


class StorageBinding(IntEnum):
    PROJECTION = 0     # the SSPR projection buffer, as a storage buffer
    QUADS = 1          # the SSPR sources' mirrored quadrilaterals, for the dump
    SOURCES = 2        # the SSPR sources that reflect something, listed for Project
    SHOWN = 3          # the SSPR texels that show a source, with it, listed for Resolve
    TILES = 4          # the SSPR tiles near what Project wrote, listed for Shown or the temporal pass


PREFIXES = {TextureUnit: "TEXTURE", ImageUnit: "IMAGE", StorageBinding: "STORAGE"}


def glsl_defines() -> dict[str, int]:
    """Every binding point as the #define a shader reads."""
    return {f"{prefix}_{member.name}": member.value for kind, prefix in PREFIXES.items() for member in kind}
