#version 430
// The bandwidth baseline (a bench yardstick, no part of any frame): every RT texel reads the
// full-size depth texel under it once, by the same rule as the SSPR passes, and writes one uint.
// It is the least memory traffic any screen-space pass at this RT size must pay, so the SSPR's
// passes are measured against it.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "screen.glsl"

layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth;                 // full size
layout(r32ui, binding = IMAGE_OUTPUT) uniform writeonly uimage2D baseline_out;   // RT size
uniform ivec2 rt_size;

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, rt_size))) return;
    float depth = texelFetch(scene_depth, full_texel_under(texel, rt_size, textureSize(scene_depth, 0)), 0).r;
    imageStore(baseline_out, texel, uvec4(floatBitsToUint(depth)));
}
