#version 430
// The viewer's decoded-hash view: for each RT texel the SSPR projection buffer holds, where its
// winning source is, as colours. red = horizontal offset (source - target) / RT width, 0.5 = none;
// green = vertical offset / RT height (sources lie above their reflection); blue = the fade the
// source carried; black = no source reached the texel (a hole).
#include "sspr_hash.glsl"

layout(binding = 0) uniform usampler2D projection;
uniform vec2 viewport_size;

out vec4 frag_color;

void main() {
    ivec2 rt_size = textureSize(projection, 0);
    ivec2 target = min(ivec2(gl_FragCoord.xy / viewport_size * vec2(rt_size)), rt_size - 1);
    uint hash = texelFetch(projection, target, 0).r;
    if (hash == EMPTY_HASH) {
        frag_color = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    vec2 offset = vec2(hash_source(hash) - target) / vec2(rt_size);
    frag_color = vec4(clamp(0.5 + offset.x, 0.0, 1.0), clamp(offset.y, 0.0, 1.0), hash_fade(hash), 1.0);
}
