#version 430
// SSPR Shown: over the RT texels of the tiles near a written one (sspr_tiles.glsl: no other texel
// can show a source), each invocation SHOWN_TEXELS_PER_INVOCATION texels of a column of its tile;
// lists the texels that show a source (their own winner, or a hole's, sspr_winner.glsl) with that
// source, for Resolve to run over (sspr_shown.glsl). An invocation takes room for its texels with
// one atomic, as Sources does (sspr_sources.comp): one atomic a texel on the list's one counter
// was most of what Shown cost where much of the screen reflects.
layout(local_size_x = GROUP_SIZE, local_size_y = SHOWN_INVOCATION_ROWS) in;
#include "sspr_winner.glsl"
#include "sspr_tiles.glsl"
#include "sspr_shown.glsl"

void main() {
    ivec2 origin;
    if (!listed_tile(origin)) return;
    ivec2 first = origin + ivec2(gl_LocalInvocationID.x, gl_LocalInvocationID.y * uint(SHOWN_TEXELS_PER_INVOCATION));
    uint winners[SHOWN_TEXELS_PER_INVOCATION];
    uint shown = 0u;  // bit k: the texel k up from `first`
    for (int k = 0; k < SHOWN_TEXELS_PER_INVOCATION; ++k) {
        ivec2 texel = first + ivec2(0, k);
        winners[k] = all(lessThan(texel, rt_size)) ? shown_winner(texel) : EMPTY_HASH;
        if (winners[k] != EMPTY_HASH) shown |= 1u << k;
    }
    if (shown == 0u) return;
    uint index = list_append_many(0, uint(bitCount(shown)));
    for (int k = 0; k < SHOWN_TEXELS_PER_INVOCATION; ++k) {
        if (winners[k] != EMPTY_HASH) store_shown(index++, first + ivec2(0, k), winner_source(winners[k]));
    }
}
