#version 430
// SSPR Resolve (the seed's GetReflect): decode each texel's winning hash and fetch its source's
// colour. The reflection is premultiplied by the fade, so that bilinear upsampling in the floor
// pass does not bleed black from empty texels.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_hash.glsl"

layout(binding = 0) uniform sampler2D scene_color;                  // full size, bilinear
layout(r32ui, binding = 0) uniform readonly uimage2D projection;    // RT size
layout(rgba8, binding = 1) uniform writeonly image2D reflection;    // RT size

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 rt_size = imageSize(projection);
    if (any(greaterThanEqual(texel, rt_size))) return;

    uint hash = imageLoad(projection, texel).r;
    if (hash == EMPTY_HASH) return;  // nothing projected here: keeps Clear's transparent black

    // Sampling the source RT texel's centre bilinearly averages the full-size texels it covers
    // (exactly 2x2 at RTScale 2), which tames the flicker of low RT scales.
    vec2 source_uv = (vec2(hash_source(hash)) + 0.5) / vec2(rt_size);
    vec3 color = textureLod(scene_color, source_uv, 0.0).rgb;
    float fade = hash_fade(hash);
    imageStore(reflection, texel, vec4(color * fade, fade));
}
