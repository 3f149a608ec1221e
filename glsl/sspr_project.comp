#version 430
// SSPR Project (the seed's DrawProjectBuffer): one invocation per *source*, an RT texel whose
// sample reflects something (listed by sspr_sources.comp: on most screens a small part of the
// RT). Mirrors the world point under it about the plane and writes its key, by atomic min, into
// every target texel its quadrilateral covers (sspr_mirror.glsl): the seed's hash, or (exact) its
// height above the plane. Where several sources cover one texel the lowest key wins: the one
// nearest the plane, which a mirror shows in front (a margin's texels, with MARGIN_KEY set, lose to
// every other source's). It runs twice (project.py): over every source
// compiled with DEFER_EDGES, where a source at an edge lists itself in the part EDGE_SOURCES and
// writes nothing, then without it over those alone. It marks each tile of GROUP_SIZE x GROUP_SIZE
// texels it writes into, for the passes after it to run near those alone (sspr_tiles.comp).
layout(local_size_x = LIST_GROUP_SIZE) in;
layout(r8ui, binding = IMAGE_WRITTEN_TILES) uniform writeonly uimage2D written_tiles;
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"
#include "sspr_mirror.glsl"
#include "sspr_sources.glsl"

void main() {
    ivec2 source;
    float height;
    vec2 c0, c1, c2, c3;
    Margin margin;
    bool at_edge;
    if (!listed_source(source)) return;
    if (!mirror_footprint(source, rt_size, height, c0, c1, c2, c3, margin, at_edge)) {
        if (at_edge) list_source(source, EDGE_SOURCES);  // the dispatch over the edge sources places it
        return;
    }

#if ENCODING_EXACT
    uint key = floatBitsToUint(height);
#else
    uint key = encode_hash(source);
#endif
    ivec2 first, last;
    cover_bounds(c0, c1, c2, c3, rt_size, first, last);
    for (int y = first.y; y <= last.y; ++y) {
        for (int x = first.x; x <= last.x; ++x) {
            ivec2 texel = ivec2(x, y);
            vec2 point = vec2(texel) + 0.5;
            if (!covers(c0, c1, c2, c3, point)) continue;
            uint written = texel_key(key, margin, point);
            // Values only fall, so a load that already shows a key as low proves the atomic
            // would change nothing, however stale it is.
            if (projection_load(texel, 0) > written) {
                projection_min(texel, 0, written);
                imageStore(written_tiles, texel / GROUP_SIZE, uvec4(1u));
            }
        }
    }
}
