#version 430
// The SSPR_Bump material: the reflection, looked up at the fragment's screen position moved by
// the distortion noise, tinted by FinalColor, over the floor's own lit colour.
#include "lighting.glsl"

layout(binding = TEXTURE_REFLECTION) uniform sampler2D reflection;  // premultiplied RGBA, any size, bilinear
layout(binding = TEXTURE_NOISE) uniform sampler2D noise;       // RG in [0, 1], tiles over the floor

uniform vec2 viewport_size;
uniform vec3 floor_color;
uniform float noise_tile;
uniform float noise_intensity;
uniform float sspr_intensity;
uniform vec3 final_color;

in vec3 v_world;
out vec4 frag_color;

void main() {
    vec2 screen_uv = gl_FragCoord.xy / viewport_size;
    vec2 distortion = (texture(noise, v_world.xz / noise_tile).rg * 2.0 - 1.0) * noise_intensity;
    vec4 reflected = texture(reflection, screen_uv + distortion) * sspr_intensity;
    vec3 base = lambert(floor_color, vec3(0.0, 1.0, 0.0));
    frag_color = vec4(base * (1.0 - reflected.a) + reflected.rgb * final_color, 1.0);
}
