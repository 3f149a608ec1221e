// The fade belongs to the source: where sources run out at the top and side edges of the screen,
// the reflection they make should fade, not stop.
uniform float fade_vertical;
uniform float fade_horizontal;

// 1 inside the screen, falling to 0 over `width` towards an edge; width 0 is a hard edge.
float edge_fade(float distance_to_edge, float width) {
    return width > 0.0 ? smoothstep(0.0, width, distance_to_edge) : 1.0;
}

float source_fade(ivec2 source, ivec2 rt_size) {
    vec2 source_uv = (vec2(source) + 0.5) / vec2(rt_size);
    return edge_fade(1.0 - source_uv.y, fade_vertical)
         * edge_fade(1.0 - abs(source_uv.x * 2.0 - 1.0), fade_horizontal);
}
