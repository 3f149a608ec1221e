#version 430
// SSPR Resolve (the seed's GetReflect): decode each texel's winning source and fetch its colour.
// The reflection is premultiplied by the source's fade, so that bilinear upsampling in the floor
// pass does not bleed black from empty texels.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"
#include "sspr_fade.glsl"

layout(binding = TEXTURE_SCENE_COLOR) uniform sampler2D scene_color;           // full size, bilinear
layout(rgba8, binding = IMAGE_OUTPUT) uniform writeonly image2D reflection;   // RT size

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, rt_size))) return;

    // The winner's layer is the last one: the hash itself (seed), or the picked source (exact).
    uint winner = projection_load(texel, PROJECTION_LAYERS - 1);
    if (winner == EMPTY_HASH) {
        // A crack: no quadrilateral's border quite reached this centre, but the texels on both
        // sides of it, along some direction, are filled. It takes the nearer of the two (the lower
        // key). Texels at the border of a reflection have no pair and stay empty.
        // Open floor and sky have no filled neighbour: one of each pair is loaded first, and the
        // other only where it is filled.
        ivec2 last = rt_size - 1;
        uint best = EMPTY_HASH;
        ivec2 best_texel = texel;
        const ivec2 pairs[4] = ivec2[4](ivec2(1, 0), ivec2(0, 1), ivec2(1, 1), ivec2(1, -1));
        for (int i = 0; i < 4; ++i) {
            ivec2 a = clamp(texel - pairs[i], ivec2(0), last);
            uint key_a = projection_load(a, 0);
            if (key_a == EMPTY_HASH) continue;
            ivec2 b = clamp(texel + pairs[i], ivec2(0), last);
            uint key_b = projection_load(b, 0);
            if (key_b != EMPTY_HASH && min(key_a, key_b) < best) {
                best = min(key_a, key_b);
                best_texel = key_a <= key_b ? a : b;
            }
        }
        if (best != EMPTY_HASH) winner = projection_load(best_texel, PROJECTION_LAYERS - 1);
        if (winner == EMPTY_HASH) return;  // nothing projected here: keeps Clear's transparent black
    }
#if ENCODING_EXACT
    ivec2 source = decode_source(winner);
#else
    ivec2 source = hash_source(winner);
#endif
    float fade = source_fade(source, rt_size);

    // Sampling the source RT texel's centre bilinearly averages the full-size texels it covers
    // (exactly 2x2 at RTScale 2), which tames the flicker of low RT scales.
    vec2 source_uv = (vec2(source) + 0.5) / vec2(rt_size);
    vec3 color = textureLod(scene_color, source_uv, 0.0).rgb;
    imageStore(reflection, texel, vec4(color * fade, fade));
}
