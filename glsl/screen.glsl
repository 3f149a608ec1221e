// Screen <-> world for the main camera. uv in [0, 1] from the bottom left; depth as stored in the
// depth buffer, [0, 1] with NDC z = 2 * depth - 1.
vec3 world_from_depth(mat4 inv_view_proj, vec2 uv, float depth) {
    vec4 position = inv_view_proj * vec4(vec3(uv, depth) * 2.0 - 1.0, 1.0);
    return position.xyz / position.w;
}

// The depth buffer's clear value: nothing was drawn there.
bool is_background(float depth) {
    return depth >= 1.0;
}

// The full-size texel under an RT texel's centre: floor((rt_texel + 0.5) / rt_size * full_size),
// in integers, because in floats rounding picks the neighbour whenever the centre falls on a
// texel edge (it always does at RT scales 2 and 4).
ivec2 full_texel_under(ivec2 rt_texel, ivec2 rt_size, ivec2 full_size) {
    return ((2 * rt_texel + 1) * full_size) / (2 * rt_size);
}
