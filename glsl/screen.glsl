// Screen -> homogeneous NDC for the main camera. uv in [0, 1] from the bottom left; depth as
// stored in the reversed-Z depth buffer (sspr_gl/gl/depth.py): NDC z itself, 1 at the near
// plane, 0 at the far.
vec4 ndc_from_depth(vec2 uv, float depth) {
    return vec4(uv * 2.0 - 1.0, depth, 1.0);
}

// The depth buffer's clear value, the far plane: nothing was drawn there.
bool is_background(float depth) {
    return depth <= 0.0;
}

// SAMPLE_STRIDE (sspr/targets.py): the RT scale where it divides the screen's size on both axes
// (1: the RT is the screen), else 0. Where it does, the texel under an RT texel's centre is found
// without a division: a CPU has no vector integer division, so a software rasterizer divides lane
// by lane at every read of a sample (docs/design.md, Levers tried).
#ifndef SAMPLE_STRIDE
#define SAMPLE_STRIDE 0
#endif

// The full-size texel under an RT texel's centre: floor((rt_texel + 0.5) / rt_size * full_size),
// in integers, because in floats rounding picks the neighbour whenever the centre falls on a
// texel edge (it always does at RT scales 2 and 4).
ivec2 full_texel_under(ivec2 rt_texel, ivec2 rt_size, ivec2 full_size) {
#if SAMPLE_STRIDE > 0
    return rt_texel * SAMPLE_STRIDE + SAMPLE_STRIDE / 2;
#else
    return ((2 * rt_texel + 1) * full_size) / (2 * rt_size);
#endif
}

// The full-size texel an SSPR source samples: the one under its RT texel's centre, moved by
// sample_offset (full-size texels, within the RT texel's block; 0 unless a temporal history
// jitters the samples, sspr/temporal.py). Where the offset would leave the screen (a block the
// screen's edge cuts, when the size is no multiple of the RT scale) the sample stays under the
// centre on that axis, so every RT texel on the RT samples a texel on the screen.
uniform ivec2 sample_offset;
ivec2 sampled_texel(ivec2 rt_texel, ivec2 rt_size, ivec2 full_size) {
#if SAMPLE_STRIDE == 1
    return rt_texel;  // nothing jitters: an RT texel's block is one texel
#elif SAMPLE_STRIDE > 1
    return full_texel_under(rt_texel, rt_size, full_size) + sample_offset;  // every block lies on the screen
#else
    ivec2 under = full_texel_under(rt_texel, rt_size, full_size);
    ivec2 moved = under + sample_offset;
    return ivec2(moved.x >= 0 && moved.x < full_size.x ? moved.x : under.x,
                 moved.y >= 0 && moved.y < full_size.y ? moved.y : under.y);
#endif
}

// Two depths of one continuous surface: both geometry, apart by at most `max_step` of the nearer's
// depth (reversed-Z: depth is affine in screen space on a plane, and its relative step that of
// the distance; sspr/project.py's CONTINUITY_FOOTPRINTS gives the step for neighbouring samples).
bool same_surface(float a, float b, float max_step) {
    return !is_background(a) && !is_background(b) && abs(a - b) <= max_step * max(a, b);
}

// Two successive depth steps along a screen axis alike: one face runs on (reversed-Z depth is
// affine in screen space on a plane); unlike, a crease or a silhouette lies between them.
bool steps_alike(float first, float second, float depth) {
    return abs(second - first) <= 0.5 * (abs(first) + abs(second)) + 1e-4 * depth;
}

// The depth an RT texel's source samples (at sampled_texel), the background's (0) off the RT.
float source_depth(sampler2D depth, ivec2 rt_texel, ivec2 rt_size, ivec2 full_size) {
    if (any(lessThan(rt_texel, ivec2(0))) || any(greaterThanEqual(rt_texel, rt_size))) return 0.0;
    return texelFetch(depth, sampled_texel(rt_texel, rt_size, full_size), 0).r;
}

// The homogeneous NDC point an RT texel's source samples; w = 0 off the RT or on the background.
vec4 source_point(sampler2D depth, ivec2 rt_texel, ivec2 rt_size, ivec2 full_size) {
    float sampled_depth = source_depth(depth, rt_texel, rt_size, full_size);
    if (is_background(sampled_depth)) return vec4(0.0);
    return ndc_from_depth((vec2(sampled_texel(rt_texel, rt_size, full_size)) + 0.5) / vec2(full_size), sampled_depth);
}
