// Where a source texel's mirror image lands, and which target texels it covers: the math Project
// and Pick share, so that both find the same height and the same footprint for a source, to the bit.
//
// The mirror is one linear map of homogeneous NDC: unproject, reflect about the plane, project
// again, composed on the CPU in double precision (FrameView.mirror_clip_from_ndc), so a source
// costs one matrix product where it would cost two and a divide. The height comes from two rows
// of the unprojection, camera-relative (world minus the camera's position) with the camera's
// height above the plane added in double precision, so a world far from the origin reflects as
// precisely as one at it.
//
// Coverage. A source texel stands for the square of the screen it was rasterized over; the mirror
// maps that square to a quadrilateral of the target, and the source covers the target texels whose
// centres lie inside it. Its corners are where the mirror takes the square's corners: on a surface
// continuous around the source, the mean of the images of the four source centres that share the
// corner (so neighbouring quadrilaterals share their corners and tile the surface's image without
// gap or overlap, however perspective stretches it); at a silhouette or a crease, the corner is
// extrapolated from the source's own image along the sides where the surface continues, or along
// the mapping of a flat, camera-facing patch where it continues on neither. Reading the colour of
// the covering source is then reading the main image where the exact inverse mapping lands, to the
// texel: what the metrics' ceiling does.
#include "screen.glsl"

layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth;  // full size
uniform mat4 mirror_clip_from_ndc;  // clip_from_relative @ mirror @ relative_from_clip (view.py)
uniform vec4 relative_y_from_ndc;   // row y of relative_from_clip
uniform vec4 relative_w_from_ndc;   // row w of it
uniform float camera_height;        // camera y - plane y, > 0 (Project does not run otherwise)
uniform float camera_forward_y;
uniform float lr_stretch_threshold;
uniform float lr_stretch_intensity;
uniform float min_height_per_distance;  // sources lower than this times their distance are on the plane

// Two neighbouring sources lie on one continuous surface when both are geometry, their depths
// (reversed-Z: affine in screen space on a plane, and its relative step that of the distance)
// differ by at most max_depth_step, relative (project.py: a surface turned up to about 86 degrees
// from the view steps less between neighbours; an occluder and what it hides, more) ...
uniform float max_depth_step;
// ... and their images land at most this many texels apart: a larger quadrilateral is a surface
// seen so edge-on that one source says nothing about the texels between.
const float MAX_IMAGE_STEP = 12.0;
// The most target texels a source's quadrilateral may span on each axis.
const int MAX_COVER = 16;

// The source's point, as the mirror sees it: false for background or an image behind the camera.
// Else its height above the plane, its depth and where its image lands in target texels (texel
// i's centre at i + 0.5), LR stretch included.
bool mirror_image(vec2 source_uv, float depth, ivec2 rt_size, out vec2 target, out float height) {
    if (is_background(depth)) return false;
    vec4 ndc_point = ndc_from_depth(source_uv, depth);
    height = dot(relative_y_from_ndc, ndc_point) / dot(relative_w_from_ndc, ndc_point) + camera_height;
    vec4 clip = mirror_clip_from_ndc * ndc_point;
    if (clip.w <= 0.0) return false;
    vec2 ndc = clip.xy / clip.w;
    // Screen LR stretch (after the Unity URP SSPR): perspective leaves the reflection narrower
    // than the screen near the left and right edges; push it outwards there, more for sources
    // high above the plane and for a camera looking down.
    float beyond_threshold = clamp(abs(ndc.x) - lr_stretch_threshold, 0.0, 1.0);
    ndc.x *= 1.0 + max(height, 0.0) * max(-camera_forward_y, 0.0) * beyond_threshold * lr_stretch_intensity;
    target = (ndc * 0.5 + 0.5) * vec2(rt_size);
    return true;
}

// The uv and depth of the full-size depth texel a source texel stands for.
vec2 source_uv(ivec2 source, ivec2 rt_size, out float depth) {
    ivec2 full_size = textureSize(scene_depth, 0);
    ivec2 depth_texel = full_texel_under(source, rt_size, full_size);
    depth = texelFetch(scene_depth, depth_texel, 0).r;
    return (vec2(depth_texel) + 0.5) / vec2(full_size);
}

struct Neighbour {
    bool valid;     // geometry, with an image in front of the camera
    float depth;
    vec2 target;
};

Neighbour neighbour_image(ivec2 source, ivec2 rt_size) {
    Neighbour n;
    n.valid = false;
    n.depth = 0.0;
    n.target = vec2(0.0);
    if (any(lessThan(source, ivec2(0))) || any(greaterThanEqual(source, rt_size))) return n;
    float height;
    vec2 uv = source_uv(source, rt_size, n.depth);
    n.valid = mirror_image(uv, n.depth, rt_size, n.target, height);
    return n;
}

