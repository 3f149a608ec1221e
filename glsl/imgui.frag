#version 430
// Dear ImGui's colour times its texture (the font atlas, mostly); blended over what is below.
layout(binding = TEXTURE_UI) uniform sampler2D image;

in vec2 v_uv;
in vec4 v_color;
out vec4 frag_color;

void main() {
    frag_color = v_color * texture(image, v_uv);
}
