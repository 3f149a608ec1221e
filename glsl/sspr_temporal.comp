#version 430
// SSPR temporal history: blend this frame's reflection with the last frame's blend, reprojected,
// per pixel of the history: the RT's texels, or with temporal_upsampling the screen's pixels. It
// runs over the tiles of the history near a reflection (sspr_tiles.glsl): far from every texel
// that shows something the blend is 0, and so are its samples' worth, which Clear wrote there.
//
// The history is read where the texel's shown point was in the last frame (Resolve's motion,
// glsl/sspr_motion.glsl: a motion added to the pixel's centre, so that a still camera reads pixel
// centres and blurs nothing) and clamped to the box of this frame's RT texel under the pixel and
// its four neighbours, as temporal anti-aliasing does: whatever the history shows that this frame has
// nowhere near (a disocclusion, a moved object, a change of light) is cut back to what is here.
// Pixels whose point the last frame did not see on its screen take this frame alone, and so do
// pixels over a texel that shows nothing, but for those between the samples at a reflection's
// outline (motion_near). The blend is a running mean of the frames a pixel gathered, up to
// w / (1 - w) of them, then an exponential blend of weight w (temporal_history).
//
// Upsampling. An RT coarser than the screen holds one sample per block of pixels, on a grid fixed
// to the screen: as the camera moves, the reflected content slides under it and every upsampled
// frame differs from the last (the shimmer of a low RT scale). A history at the RT's size is read
// bilinearly each frame at a motion of a fraction of a texel, which blurs it; at the screen's size
// it keeps what it gathered between the samples. There each pixel counts a frame as much as an RT
// texel's centre lies near it (SAMPLE_SPREAD): as the samples move over the content (with the
// camera, or with temporal_jitter, which moves the RT's grid with them), the pixels gather what
// one frame only interpolates.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;

layout(binding = TEXTURE_REFLECTION) uniform sampler2D current;     // RT size: Resolve's output
layout(binding = TEXTURE_HISTORY) uniform sampler2D history;        // history size: the last frame's blend, bilinear
layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth; // full size (its size only)
layout(binding = TEXTURE_MOTION) uniform sampler2D motions;        // RT size: Resolve's
layout(binding = TEXTURE_HISTORY_SAMPLES) uniform sampler2D history_samples;  // history size, bilinear
layout(rgba16f, binding = IMAGE_OUTPUT) uniform writeonly image2D blended;  // history size
layout(r16f, binding = IMAGE_OUTPUT_THIRD) uniform writeonly image2D blended_samples;  // history size
#if RECORD_REJECTION
// How much of the history the clamp cut away (RGBA distance); 1 where something shows and there
// was no history to use, 0 where nothing shows.
layout(r8, binding = IMAGE_OUTPUT_EXTRA) uniform writeonly image2D rejection;
#endif
uniform ivec2 rt_size;
uniform float history_weight;        // temporal_history, 0 where the history is not usable
uniform float most_samples;          // the most samples' worth a pixel's history keeps: w / (1 - w)
uniform float history_doubt;         // the difference from this frame at a sample at which the history is dropped
// How this frame's share falls with the distance, in pixels, from the pixel to the nearest RT
// sample (temporal.py): exp(-(distance / sample_spread)^2), full at the sample.
uniform float sample_spread;
uniform vec2 target_shift;           // sspr_mirror.glsl's: how far the RT's grid is moved
#include "sspr_motion.glsl"
#include "sspr_tiles.glsl"
#include "sspr_grid.glsl"
const float LEAST_NEARNESS = 1e-3;  // so that a pixel's weights never all vanish
// ON_SAMPLES (temporal.py): the history is at the RT's size and its grid unmoved, so that every
// pixel lies on its texel's sample. A software rasterizer pays for each read, so the pass then
// reads the texel itself where it would read it bilinearly at its centre, and once: the box
// starts at its first neighbour.
#if ON_SAMPLES
const int FIRST_IN_BOX = 1;
#else
const int FIRST_IN_BOX = 0;
#endif
const float LEAST_DOUBT = 0.5;      // of a difference from this frame far from its samples (below)

// Where what the pixel shows was in the last frame, as a motion: its texel's. At a reflection's
// outline, whether the texel nearest a pixel between the samples shows something changes from
// frame to frame (with the jitter, or as the content slides under the RT's grid), and a pixel that
// dropped its history each time it does not would flicker along the outline. So where the texel
// shows nothing (Clear left it no motion) but the bilinear read at the pixel shows something, a
// pixel not on the texel's sample takes the motion of a texel of that read that shows something,
// the pixel's side first. On its sample, this frame saw nothing there: it shows nothing.
vec2 motion_near(ivec2 texel, vec2 on_grid, bool shows, bool on_sample) {
    vec2 motion = texelFetch(motions, texel, 0).xy;
#if !ON_SAMPLES
    // A shown texel's motion can be off the screen too (the last eye did not see its point).
    if (motion.x < MOTION_OFF_SCREEN || !shows || on_sample || texelFetch(current, texel, 0).a > 0.0) return motion;
    ivec2 side = ivec2(sign(on_grid - (vec2(texel) + 0.5)));  // 0 on the texel's centre: no weight that way
    for (int k = 0; k < 3 && motion.x >= MOTION_OFF_SCREEN; ++k) {
        ivec2 step = k == 0 ? ivec2(side.x, 0) : k == 1 ? ivec2(0, side.y) : side;
        // Not the texel itself, nor a diagonal with no weight (it is an axis's step again).
        if (step == ivec2(0) || (k == 2 && (side.x == 0 || side.y == 0))) continue;
        motion = texelFetch(motions, clamp(texel + step, ivec2(0), rt_size - 1), 0).xy;
    }
#endif
    return motion;
}

