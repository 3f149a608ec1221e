#version 430
// SSPR Resolve (the seed's GetReflect): for each texel that shows a source (listed by
// sspr_shown.comp, with the source) fetch the source's colour. The reflection is premultiplied by
// the source's fade, so that bilinear upsampling in the floor pass does not bleed black from empty
// texels.
//
// Where to read it (SURFACE_READ, resolve.py). The source covers the texel, but its sample lies
// where the source's own image lands, up to a texel from the texel's centre (RT scale 1), and
// further at larger RT scales: read there, smooth shading is shown off its place. The texel shows
// the point where its mirror ray meets the source's surface; near the sample the surface is the
// plane through the sample and its neighbours' on the same surface (at a crease, the face the
// mirror sees), and a projective map (the mirror, and NDC itself) keeps planes planes, so the ray
// meets it in one division, in the main view's NDC. That point is read bilinearly where the four
// texels a bilinear read mixes there are the source's surface; elsewhere (at an edge, where the
// surface is not known around the sample, or where the point lands more than a texel from the
// sample) the sample is read as before.
//
// With a temporal history (HISTORY_MOTION) it also writes where each texel's shown point was in
// the last frame (glsl/sspr_motion.glsl): it knows the texel's source, which the temporal pass
// would otherwise find again, holes and all.
layout(local_size_x = LIST_GROUP_SIZE) in;
#include "screen.glsl"
#include "sspr_shown.glsl"
#include "sspr_fade.glsl"

uniform ivec2 rt_size;
layout(binding = TEXTURE_SCENE_COLOR) uniform sampler2D scene_color;           // full size, bilinear
layout(rgba8, binding = IMAGE_OUTPUT) uniform writeonly image2D reflection;   // RT size
uniform bool samples_jittered;  // this frame samples at sample_offset (screen.glsl), a history's jitter

#if SURFACE_READ || HISTORY_MOTION
layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth;  // full size
uniform mat4 mirror_clip_from_ndc;  // its own inverse: the mirror is an involution (view.py)
#endif
#if HISTORY_MOTION
#include "sspr_motion.glsl"
layout(rg32f, binding = IMAGE_OUTPUT_EXTRA) uniform writeonly image2D motion;  // RT size
#endif

#if SURFACE_READ
uniform float max_depth_step;       // sspr_mirror.glsl's: neighbouring samples on one surface
uniform bool read_surface;          // false under an LR stretch (resolve.py)
uniform vec2 target_shift;          // sspr_mirror.glsl's: where the texel's centre is on the screen

// The neighbours a step ahead and a step back along `axis`, and whether each continues the
// source's surface.
void surface_neighbours(ivec2 source, ivec2 axis, vec4 self, ivec2 full_size,
                        out vec4 ahead, out bool ahead_on, out vec4 back, out bool back_on) {
    ahead = source_point(scene_depth, source + axis, rt_size, full_size);
    ahead_on = ahead.w > 0.0 && same_surface(ahead.z, self.z, max_depth_step);
    back = source_point(scene_depth, source - axis, rt_size, full_size);
    back_on = back.w > 0.0 && same_surface(back.z, self.z, max_depth_step);
}

// The plane through the sample and two neighbours, its positive side the main camera's.
vec4 facing_plane(vec4 self, vec4 x_neighbour, vec4 y_neighbour) {
    vec3 normal = cross(x_neighbour.xyz - self.xyz, y_neighbour.xyz - self.xyz);
    normal *= normal.z < 0.0 ? -1.0 : 1.0;  // the main view's eye is NDC's (0, 0, 1, 0)
    return vec4(normal, -dot(normal, self.xyz));
}

// Whether the sample's depth steps alike to a neighbour's (a step `toward` it) and on to the next
// one past it: one face runs through the three.
bool steps_in_line(ivec2 source, ivec2 toward, vec4 self, vec4 neighbour, ivec2 full_size) {
    float past = source_depth(scene_depth, source + 2 * toward, rt_size, full_size);
    return same_surface(past, neighbour.z, max_depth_step) && steps_alike(past - neighbour.z, neighbour.z - self.z, self.z);
}

