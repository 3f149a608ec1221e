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

// The full-size texel under an RT texel's centre: floor((rt_texel + 0.5) / rt_size * full_size),
// in integers, because in floats rounding picks the neighbour whenever the centre falls on a
// texel edge (it always does at RT scales 2 and 4).
ivec2 full_texel_under(ivec2 rt_texel, ivec2 rt_size, ivec2 full_size) {
    return ((2 * rt_texel + 1) * full_size) / (2 * rt_size);
}

// The full-size texel an SSPR source samples: the one under its RT texel's centre, moved by
// sample_offset (full-size texels, within the RT texel's block; 0 unless a temporal history
// jitters the samples, sspr/temporal.py). Only the centre is kept on the screen: a neighbour's
// sample past the edge is never fetched, as without an offset.
uniform ivec2 sample_offset;
ivec2 sampled_texel(ivec2 rt_texel, ivec2 rt_size, ivec2 full_size) {
    return full_texel_under(rt_texel, rt_size, full_size) + sample_offset;
}
ivec2 sampled_centre(ivec2 rt_texel, ivec2 rt_size, ivec2 full_size) {
    return min(sampled_texel(rt_texel, rt_size, full_size), full_size - 1);
}
