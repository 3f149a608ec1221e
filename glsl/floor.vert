#version 430
// Floor pass: the reflective floor, a rectangle at y = floor_height made from gl_VertexID.
uniform mat4 clip_from_world;
uniform float floor_height;
uniform vec2 floor_extent;  // full size along x and z

out vec3 v_world;

void main() {
    vec2 corner = vec2(gl_VertexID & 1, gl_VertexID >> 1) - 0.5;  // triangle strip of 4
    v_world = vec3(corner.x * floor_extent.x, floor_height, corner.y * floor_extent.y);
    gl_Position = clip_from_world * vec4(v_world, 1.0);
}
