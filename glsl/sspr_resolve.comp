#version 430
// SSPR Resolve (the seed's GetReflect): decode each texel's winning source and fetch its colour.
// The reflection is premultiplied by the source's fade, so that bilinear upsampling in the floor
// pass does not bleed black from empty texels.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"
#include "sspr_fade.glsl"

layout(binding = TEXTURE_SCENE_COLOR) uniform sampler2D scene_color;           // full size, bilinear
// Clip coordinates of the world's down direction (a point at infinity): where a point's image moves
// as the point rises, on the screen (its mirror image falls).
uniform vec4 down_clip;
uniform int hole_march;  // how many texels a hole looks for a filled one (resolve.py)
layout(rgba8, binding = IMAGE_OUTPUT) uniform writeonly image2D reflection;   // RT size

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, rt_size))) return;

    // The winner's layer is the last one: the hash itself (seed), or the picked source (exact).
    uint winner = projection_load(texel, PROJECTION_LAYERS - 1);
    if (winner == EMPTY_HASH) {
        // A hole (no quadrilateral reached this centre): take the first texel filled toward what
        // lies farther along the reflected ray (where a point's image moves as the point rises),
        // not the nearest, which would grow the reflection of what is in front. Mostly these are
        // the sliver between an object and its reflection, which an RT coarser than the screen
        // leaves where the object's lowest samples miss it, and cracks between quadrilaterals.
        vec2 ndc = (vec2(texel) + 0.5) / vec2(rt_size) * 2.0 - 1.0;
        vec2 away = (down_clip.xy - ndc * down_clip.w) * vec2(rt_size);
        if (dot(away, away) > 0.0) {
            away = normalize(away);
            for (int k = 1; k <= hole_march && winner == EMPTY_HASH; ++k) {
                ivec2 q = ivec2(floor(vec2(texel) + 0.5 + float(k) * away));
                if (all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, rt_size))) {
                    winner = projection_load(q, PROJECTION_LAYERS - 1);
                }
            }
        }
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
