// Where a source texel's mirror image lands: the math Project and Pick share, so that both find
// the same height and the same footprint for a source, to the bit.
//
// The mirror is one linear map of homogeneous NDC: unproject, reflect about the plane, project
// again, composed on the CPU in double precision (FrameView.mirror_clip_from_ndc), so a source
// costs one matrix product where it would cost two and a divide. The height comes from two rows
// of the unprojection, camera-relative (world minus the camera's position) with the camera's
// height above the plane added in double precision, so a world far from the origin reflects as
// precisely as one at it.
#include "screen.glsl"

layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth;  // full size
uniform mat4 mirror_clip_from_ndc;  // clip_from_relative @ mirror @ relative_from_clip (view.py)
uniform vec4 relative_y_from_ndc;   // row y of relative_from_clip
uniform vec4 relative_w_from_ndc;   // row w of it
uniform float camera_height;        // camera y - plane y, > 0 (Project does not run otherwise)
uniform float camera_forward_y;
uniform float lr_stretch_threshold;
uniform float lr_stretch_intensity;

// False where the source has nothing to reflect: background, at or under the plane, or a
// mirror image behind the camera or off the screen. Else its height above the plane and the
// lower-left texel of the 2x2 whose centres surround its mirror image (perspective maps sources
// to targets many-to-one and one-to-none, and the footprint closes the gaps).
bool mirror_footprint(ivec2 source, ivec2 rt_size, out float height, out ivec2 corner) {
    ivec2 full_size = textureSize(scene_depth, 0);
    ivec2 depth_texel = full_texel_under(source, rt_size, full_size);
    float depth = texelFetch(scene_depth, depth_texel, 0).r;
    if (is_background(depth)) return false;

    vec4 ndc_point = ndc_from_depth((vec2(depth_texel) + 0.5) / vec2(full_size), depth);
    height = dot(relative_y_from_ndc, ndc_point) / dot(relative_w_from_ndc, ndc_point) + camera_height;
    if (height <= 0.0) return false;  // at or under the plane: no mirror ever shows it

    vec4 clip = mirror_clip_from_ndc * ndc_point;
    if (clip.w <= 0.0) return false;  // the mirror image is behind the camera
    vec2 ndc = clip.xy / clip.w;

    // Screen LR stretch (after the Unity URP SSPR): perspective leaves the reflection narrower
    // than the screen near the left and right edges; push it outwards there, more for sources
    // high above the plane and for a camera looking down.
    float beyond_threshold = clamp(abs(ndc.x) - lr_stretch_threshold, 0.0, 1.0);
    ndc.x *= 1.0 + height * max(-camera_forward_y, 0.0) * beyond_threshold * lr_stretch_intensity;

    vec2 target_uv = ndc * 0.5 + 0.5;
    if (any(greaterThanEqual(abs(target_uv - 0.5), vec2(0.5)))) return false;
    corner = ivec2(floor(target_uv * vec2(rt_size) - 0.5));
    return true;
}
