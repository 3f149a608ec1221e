// The scene's one directional light plus ambient, Lambert only: all the shapes need.
uniform vec3 light_direction;  // the way the light travels, unit length
uniform vec3 light_color;
uniform vec3 ambient;

vec3 lambert(vec3 albedo, vec3 normal) {
    return albedo * (ambient + light_color * max(dot(normal, -light_direction), 0.0));
}
