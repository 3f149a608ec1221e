#version 430
// SSPR Resolve (the seed's GetReflect): decode each texel's winning source and fetch its colour.
// The reflection is premultiplied by the source's fade, so that bilinear upsampling in the floor
// pass does not bleed black from empty texels.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "screen.glsl"
#include "sspr_winner.glsl"
#include "sspr_fade.glsl"

layout(binding = TEXTURE_SCENE_COLOR) uniform sampler2D scene_color;           // full size, bilinear
layout(rgba8, binding = IMAGE_OUTPUT) uniform writeonly image2D reflection;   // RT size
uniform bool samples_jittered;  // this frame samples at sample_offset (screen.glsl), a history's jitter

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, rt_size))) return;

    uint winner = shown_winner(texel);
    if (winner == EMPTY_HASH) return;  // nothing projected here: keeps Clear's transparent black
    ivec2 source = winner_source(winner);
    float fade = source_fade(source, rt_size);

    // Sampling the source RT texel's centre bilinearly averages the full-size texels it covers
    // (exactly 2x2 at RTScale 2), which tames the flicker of low RT scales. Jittered (a temporal
    // history's), each frame reads the one texel its sources sampled, the centre's too: the
    // history averages them, each alike.
    vec2 source_uv = (vec2(source) + 0.5) / vec2(rt_size);
    if (samples_jittered) {
        ivec2 full_size = textureSize(scene_color, 0);
        source_uv = (vec2(sampled_texel(source, rt_size, full_size)) + 0.5) / vec2(full_size);
    }
    vec3 color = textureLod(scene_color, source_uv, 0.0).rgb;
    imageStore(reflection, texel, vec4(color * fade, fade));
}
