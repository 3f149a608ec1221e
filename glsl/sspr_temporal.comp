#version 430
// SSPR temporal history: blend this frame's reflection with the last frame's, reprojected.
//
// What a reflection texel shows is a point of the mirrored scene: the mirror image of its source,
// whose position the source's depth gives. For static geometry a planar mirror makes the
// reprojection exact: the same image, seen from the last frame's camera in the last frame's
// mirror, was at the last frame's screen position of that point. The history is read there (a
// motion vector added to the texel's centre, so that a still camera reads texel centres and blurs
// nothing) and clamped to the box of this texel and its four neighbours in this frame, as temporal anti-aliasing
// does: whatever the history shows that this frame has nowhere near (a disocclusion, a moved
// object, a change of light) is cut back to what is here. Texels that show nothing, or whose
// point the last frame did not see on its screen, take this frame alone. (A Catmull-Rom read of
// the history and a 3x3 box were measured too: a little less error on a fast pan, for twice the
// cost of the pass on llvmpipe, where every texture read counts; docs/design.md.)
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "screen.glsl"
#include "sspr_winner.glsl"

layout(binding = TEXTURE_REFLECTION) uniform sampler2D current;     // RT size: Resolve's output
layout(binding = TEXTURE_HISTORY) uniform sampler2D history;        // RT size: the last frame's blend, bilinear
layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth; // full size
layout(rgba16f, binding = IMAGE_OUTPUT) uniform writeonly image2D blended;
#if RECORD_REJECTION
// How much of the history the clamp cut away (RGBA distance); 1 where something shows and there
// was no history to use, 0 where nothing shows.
layout(r8, binding = IMAGE_OUTPUT_EXTRA) uniform writeonly image2D rejection;
#endif
uniform mat4 mirror_clip_from_ndc;   // this frame's image of a source (view.py)
uniform mat4 history_clip_from_ndc;  // the same point's image in the last frame (view.py)
uniform float history_weight;        // temporal_history, 0 where the history is not usable
uniform float history_doubt;         // the difference from this frame at which the history is dropped

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, rt_size))) return;
    vec4 here = texelFetch(current, texel, 0);
    vec4 result = here;
    float rejected = here.a > 0.0 ? 1.0 : 0.0;  // all of it where something shows and no history is used

    // Weight 0: no history to use (it may hold anything, NaN included), only to seed.
    if (history_weight > 0.0) {
        vec2 centre = (vec2(texel) + 0.5) / vec2(rt_size);
        vec2 motion = vec2(0.0);  // in uv, from this frame's image of what the texel shows to the last frame's
        uint winner = shown_winner(texel);
        bool seen = winner != EMPTY_HASH;
        if (seen) {
            vec4 point = source_point(scene_depth, winner_source(winner), rt_size, textureSize(scene_depth, 0));
            vec4 now = mirror_clip_from_ndc * point;
            vec4 before = history_clip_from_ndc * point;
            seen = point.w > 0.0 && now.w > 0.0 && before.w > 0.0;
            motion = (before.xy / before.w - now.xy / now.w) * 0.5;
        }
        vec2 uv = centre + motion;
        if (seen && all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)))) {
            vec4 low = here, high = here;
            for (int k = 0; k < 4; ++k) {
                ivec2 step = k == 0 ? ivec2(1, 0) : k == 1 ? ivec2(-1, 0) : k == 2 ? ivec2(0, 1) : ivec2(0, -1);
                vec4 neighbour = texelFetch(current, clamp(texel + step, ivec2(0), rt_size - 1), 0);
                // An empty neighbour (nothing reflected there) is nothing this texel could show:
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
            // down to not at all at a difference of history_doubt (temporal.py).
            vec4 difference = abs(kept - here);
            float doubt = max(max(difference.r, difference.g), max(difference.b, difference.a));
            result = mix(here, kept, history_weight * clamp(1.0 - doubt / history_doubt, 0.0, 1.0));
            rejected = distance(past, kept);
        }
    }
    imageStore(blended, texel, result);
#if RECORD_REJECTION
    imageStore(rejection, texel, vec4(rejected));
#endif
}