bool continuous(Neighbour a, Neighbour b) {
    return a.valid && b.valid && abs(a.depth - b.depth) <= max_depth_step * max(a.depth, b.depth)
        && distance(a.target, b.target) <= MAX_IMAGE_STEP;
}

// Twice the signed area of a quadrilateral. The mirror reverses orientation: a patch of surface
// that faces the mirror as it faces the camera maps to a quadrilateral of negative area, one that
// turns away from the mirror (a box's top, seen from above) to a positive one.
float signed_area(vec2 a, vec2 b, vec2 c, vec2 d) {
    return (a.x * b.y - b.x * a.y) + (b.x * c.y - c.x * b.y) + (c.x * d.y - d.x * c.y) + (d.x * a.y - a.x * d.y);
}

// The corner shared by the four sources p00, p10, p01, p11 (x, then y, in source texels), as the
// mirror maps it, where the surface runs continuously through it: the mean of their images when
// all four are on one surface (depths continuous pairwise and nearly planar), or the completion of
// the parallelogram of three when the fourth belongs to another surface. Every source that shares
// the corner computes it from the same four values in the same order, so neighbouring
// quadrilaterals meet exactly. `member` says which of the four the corner is shared by.
vec2 shared_corner(Neighbour p00, Neighbour p10, Neighbour p01, Neighbour p11, out bvec4 member) {
    bool bottom = continuous(p00, p10), top = continuous(p01, p11);
    bool left = continuous(p00, p01), right = continuous(p10, p11);
    member = bvec4(false);
    if (bottom && top && left && right && signed_area(p00.target, p10.target, p11.target, p01.target) < 0.0) {
        float twist = abs((p00.depth + p11.depth) - (p10.depth + p01.depth));
        float slope = abs(p10.depth - p00.depth) + abs(p01.depth - p00.depth)
                    + abs(p11.depth - p10.depth) + abs(p11.depth - p01.depth);
        if (twist <= 0.25 * slope + 1e-4 * max(max(p00.depth, p10.depth), max(p01.depth, p11.depth))) {
            member = bvec4(true);
            return 0.25 * ((p00.target + p10.target) + (p01.target + p11.target));
        }
    }
    // Three on one surface, the fourth off it: the corner of the parallelogram the three span.
    if (bottom && left && !(top || right)) {
        member = bvec4(true, true, true, false);
        return 0.5 * (p10.target + p01.target);
    }
    if (bottom && right && !(top || left)) {
        member = bvec4(true, true, false, true);
        return 0.5 * (p00.target + p11.target);
    }
    if (top && left && !(bottom || right)) {
        member = bvec4(true, false, true, true);
        return 0.5 * (p00.target + p11.target);
    }
    if (top && right && !(bottom || left)) {
        member = bvec4(false, true, true, true);
        return 0.5 * (p10.target + p01.target);
    }
    return vec2(0.0);
}

