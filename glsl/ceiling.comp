#version 430
// The ceiling (sspr_gl/tools/ceiling.py): what a screen-space method that knew the exact inverse
// mapping would show from the frame's own colour image. For each full-size pixel, the point the
// ideal mirror shows there (the planar reference's depth) is projected into the main view and the
// main colour image is read where it lands, nearest or bilinear (CEILING_BILINEAR). The mirror
// camera and the main camera differ only by the reflection, so the whole mapping is
// FrameView.mirror_clip_from_ndc, the matrix the SSPR's Project uses the other way round.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "screen.glsl"

layout(binding = TEXTURE_MIRROR_DEPTH) uniform sampler2D mirror_depth;  // full size, reversed-Z
layout(binding = TEXTURE_SCENE_COLOR) uniform sampler2D scene_color;    // full size
layout(rgba8, binding = IMAGE_OUTPUT) uniform writeonly image2D reflection;
uniform mat4 mirror_clip_from_ndc;

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(reflection);
    if (any(greaterThanEqual(texel, size))) return;
    float depth = texelFetch(mirror_depth, texel, 0).r;
    vec4 result = vec4(0.0);
    if (!is_background(depth)) {
        vec4 clip = mirror_clip_from_ndc * ndc_from_depth((vec2(texel) + 0.5) / vec2(size), depth);
        vec2 uv = clip.xy / clip.w * 0.5 + 0.5;
        if (clip.w > 0.0 && all(greaterThanEqual(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0)))) {
#if CEILING_BILINEAR
            result = vec4(textureLod(scene_color, uv, 0.0).rgb, 1.0);
#else
            result = vec4(texelFetch(scene_color, ivec2(uv * vec2(textureSize(scene_color, 0))), 0).rgb, 1.0);
#endif
        }
    }
    imageStore(reflection, texel, result);
}
