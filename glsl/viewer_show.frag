#version 430
// The viewer's image views of the frame's textures (sspr_gl/viewer/views.py):
//   SHOW_IMAGE        image as it is (the final image, the planar reference)
//   SHOW_UNPREMULTIPLY  a premultiplied reflection as straight colour
//   SHOW_SPLIT        image on the left half, other on the right, a line between
//   SHOW_ERROR        RGB distance of image from other as a heat map (magma), full at error_full_scale
const int SHOW_IMAGE = 0;
const int SHOW_UNPREMULTIPLY = 1;
const int SHOW_SPLIT = 2;
const int SHOW_ERROR = 3;

layout(binding = TEXTURE_SHOWN) uniform sampler2D image;
layout(binding = TEXTURE_SHOWN_OTHER) uniform sampler2D other;
uniform int show;
uniform float error_full_scale;
uniform vec2 viewport_size;

in vec2 v_uv;
out vec4 frag_color;

// Matt Zucker's polynomial fit of matplotlib's magma (CC0), t in [0, 1].
vec3 magma(float t) {
    const vec3 c0 = vec3(-0.002136485053939582, -0.000749655052795221, -0.005386127855323933);
    const vec3 c1 = vec3(0.2516605407371642, 0.6775232436837668, 2.494026599312351);
    const vec3 c2 = vec3(8.353717279216625, -3.577719514958484, 0.3144679030132573);
    const vec3 c3 = vec3(-27.66873308576866, 14.26473078096533, -13.64921318813922);
    const vec3 c4 = vec3(52.17613981234068, -27.94360607168351, 12.94416944238394);
    const vec3 c5 = vec3(-50.76852536473588, 29.04658282127291, 4.23415299384598);
    const vec3 c6 = vec3(18.65570506591883, -11.48977351997711, -5.601961508734096);
    return c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * (c5 + t * c6)))));
}

void main() {
    vec4 a = texture(image, v_uv);
    if (show == SHOW_UNPREMULTIPLY) {
        frag_color = vec4(a.a > 0.0 ? a.rgb / a.a : vec3(0.0), 1.0);
    } else if (show == SHOW_SPLIT) {
        float middle = viewport_size.x * 0.5;
        vec3 color = gl_FragCoord.x < middle ? a.rgb : texture(other, v_uv).rgb;
        frag_color = vec4(abs(gl_FragCoord.x - middle) < 1.0 ? vec3(1.0) : color, 1.0);
    } else if (show == SHOW_ERROR) {
        float error = distance(a.rgb, texture(other, v_uv).rgb) / sqrt(3.0);
        frag_color = vec4(clamp(magma(clamp(error / error_full_scale, 0.0, 1.0)), 0.0, 1.0), 1.0);
    } else {
        frag_color = vec4(a.rgb, 1.0);
    }
}
