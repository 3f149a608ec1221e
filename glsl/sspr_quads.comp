#version 430
// SSPR quadrilaterals, for the dump only (sspr/quads.py): each source's mirrored quadrilateral as
// Project finds it (sspr_mirror.glsl, the same code and uniforms), so that numpy can see which
// texels a source covers and why, without a second implementation of the mirror.
layout(local_size_x = LIST_GROUP_SIZE) in;
#include "sspr_projection.glsl"
#include "sspr_mirror.glsl"
#include "sspr_sources.glsl"

// Per source, row by row: covers (1 or 0), its height above the plane, then its corners (x, y)
// in target texels in the order (-,-), (+,-), (+,+), (-,+) of source x and y; all 0 where it
// covers nothing (the pass makes the buffer zero: a source not listed writes nothing).
layout(std430, binding = STORAGE_QUADS) writeonly buffer Quads { float quads[]; };

void main() {
    ivec2 source;
    if (!listed_source(source)) return;
    float height;
    vec2 c0, c1, c2, c3;
    bool at_edge;  // never: it is compiled without DEFER_EDGES
    bool covers_some = mirror_footprint(source, rt_size, height, c0, c1, c2, c3, at_edge);
    float[10] values = covers_some ? float[10](1.0, height, c0.x, c0.y, c1.x, c1.y, c2.x, c2.y, c3.x, c3.y)
                                   : float[10](0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    int first = (source.y * rt_size.x + source.x) * 10;
    for (int k = 0; k < 10; ++k) quads[first + k] = values[k];
}
