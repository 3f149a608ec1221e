#version 430
// SSPR Project (the seed's DrawProjectBuffer): one invocation per RT texel, the *source*. Mirrors
// the world point under it about the plane and writes its key, by atomic min, into the 2x2
// texels around the mirror image: the seed's hash, or (exact) its height above the plane.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"
#include "sspr_mirror.glsl"
#include "sspr_fade.glsl"

void main() {
    ivec2 source = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(source, rt_size))) return;
    float height;
    ivec2 corner;
    if (!mirror_footprint(source, rt_size, height, corner)) return;

#if ENCODING_EXACT
    uint key = floatBitsToUint(height);
#else
    uint key = encode_hash(source, source_fade(source, rt_size));
#endif
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 2; ++x) {
            ivec2 texel = clamp(corner + ivec2(x, y), ivec2(0), rt_size - 1);
            // Values only fall, so a load that already shows a key as low proves the atomic
            // would change nothing, however stale it is; neighbouring sources share most texels.
            if (projection_load(texel, 0) > key) projection_min(texel, 0, key);
        }
    }
}
