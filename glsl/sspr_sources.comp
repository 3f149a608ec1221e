#version 430
// SSPR Sources: lists the RT texels whose sample reflects something (sspr_mirror.glsl's
// source_reflects), for Project, Pick and the dump's quadrilaterals to run over (sspr_sources.glsl).
// Each invocation tests SOURCES_PER_INVOCATION texels side by side in a row and appends those that
// reflect with one atomic: where most of the screen reflects (hall), one atomic a source on the
// list's one counter cost more than the test itself on a software rasterizer. The order of the
// list is the order the atomics ran in; nothing that reads it depends on it (Project's and Pick's
// writes are atomic minimums).
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_mirror.glsl"
#include "sspr_sources.glsl"

uniform ivec2 rt_size;

void main() {
    ivec2 first = ivec2(gl_GlobalInvocationID.x * uint(SOURCES_PER_INVOCATION), gl_GlobalInvocationID.y);
    if (any(greaterThanEqual(first, rt_size))) return;
    ivec2 full_size = textureSize(scene_depth, 0);
    uint reflecting = 0u;  // bit k: the texel k along from `first`
    for (int k = 0; k < SOURCES_PER_INVOCATION; ++k) {
        ivec2 source = first + ivec2(k, 0);
        if (source.x < rt_size.x && source_reflects(source, rt_size, full_size)) reflecting |= 1u << k;
    }
    if (reflecting == 0u) return;
    uint index = list_append_many(EVERY_SOURCE, uint(bitCount(reflecting)));
    for (int k = 0; k < SOURCES_PER_INVOCATION; ++k) {
        if ((reflecting & (1u << k)) != 0u) listed[entry_start(EVERY_SOURCE, index++)] = encode_source(first + ivec2(k, 0));
    }
}
