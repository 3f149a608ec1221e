// Where the point a reflection texel shows was in the last frame: its motion, in uv, from its
// place in this frame's mirror image to its place in the last frame's, for a temporal history
// (sspr/temporal.py). Resolve finds it, as it knows the texel's source; the temporal pass reads it.
//
// What a reflection texel shows is a point of the mirrored scene: the mirror image of its source,
// whose position the source's depth gives. For static geometry a planar mirror makes the
// reprojection exact: the same image, seen from the last frame's camera in the last frame's
// mirror, was at the last frame's screen position of that point.

// A motion that leaves every uv (the texel's centre lies inside [0, 1]): the last frame did not see
// the point, or nothing shows there. Farther motions are clamped to it, so the texture holds no
// infinity where a point was near the last eye's plane.
// Clear fills the texels that show nothing with it (sspr/targets.py's, which a test holds equal).
const float MOTION_OFF_SCREEN = 2.0;

uniform mat4 history_clip_from_ndc;  // a point's image in the last frame (view.py)

// The motion of a source's point (main-view homogeneous NDC, w = 0 where there is none), whose
// image in this frame's mirror is `now`.
vec2 motion_of(vec4 point, vec4 now) {
    vec4 before = history_clip_from_ndc * point;
    if (point.w <= 0.0 || now.w <= 0.0 || before.w <= 0.0) return vec2(MOTION_OFF_SCREEN);
    vec2 motion = (before.xy / before.w - now.xy / now.w) * 0.5;
    return clamp(motion, -MOTION_OFF_SCREEN, MOTION_OFF_SCREEN);
}
