#version 430
// SSPR Pick (exact encoding only): after Project has left each texel the least height that
// reached it, every listed source finds its coverage again and, where its own key there (its height,
// with MARGIN_KEY set in its margin) is that key, records itself in layer 1. Ties (equal heights) go to the smallest packed source, so
// the result does not depend on the order the invocations run in. Like Project it runs over every
// source with DEFER_EDGES (skipping those at an edge), then over the part EDGE_SOURCES Project
// listed.
layout(local_size_x = LIST_GROUP_SIZE) in;
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"
#include "sspr_mirror.glsl"
#include "sspr_sources.glsl"

void main() {
    ivec2 source;
    float height;
    vec2 c0, c1, c2, c3;
    Margin margin;
    bool at_edge;  // Project listed it: the dispatch over the edge sources picks it
    if (!listed_source(source) || !mirror_footprint(source, rt_size, height, c0, c1, c2, c3, margin, at_edge)) return;

    uint key = floatBitsToUint(height);
    ivec2 first, last;
    cover_bounds(c0, c1, c2, c3, rt_size, first, last);
    for (int y = first.y; y <= last.y; ++y) {
        for (int x = first.x; x <= last.x; ++x) {
            ivec2 texel = ivec2(x, y);
            vec2 point = vec2(texel) + 0.5;
            if (covers(c0, c1, c2, c3, point) && projection_load(texel, 0) == texel_key(key, margin, point)) {
                projection_min(texel, 1, encode_source(source));
            }
        }
    }
}
