#version 430
// SSPR Project (the seed's DrawProjectBuffer): one invocation per RT texel, the *source*.
// Reconstructs the world point under it from depth, mirrors it about y = plane_y, projects the
// mirror image back to the screen, and writes the source's hash into the 2x2 texels around it.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_hash.glsl"
#include "screen.glsl"

layout(binding = 0) uniform sampler2D scene_depth;                 // full size
layout(r32ui, binding = 0) uniform uimage2D projection;            // RT size, atomics only

uniform mat4 view_proj;
uniform mat4 inv_view_proj;
uniform float plane_y;
uniform float camera_forward_y;
uniform float lr_stretch_threshold;
uniform float lr_stretch_intensity;
uniform float fade_vertical;
uniform float fade_horizontal;

// 1 inside the screen, falling to 0 over `width` towards an edge; width 0 is a hard edge.
float edge_fade(float distance_to_edge, float width) {
    return width > 0.0 ? smoothstep(0.0, width, distance_to_edge) : 1.0;
}

void main() {
    ivec2 rt_size = imageSize(projection);
    ivec2 source = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(source, rt_size))) return;

    ivec2 full_size = textureSize(scene_depth, 0);
    ivec2 depth_texel = full_texel_under(source, rt_size, full_size);
    float depth = texelFetch(scene_depth, depth_texel, 0).r;
    if (depth >= 1.0) return;  // background: nothing there to reflect

    vec3 position = world_from_depth(inv_view_proj, (vec2(depth_texel) + 0.5) / vec2(full_size), depth);
    vec2 source_uv = (vec2(source) + 0.5) / vec2(rt_size);
    float height = position.y - plane_y;
    if (height <= 0.0) return;  // at or under the plane: no mirror ever shows it

    vec4 clip = view_proj * vec4(position.x, plane_y - height, position.z, 1.0);
    if (clip.w <= 0.0) return;  // the mirror image is behind the camera
    vec2 ndc = clip.xy / clip.w;

    // Screen LR stretch (after the Unity URP SSPR): perspective leaves the reflection narrower
    // than the screen near the left and right edges; push it outwards there, more for sources
    // high above the plane and for a camera looking down.
    float beyond_threshold = clamp(abs(ndc.x) - lr_stretch_threshold, 0.0, 1.0);
    ndc.x *= 1.0 + height * max(-camera_forward_y, 0.0) * beyond_threshold * lr_stretch_intensity;

    vec2 target_uv = ndc * 0.5 + 0.5;
    if (any(greaterThanEqual(abs(target_uv - 0.5), vec2(0.5)))) return;

    // The fade belongs to the source: where sources run out at the top and side edges of the
    // screen, the reflection they make should fade, not stop.
    float fade = edge_fade(1.0 - source_uv.y, fade_vertical)
               * edge_fade(1.0 - abs(source_uv.x * 2.0 - 1.0), fade_horizontal);
    uint hash = encode_hash(source, fade);

    // The 2x2 texels whose centres surround the mirror image: perspective maps sources to
    // targets many-to-one and one-to-none, and the footprint closes the gaps.
    ivec2 corner = ivec2(floor(target_uv * vec2(rt_size) - 0.5));
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 2; ++x) {
            imageAtomicMin(projection, clamp(corner + ivec2(x, y), ivec2(0), rt_size - 1), hash);
        }
    }
}
