#version 430
// Dear ImGui's triangles: positions in display pixels (y down), through an orthographic projection.
uniform mat4 projection;

in vec2 in_position;
in vec2 in_uv;
in vec4 in_color;

out vec2 v_uv;
out vec4 v_color;

void main() {
    v_uv = in_uv;
    v_color = in_color;
    gl_Position = projection * vec4(in_position, 0.0, 1.0);
}
