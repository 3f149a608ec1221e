#version 430
// SSPR Shown: one invocation per RT texel of the tiles near a written one (sspr_tiles.glsl: no
// other texel can show a source); lists the texels that show a source (their own winner, or a
// hole's, sspr_winner.glsl) with that source, for Resolve to run over (sspr_shown.glsl).
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_winner.glsl"
#include "sspr_tiles.glsl"
#include "sspr_shown.glsl"

void main() {
    ivec2 texel;
    if (!listed_texel(texel) || any(greaterThanEqual(texel, rt_size))) return;
    uint winner = shown_winner(texel);
    if (winner != EMPTY_HASH) list_shown(texel, winner_source(winner));
}