// False where the source reflects nothing: background, at or under the plane, an image behind the
// camera or off the screen. Else its height and the corners of the quadrilateral it covers, in
// target texels, in the order (-,-), (+,-), (+,+), (-,+) of source x and y.
bool mirror_footprint(ivec2 source, ivec2 rt_size, out float height, out vec2 corners[4]) {
    if (any(greaterThanEqual(source, rt_size))) return false;
    float depth;
    vec2 uv = source_uv(source, rt_size, depth);
    vec2 centre;
    if (!mirror_image(uv, depth, rt_size, centre, height)) return false;
    // At or under the plane no mirror shows it; a hair above it (float32 rebuilds a point on the
    // plane that far from the eye with about this error), it would only reflect onto itself.
    float distance_to_eye = 1.0 / dot(relative_w_from_ndc, ndc_from_depth(uv, depth));
    if (height <= min_height_per_distance * distance_to_eye) return false;

    Neighbour around[3][3];  // [x + 1][y + 1]
    for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
            around[dx + 1][dy + 1] = (dx == 0 && dy == 0) ? Neighbour(true, depth, centre)
                                                         : neighbour_image(source + ivec2(dx, dy), rt_size);
        }
    }
    Neighbour self = around[1][1];
    // For the corners the surface does not run through, the image's step per source texel along
    // each axis: the mean of the two one-sided steps where the surface continues alike on both
    // sides, else one of them. A side does not count where the depth steps unlike the other side
    // (a silhouette or a crease there), and where the image folds back (the mirror's own
    // silhouette of a curved surface: what lies beyond turns away from the mirror) only the side
    // the surface faces the mirror on does. Where the surface continues on neither side, the step
    // of a flat patch facing the camera at the source's depth.
    vec2 steps[2][3];  // [axis][0: both sides, 1: plus side, 2: minus side]
    bool usable[2][3];
    for (int axis = 0; axis < 2; ++axis) {
        Neighbour minus = axis == 0 ? around[0][1] : around[1][0];
        Neighbour plus = axis == 0 ? around[2][1] : around[1][2];
        bool m = continuous(minus, self), p = continuous(plus, self);
        float gm = depth - minus.depth, gp = plus.depth - depth;
        if (m && p && abs(gp - gm) > 0.5 * (abs(gp) + abs(gm)) + 1e-4 * depth) {
            m = abs(gm) <= abs(gp);
            p = !m;
        }
        steps[axis][1] = plus.target - centre;
        steps[axis][2] = centre - minus.target;
        steps[axis][0] = 0.5 * (steps[axis][1] + steps[axis][2]);
        usable[axis][1] = p;
        usable[axis][2] = m;
        usable[axis][0] = p && m && dot(steps[axis][1], steps[axis][2]) > 0.0;
        if (!(m || p)) {
            vec2 offset = axis == 0 ? vec2(1.0 / float(rt_size.x), 0.0) : vec2(0.0, 1.0 / float(rt_size.y));
            vec2 moved;
            float moved_height;
            steps[axis][0] = mirror_image(uv + offset, depth, rt_size, moved, moved_height) ? moved - centre : vec2(0.0);
            usable[axis][0] = true;
        }
    }
    vec2 step_along[2] = vec2[2](vec2(0.0), vec2(0.0));
    bool chosen = false;
    for (int i = 0; i < 3 && !chosen; ++i) {
        for (int j = 0; j < 3 && !chosen; ++j) {
            // Facing the mirror: the steps span a parallelogram of negative area (see signed_area).
            if (usable[0][i] && usable[1][j] && steps[0][i].x * steps[1][j].y - steps[0][i].y * steps[1][j].x < 0.0) {
                step_along[0] = steps[0][i];
                step_along[1] = steps[1][j];
                chosen = true;
            }
        }
    }
    const ivec2 corner_sides[4] = ivec2[4](ivec2(-1, -1), ivec2(1, -1), ivec2(1, 1), ivec2(-1, 1));
    for (int c = 0; c < 4; ++c) {
        ivec2 s = corner_sides[c];
        // The corner's four sources, lower left first, and which of them this source is.
        int x0 = min(s.x, 0) + 1, y0 = min(s.y, 0) + 1;
        int self_index = (1 - x0) + 2 * (1 - y0);
        bvec4 member;
        vec2 corner = shared_corner(around[x0][y0], around[x0 + 1][y0], around[x0][y0 + 1], around[x0 + 1][y0 + 1],
                                    member);
        corners[c] = member[self_index] ? corner : centre + 0.5 * (float(s.x) * step_along[0] + float(s.y) * step_along[1]);
    }
    // A surface turned away from the mirror (or edge-on to it) is behind what the mirror shows.
    if (signed_area(corners[0], corners[1], corners[2], corners[3]) >= 0.0) return false;
    vec2 low = min(min(corners[0], corners[1]), min(corners[2], corners[3]));
    vec2 high = max(max(corners[0], corners[1]), max(corners[2], corners[3]));
    return all(lessThan(low, vec2(rt_size))) && all(greaterThan(high, vec2(0.0)));
}

// The target texels whose centres the bounding box of the corners holds, at most MAX_COVER on
// each axis around the source's image.
void cover_bounds(vec2 corners[4], ivec2 rt_size, out ivec2 first, out ivec2 last) {
    vec2 low = min(min(corners[0], corners[1]), min(corners[2], corners[3]));
    vec2 high = max(max(corners[0], corners[1]), max(corners[2], corners[3]));
    first = max(ivec2(ceil(low - 0.5)), ivec2(0));
    last = min(ivec2(floor(high - 0.5)), rt_size - 1);
    last = min(last, first + (MAX_COVER - 1));
}

// Whether a texel centre lies inside the quadrilateral (negative area, as mirror_footprint keeps
// them) or on its border: where two sources share an edge, both cover the texels on it and the
// lower key wins.
bool covers(vec2 corners[4], vec2 point) {
    for (int i = 0; i < 4; ++i) {
        vec2 a = corners[i], b = corners[(i + 1) % 4];
        if ((b.x - a.x) * (point.y - a.y) - (b.y - a.y) * (point.x - a.x) > 0.0) return false;
    }
    return true;
}