void main() {
    ivec2 pixel;
    ivec2 history_size = imageSize(blended);  // the screen's, or the RT's (temporal.py)
    if (!listed_texel(pixel) || any(greaterThanEqual(pixel, history_size))) return;
    ivec2 full_size = textureSize(scene_depth, 0);
    // Where the pixel's centre lies on the RT's texel grid, moved with the frame's samples
    // (sspr_mirror.glsl's target_shift), the texel nearest it and how far, in screen pixels, that
    // texel's centre is.
    vec2 on_grid = on_rt_grid(pixel, history_size, rt_size, target_shift);
    ivec2 texel = rt_texel_at(on_grid, rt_size);
    vec2 from_sample = (on_grid - (vec2(texel) + 0.5)) * vec2(full_size) / vec2(rt_size);
    // This frame at the pixel: the RT read bilinearly there (a pixel on a texel's centre reads
    // that texel alone).
#if ON_SAMPLES
    vec4 here = texelFetch(current, texel, 0);
    const float nearness = 1.0;
#else
    vec4 here = textureLod(current, on_grid / vec2(rt_size), 0.0);
    float nearness = max(exp(-dot(from_sample, from_sample) / (sample_spread * sample_spread)), LEAST_NEARNESS);
#endif
    vec4 result = here;
    float samples = nearness;
    float rejected = here.a > 0.0 ? 1.0 : 0.0;  // all of it where something shows and no history is used

    // Weight 0: no history to use (it may hold anything, NaN included), only to seed.
    if (history_weight > 0.0) {
        // Where what the pixel shows was in the last frame: off every uv where it was not seen.
        bool on_sample = all(equal(from_sample, vec2(0.0)));
        vec2 uv = (vec2(pixel) + 0.5) / vec2(history_size) + motion_near(texel, on_grid, here.a > 0.0, on_sample);
        if (all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)))) {
            vec4 low = here, high = here;
            for (int k = FIRST_IN_BOX; k < 5; ++k) {
                ivec2 step = k == 0 ? ivec2(0) : k == 1 ? ivec2(1, 0) : k == 2 ? ivec2(-1, 0) : k == 3 ? ivec2(0, 1) : ivec2(0, -1);
                vec4 neighbour = texelFetch(current, clamp(texel + step, ivec2(0), rt_size - 1), 0);
                // An empty neighbour (nothing reflected there) is nothing this pixel could show:
                // it would let a history of nothing linger where an object's reflection arrives.
                if (neighbour.a > 0.0) {
                    low = min(low, neighbour);
                    high = max(high, neighbour);
                }
            }
            vec4 past = textureLod(history, uv, 0.0);
            vec4 kept = clamp(past, low, high);
            // Where what is kept still differs from this frame by much, it is most likely another
            // surface (a moved object's, at its edge, where the box holds both): trust it less,
            // down to not at all at a difference of history_doubt (temporal.py) at a sample.
            // This frame's value is a sample only as much as a sample lies near the pixel: far from
            // every sample (upsampling, jitter) it is the RT interpolated, which the detail the
            // history gathered between the samples differs from without being another surface. Such
            // a difference counts down to LEAST_DOUBT of its size, not less: a moved object's ghost
            // differs by far more than interpolation does, and goes by the second frame.
            vec4 difference = abs(kept - here);
            float doubt = max(max(difference.r, difference.g), max(difference.b, difference.a))
                        * max(nearness, LEAST_DOUBT);
            float trust = clamp(1.0 - doubt / history_doubt, 0.0, 1.0);
            // A running mean of the samples the pixel gathered, each as much as it is near, of
            // at most most_samples of them (an exponential blend of weight history_weight after
            // that), with the history's share cut down where it is doubted.
            float past_samples = min(textureLod(history_samples, uv, 0.0).r, most_samples);
            float share = trust * past_samples / (past_samples + nearness);
            result = mix(here, kept, share);
            samples = nearness / (1.0 - share);
            rejected = distance(past, kept);
        }
    }
    imageStore(blended, pixel, result);
    imageStore(blended_samples, pixel, vec4(samples));
#if RECORD_REJECTION
    imageStore(rejection, pixel, vec4(rejected));
#endif
}
