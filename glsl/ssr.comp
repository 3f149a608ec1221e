#version 430
// SSR, the peer SSPR replaces: for each RT texel where the camera sees the floor, the camera ray
// is mirrored at the plane and marched through the depth buffer in screen space, after McGuire &
// Mara 2014 ("Efficient GPU Screen-Space Ray Tracing"): the ray's end points are projected once,
// 1/w is interpolated linearly in screen space (so the depth along the ray is perspective
// correct), the walk steps `stride` full-size pixels at a time for at most `max_steps` steps, a
// hit is where the ray passes behind the depth buffer's surface by less than `thickness`, and
// the last step is refined by bisection. Misses and hidden floor stay transparent.
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "screen.glsl"

layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth;   // full size
layout(binding = TEXTURE_SCENE_COLOR) uniform sampler2D scene_color;   // full size
layout(rgba8, binding = IMAGE_OUTPUT) uniform writeonly image2D reflection;  // RT size, every texel written

uniform mat4 eye_from_world;  // rigid
uniform mat4 clip_from_eye;
uniform mat4 eye_from_clip;
uniform float plane_y;
uniform float near;
uniform int max_steps;
uniform float stride;
uniform float thickness;
uniform float max_distance;

const int REFINE_STEPS = 5;
const float BACKGROUND_DISTANCE = 1e30;

// Distance in front of the camera (eye-space -z) of a depth-buffer value.
float eye_distance(float depth) {
    if (is_background(depth)) return BACKGROUND_DISTANCE;
    vec4 point = eye_from_clip * vec4(0.0, 0.0, depth, 1.0);
    return -point.z / point.w;
}

float scene_distance_at(vec2 pixel) {
    return eye_distance(texelFetch(scene_depth, ivec2(pixel), 0).r);
}

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 rt_size = imageSize(reflection);
    if (any(greaterThanEqual(texel, rt_size))) return;
    ivec2 full_size = textureSize(scene_depth, 0);
    ivec2 full_texel = full_texel_under(texel, rt_size, full_size);
    vec2 uv = (vec2(full_texel) + 0.5) / vec2(full_size);
    vec4 result = vec4(0.0);

    // Where the camera ray through this texel meets the plane, in eye space (the eye is at 0).
    vec4 far_point = eye_from_clip * vec4(uv * 2.0 - 1.0, 1.0, 1.0);
    vec3 direction = normalize(far_point.xyz / far_point.w);
    vec3 normal = mat3(eye_from_world) * vec3(0.0, 1.0, 0.0);
    float eye_height = -dot(normal, (eye_from_world * vec4(0.0, plane_y, 0.0, 1.0)).xyz);
    float falling = -dot(normal, direction);
    // The plane must be below the eye and the ray going down to it, and the floor there must be
    // in front of whatever the depth buffer holds, or nobody sees this reflection.
    if (eye_height > 0.0 && falling > 0.0) {
        vec3 origin = direction * (eye_height / falling);
        if (-origin.z < eye_distance(texelFetch(scene_depth, full_texel, 0).r)) {
            vec3 ray = reflect(direction, normal);
            float ray_length = max_distance;
            if (origin.z + ray.z * ray_length > -near) {
                ray_length = (-near - origin.z) / ray.z;  // keep the end in front of the near plane
            }
            vec4 start_clip = clip_from_eye * vec4(origin, 1.0);
            vec4 end_clip = clip_from_eye * vec4(origin + ray * ray_length, 1.0);
            float k0 = 1.0 / start_clip.w, k1 = 1.0 / end_clip.w;
            vec2 p0 = (start_clip.xy * k0 * 0.5 + 0.5) * vec2(full_size);
            vec2 p1 = (end_clip.xy * k1 * 0.5 + 0.5) * vec2(full_size);
            float step_fraction = stride / max(length(p1 - p0), stride);

            float previous_f = 0.0;
            float previous_distance = start_clip.w;
            for (int i = 1; i <= max_steps; ++i) {
                float f = min(float(i) * step_fraction, 1.0);
                vec2 pixel = mix(p0, p1, f);
                if (any(lessThan(pixel, vec2(0.0))) || any(greaterThanEqual(pixel, vec2(full_size)))) break;
                float ray_distance = 1.0 / mix(k0, k1, f);
                float surface = scene_distance_at(pixel);
                if (max(previous_distance, ray_distance) >= surface
                        && min(previous_distance, ray_distance) <= surface + thickness) {
                    float low = previous_f, high = f;
                    for (int r = 0; r < REFINE_STEPS; ++r) {
                        float middle = 0.5 * (low + high);
                        vec2 at = mix(p0, p1, middle);
                        if (1.0 / mix(k0, k1, middle) >= scene_distance_at(at)) high = middle; else low = middle;
                    }
                    result = vec4(texelFetch(scene_color, ivec2(mix(p0, p1, high)), 0).rgb, 1.0);
                    break;
                }
                if (f >= 1.0) break;
                previous_f = f;
                previous_distance = ray_distance;
            }
        }
    }
    imageStore(reflection, texel, result);
}
