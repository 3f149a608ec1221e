#version 430
#include "lighting.glsl"

in vec3 v_normal;
in vec3 v_color;
out vec4 frag_color;

void main() {
    frag_color = vec4(lambert(v_color, normalize(v_normal)), 1.0);
}
