#version 430
// SSPR Clear: the projection buffer to the empty (largest) hash, the reflection to transparent black.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_hash.glsl"

layout(r32ui, binding = 0) uniform writeonly uimage2D projection;
layout(rgba8, binding = 1) uniform writeonly image2D reflection;

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, imageSize(projection)))) return;
    imageStore(projection, texel, uvec4(EMPTY_HASH));
    imageStore(reflection, texel, vec4(0.0));
}
