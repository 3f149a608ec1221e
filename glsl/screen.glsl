// Screen <-> world for the main camera. uv in [0, 1] from the bottom left; depth as stored in the
// depth buffer, [0, 1] with NDC z = 2 * depth - 1.
vec3 world_from_depth(mat4 inv_view_proj, vec2 uv, float depth) {
    vec4 position = inv_view_proj * vec4(vec3(uv, depth) * 2.0 - 1.0, 1.0);
    return position.xyz / position.w;
}