// Where in the main view the mirror ray of `texel` meets the plane of the winning source's surface
// (through its sample and its neighbours' on the same surface): the point the texel shows, to
// below a texel. False where the source's surface is not known around it, the point is not within
// a texel of the source's, or the main view shows another surface there.
bool surface_point(ivec2 texel, ivec2 source, vec4 self, ivec2 full_size, out vec2 uv) {
    uv = vec2(0.0);
    vec4 ahead_x, back_x, ahead_y, back_y;
    bool ahead_x_on, back_x_on, ahead_y_on, back_y_on;
    surface_neighbours(source, ivec2(1, 0), self, full_size, ahead_x, ahead_x_on, back_x, back_x_on);
    surface_neighbours(source, ivec2(0, 1), self, full_size, ahead_y, ahead_y_on, back_y, back_y_on);
    if (self.w <= 0.0 || !(ahead_x_on || back_x_on) || !(ahead_y_on || back_y_on)) return false;
    // The ray's points, as main-view homogeneous NDC: the target's NDC (x, y, z) through the mirror;
    // `along` is the mirror's eye.
    vec2 ndc = (vec2(texel) + 0.5 + target_shift) / vec2(rt_size) * 2.0 - 1.0;
    vec4 far_end = mirror_clip_from_ndc * vec4(ndc, 0.0, 1.0);
    vec4 along = mirror_clip_from_ndc[2];
    // At a crease (a box's edge) a neighbour may lie on the other face, one the mirror sees from
    // behind (a box's top, from below the floor). The plane through it misplaces the point by up
    // to a texel, and a bilinear read toward it mixes in that face's shading, which the mirror does
    // not show. So the plane is the first through neighbours that continue the surface and that
    // faces the mirror: ahead on both axes where they continue, else the other x, the other y,
    // both; and the read stops at the sample toward a neighbour whose plane faces away.
    bool x_both = ahead_x_on && back_x_on, y_both = ahead_y_on && back_y_on;
    bool x_back = !ahead_x_on, y_back = !ahead_y_on;
    vec4 plane = facing_plane(self, x_back ? back_x : ahead_x, y_back ? back_y : ahead_y);
    bool facing = dot(plane, along) > 0.0;
    vec4 other_x = facing_plane(self, x_back ? ahead_x : back_x, y_back ? back_y : ahead_y);
    vec4 other_y = facing_plane(self, x_back ? back_x : ahead_x, y_back ? ahead_y : back_y);
    bool other_x_faces = dot(other_x, along) > 0.0, other_y_faces = dot(other_y, along) > 0.0;
    bvec2 hidden_beyond = bvec2(x_both && facing && !other_x_faces, y_both && facing && !other_y_faces);
    bvec2 switched = bvec2(false);
    if (!facing && x_both && other_x_faces) {
        plane = other_x;
        switched.x = true;
    } else if (!facing && y_both && other_y_faces) {
        plane = other_y;
        switched.y = true;
    } else if (!facing && x_both && y_both) {
        vec4 other_both = facing_plane(self, x_back ? ahead_x : back_x, y_back ? ahead_y : back_y);
        if (dot(other_both, along) > 0.0) {
            plane = other_both;
            switched = bvec2(true);
        }
    }
    hidden_beyond = bvec2(hidden_beyond.x || switched.x, hidden_beyond.y || switched.y);
    x_back = x_back != switched.x;
    y_back = y_back != switched.y;
    // Switched on an axis, the sample itself may lie on the face the mirror sees from behind (a
    // box's top, its last row before the front): its depth then steps unlike the neighbour used
    // and the one past it. Such a texel shows the face across the crease, which the mirror sees:
    // it reads that neighbour's sample.
    vec4 x_used = x_back ? back_x : ahead_x, y_used = y_back ? back_y : ahead_y;
    bool across_x = switched.x && !steps_in_line(source, ivec2(x_back ? -1 : 1, 0), self, x_used, full_size);
    bool across_y = switched.y && !steps_in_line(source, ivec2(0, y_back ? -1 : 1), self, y_used, full_size);
    if (across_x || across_y) {
        uv = (across_x ? x_used : y_used).xy * 0.5 + 0.5;
        return true;
    }
    float rate = dot(plane, along);
    if (abs(rate) <= 1e-12 * length(plane) * length(along)) return false;
    vec4 hit = far_end - (dot(plane, far_end) / rate) * along;
    if (hit.w <= 0.0) return false;
    vec2 ndc_hit = hit.xy / hit.w;
    // The neighbour not used lies ahead where the back one is used.
    vec2 beyond_side = vec2(x_back ? 1.0 : -1.0, y_back ? 1.0 : -1.0);
    vec2 past_sample = (ndc_hit - self.xy) * beyond_side;
    ndc_hit -= vec2(hidden_beyond) * max(past_sample, 0.0) * beyond_side;
    uv = ndc_hit * 0.5 + 0.5;
    vec2 apart = uv * vec2(rt_size) - (vec2(source) + 0.5);
    if (any(greaterThan(abs(apart), vec2(1.0)))) return false;
    vec4 depths = textureGather(scene_depth, uv);  // the texels a bilinear read there mixes
    return same_surface(depths.x, self.z, max_depth_step) && same_surface(depths.y, self.z, max_depth_step)
        && same_surface(depths.z, self.z, max_depth_step) && same_surface(depths.w, self.z, max_depth_step);
}
#endif

void main() {
    ivec2 texel, source;
    if (!listed_shown(texel, source)) return;
#if SURFACE_READ || HISTORY_MOTION
    vec4 point = source_point(scene_depth, source, rt_size, textureSize(scene_depth, 0));  // its sample's
#endif
#if HISTORY_MOTION
    imageStore(motion, texel, vec4(motion_of(point, mirror_clip_from_ndc * point), 0.0, 0.0));
#endif
    float fade = source_fade(source, rt_size);

    // Sampling the source RT texel's centre bilinearly averages the full-size texels it covers
    // (exactly 2x2 at RTScale 2), which tames the flicker of low RT scales. Jittered (a temporal
    // history's), each frame reads the one texel its sources sampled, the centre's too: the
    // history averages them, each alike.
    vec2 source_uv = (vec2(source) + 0.5) / vec2(rt_size);
    if (samples_jittered) {
        ivec2 full_size = textureSize(scene_color, 0);
        source_uv = (vec2(sampled_texel(source, rt_size, full_size)) + 0.5) / vec2(full_size);
    }
#if SURFACE_READ
    // Where the texel's mirror ray meets the source's surface: the point it shows.
    vec2 surface_uv;
    if (read_surface && surface_point(texel, source, point, textureSize(scene_color, 0), surface_uv)) source_uv = surface_uv;
#endif
    vec3 color = textureLod(scene_color, source_uv, 0.0).rgb;
    imageStore(reflection, texel, vec4(color * fade, fade));
}
