// The source a texel shows, as the Shown pass finds it for Resolve (which reads its colour, and its
// motion for a temporal history): the texel's own winner, or for a hole the first winner toward what lies farther along the reflected
// ray (where a point's image moves as the point rises), not the nearest, which would grow the
// reflection of what is in front. Mostly holes are the sliver between an object and its
// reflection, which an RT coarser than the screen leaves where the object's lowest samples miss
// it, and cracks between quadrilaterals.
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"

// Clip coordinates of the world's down direction (a point at infinity): where a point's image moves
// as the point rises, on the screen (its mirror image falls).
uniform vec4 down_clip;
uniform int hole_march;  // how many texels a hole looks for a filled one (shown.py)

// EMPTY_HASH where neither the texel nor the march found one.
uint shown_winner(ivec2 texel) {
    // The winner's layer is the last one: the hash itself (seed), or the picked source (exact).
    uint winner = projection_load(texel, PROJECTION_LAYERS - 1);
    if (winner != EMPTY_HASH) return winner;
    vec2 ndc = (vec2(texel) + 0.5) / vec2(rt_size) * 2.0 - 1.0;
    vec2 away = (down_clip.xy - ndc * down_clip.w) * vec2(rt_size);
    if (dot(away, away) <= 0.0) return EMPTY_HASH;
    away = normalize(away);
    for (int k = 1; k <= hole_march && winner == EMPTY_HASH; ++k) {
        ivec2 q = ivec2(floor(vec2(texel) + 0.5 + float(k) * away));
        if (all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, rt_size))) {
            winner = projection_load(q, PROJECTION_LAYERS - 1);
        }
    }
    return winner;
}

ivec2 winner_source(uint winner) {
#if ENCODING_EXACT
    return decode_source(winner);
#else
    return hash_source(winner);
#endif
}
