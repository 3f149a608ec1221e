#version 430
// SSPR quadrilaterals, for the dump only (sspr/quads.py): each source's mirrored quadrilateral as
// Project finds it (sspr_mirror.glsl, the same code and uniforms), so that numpy can see which
// texels a source covers and why, without a second implementation of the mirror.
layout(local_size_x = LIST_GROUP_SIZE) in;
#include "sspr_projection.glsl"
#include "sspr_mirror.glsl"
#include "sspr_sources.glsl"

// Per source, row by row: covers (1 or 0), its height above the plane, its corners (x, y) in
// target texels in the order (-,-), (+,-), (+,+), (-,+) of source x and y, its margin's kind
// (sspr_mirror.glsl's MARGIN_CRACKS, MARGIN_SILHOUETTE or MARGIN_FOLD: one wherever it covers)
// and the corners of the quadrilateral without it; all 0 where it covers nothing (the pass makes
// the buffer zero: a source not listed writes nothing).
layout(std430, binding = STORAGE_QUADS) writeonly buffer Quads { float quads[]; };

void main() {
    ivec2 source;
    if (!listed_source(source)) return;
    float height;
    vec2 c0, c1, c2, c3;
    Margin margin;
    bool at_edge;  // never: it is compiled without DEFER_EDGES
    int first = (source.y * rt_size.x + source.x) * VALUES_PER_SOURCE;
    if (!mirror_footprint(source, rt_size, height, c0, c1, c2, c3, margin, at_edge)) return;
    float[VALUES_PER_SOURCE] values = float[VALUES_PER_SOURCE](
        1.0, height, c0.x, c0.y, c1.x, c1.y, c2.x, c2.y, c3.x, c3.y, float(margin.kind),
        margin.c0.x, margin.c0.y, margin.c1.x, margin.c1.y, margin.c2.x, margin.c2.y, margin.c3.x, margin.c3.y);
    for (int k = 0; k < VALUES_PER_SOURCE; ++k) quads[first + k] = values[k];
}
