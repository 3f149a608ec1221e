#version 430
// SSPR Pick (exact encoding only): after Project has left each texel the least height that
// reached it, every source finds its footprint again and, where its own height is that least
// height, records itself in layer 1. Ties (equal heights) go to the smallest packed source, so
// the result does not depend on the order the invocations run in.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"
#include "sspr_mirror.glsl"

void main() {
    ivec2 source = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(source, rt_size))) return;
    float height;
    ivec2 corner;
    if (!mirror_footprint(source, rt_size, height, corner)) return;

    uint key = floatBitsToUint(height);
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 2; ++x) {
            ivec2 texel = clamp(corner + ivec2(x, y), ivec2(0), rt_size - 1);
            if (projection_load(texel, 0) == key) projection_min(texel, 1, encode_source(source));
        }
    }
}
