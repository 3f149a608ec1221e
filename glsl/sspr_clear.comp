#version 430
// SSPR Clear: every layer of the projection buffer to the empty (largest) value, the reflection
// to transparent black.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"

layout(rgba8, binding = 1) uniform writeonly image2D reflection;

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, rt_size))) return;
    for (int layer = 0; layer < PROJECTION_LAYERS; ++layer) projection_store(texel, layer, EMPTY_HASH);
    imageStore(reflection, texel, vec4(0.0));
}
