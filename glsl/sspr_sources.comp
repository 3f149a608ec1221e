#version 430
// SSPR Sources: lists the RT texels whose sample reflects something (sspr_mirror.glsl's
// sample_reflects), for Project, Pick and the dump's quadrilaterals to run over (sspr_sources.glsl).
// Each invocation tests a block of SOURCE_BLOCK x SOURCE_BLOCK texels (sources.py) and appends
// those that reflect with one atomic: where much of the screen reflects (hall), one atomic a
// source on the list's one counter cost more than the test itself on a software rasterizer. Where
// the RT is the screen, one gather reads a 2x2 block's four depths. The order of the list is the
// order the atomics ran in; nothing that reads it depends on it (Project's and Pick's writes are
// atomic minimums).
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_mirror.glsl"
#include "sspr_sources.glsl"

uniform ivec2 rt_size;

void main() {
    ivec2 first = SOURCE_BLOCK * ivec2(gl_GlobalInvocationID.xy);  // the block's (-, -) texel
    if (any(greaterThanEqual(first, rt_size))) return;
    ivec2 full_size = textureSize(scene_depth, 0);
#define GATHERED (SAMPLE_STRIDE == 1 && SOURCE_BLOCK == 2)
#if GATHERED
    // A gather's components: x = (i0, j1), y = (i1, j1), z = (i1, j0), w = (i0, j0).
    vec4 gathered = textureGather(scene_depth, vec2(first + 1) / vec2(full_size));
#endif
    uint reflecting = 0u;  // bit k: the block's texel k, x then y
    for (int k = 0; k < SOURCE_BLOCK * SOURCE_BLOCK; ++k) {
        ivec2 source = first + ivec2(k % SOURCE_BLOCK, k / SOURCE_BLOCK);
        // A block the RT's edge cuts reads its last texel for those past it, which it skips.
        ivec2 mid = sampled_texel(min(source, rt_size - 1), rt_size, full_size);
#if GATHERED
        float depth = k == 0 ? gathered.w : k == 1 ? gathered.z : k == 2 ? gathered.x : gathered.y;
#else
        float depth = texelFetch(scene_depth, mid, 0).r;
#endif
        if (all(lessThan(source, rt_size)) && sample_reflects(mid, depth, full_size)) reflecting |= 1u << k;
    }
    if (reflecting == 0u) return;
    uint index = list_append_many(EVERY_SOURCE, uint(bitCount(reflecting)));
    for (int k = 0; k < SOURCE_BLOCK * SOURCE_BLOCK; ++k) {
        ivec2 source = first + ivec2(k % SOURCE_BLOCK, k / SOURCE_BLOCK);
        if ((reflecting & (1u << k)) != 0u) store_source(EVERY_SOURCE, index++, source);
    }
}
