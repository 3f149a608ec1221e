#version 430
// The viewer's decoded-hash view: for each RT texel of the SSPR projection buffer, where its
// winning source is, as colours. red = horizontal offset (source - target) / RT width, 0.5 = none;
// green = vertical offset / RT height (sources lie above their reflection); blue = 1 where a source
// reached the texel; black = no source reached it (a hole: Resolve fills it by its march).
// Compiled per encoding and storage, as the SSPR passes are.
#include "sspr_hash.glsl"
#include "sspr_projection.glsl"

uniform vec2 viewport_size;

out vec4 frag_color;

void main() {
    ivec2 target = min(ivec2(gl_FragCoord.xy / viewport_size * vec2(rt_size)), rt_size - 1);
    uint first = projection_load(target, 0);
    if (first == EMPTY_HASH) {
        frag_color = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
#if ENCODING_EXACT
    ivec2 source = decode_source(projection_load(target, 1));
#else
    ivec2 source = hash_source(first);
#endif
    vec2 offset = vec2(source - target) / vec2(rt_size);
    frag_color = vec4(clamp(0.5 + offset.x, 0.0, 1.0), clamp(offset.y, 0.0, 1.0), 1.0, 1.0);
}
