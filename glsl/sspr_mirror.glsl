// Where a source texel's mirror image lands, and which target texels it covers: the math Project
// and Pick share, so that both find the same height and the same footprint for a source, to the bit
// (and the Sources pass the first part of it, source_image, to list the sources that reflect).
//
// The mirror is one linear map of homogeneous NDC: unproject, reflect about the plane, project
// again, composed on the CPU in double precision (FrameView.mirror_clip_from_ndc), so a source
// costs one matrix product where it would cost two and a divide. The height comes from two rows
// of the unprojection, camera-relative (world minus the camera's position) with the camera's
// height above the plane added in double precision, so a world far from the origin reflects as
// precisely as one at it.
//
// Coverage. A source texel stands for the square of the screen it covers; the mirror maps that
// square to a quadrilateral of the target, and the source covers the target texels whose centres
// lie inside it. Its corners are where the mirror takes the square's corners: on a surface
// continuous around the source, interpolated from the images of the four sources that share the
// corner (so neighbouring quadrilaterals share their corners and tile the surface's image without
// gap or overlap, however perspective stretches it); at a silhouette or a crease, extrapolated
// from the source's own image along the sides where the surface continues, or along the mapping
// of a flat, camera-facing patch where it continues on neither. Of a quadrilateral the mirror's
// own silhouette folds, the part that faces the mirror covers (keep_facing_part); that triangle is
// a chord inside the silhouette's curve, so it misses the texels just past it, which the main view
// saw, and its margin (below) reaches FOLD_MARGIN further. Where two surfaces meet (a silhouette,
// the mirror's silhouette where the next quadrilateral turns away) each side is placed from its
// own samples, and a texel centre between them may be missed by hundredths of a texel: every other
// quadrilateral without a margin has one of CRACK_MARGIN. Reading the colour of the covering
// source is then reading the main image where the exact inverse mapping lands, to the texel: what
// the metrics' ceiling does.
//
// How far an extrapolated side reaches. Toward a nearer surface (the one that hides this one), a
// whole step: the hidden surface goes on behind it, and where both cover a texel the lower wins,
// as everywhere. Toward a farther surface that reflects too (a column before a
// wall), the silhouette: the true edge lies anywhere between this sample and the next, but where
// the edge runs on past many samples (a column's side), the steps of its staircase say where, as
// in morphological antialiasing (Reshetov 2009): a straight edge passes through the middle of each
// step, and half way between its samples in the middle of a run without one. A mirror that
// magnifies the surface turns a quarter texel of error there into a streak of wrong texels, so
// Project follows the edge up to `silhouette_search` samples each way (compiled out at 0: half way
// everywhere). Over the background it follows the edge too, but lets it reach only farther than
// half way: pulled in, an edge leaves empty texels that nothing behind fills, and where a box's
// vertical side meets its slanted bottom edge the walk reads the corner as one line's step and
// would pull the side in. Where the walk's run is straight (silhouette_reach) and its line lies
// short of half way, the part of the quadrilateral from a quarter step past the line out to half
// way is a margin: a texel it alone covers takes the source's key with MARGIN_KEY set
// (sspr_hash.glsl), so it is filled there only where no other source covers it (the texels beside
// a column, where the mirror shows what stands behind it, keep that) and no hole opens. The
// quarter step keeps the texels of a line a little short; over a curved silhouette the line is a
// chord inside the curve, so there is no margin. Over the floor itself (which the mirror does not
// show), half way.
// A sliver, a surface one sample wide across an axis beside a nearer surface (a face seen edge-on
// beside the front it turns from, or a strip of a surface that goes on behind the nearer one),
// says nothing of its width inside its texel but that it holds the sample: taking the width
// uniform between none and the whole texel, and the sample anywhere in it, a point a fraction d
// of a step from the sample is inside with probability (1 - d) - d ln(1 / d), which is over one
// half only below d = 0.19, so its sides away from the nearer surface reach that far (half way
// they made its mirrored quadrilateral a step wide over what lies beside it). Where such a side
// hides a reflecting surface and the silhouette walk finds a step along it (a strip of a column
// that goes on behind a nearer one, its edge slanting), the step places the edge as it does
// elsewhere, and that is taken instead.
//
// The code keeps the 3x3 neighbourhood in named variables, not arrays: a compiler may put an
// array that loops index in memory, which costs a software rasterizer more than all the math.
#include "screen.glsl"
#include "sspr_hash.glsl"

layout(binding = TEXTURE_SCENE_DEPTH) uniform sampler2D scene_depth;  // full size
uniform mat4 mirror_clip_from_ndc;  // clip_from_relative @ mirror @ relative_from_clip (view.py)
uniform vec4 relative_y_from_ndc;   // row y of relative_from_clip
uniform vec4 relative_w_from_ndc;   // row w of it
uniform float camera_height;        // camera y - plane y, > 0 (Project does not run otherwise)
// LR_STRETCH (project.py): 1 where the LR stretch is on (lr_stretch_intensity > 0), 0 (or not
// defined: Sources places no image) compiles it out: the stretch is off by default, and its
// uniform branches cost Project a few per cent on llvmpipe all the same.
#ifndef LR_STRETCH
#define LR_STRETCH 0
#endif
#if LR_STRETCH
uniform float camera_forward_y;
uniform float lr_stretch_threshold;
uniform float lr_stretch_intensity;
#endif
uniform float min_height_per_distance;  // sources lower than this times their view depth are on the plane
// A point's height above the plane times its relative w (relative_w_from_ndc . the point, positive
// in front of the camera and inversely proportional to its view depth): a linear form of its
// homogeneous NDC, composed in double precision (view.py), so that whether a point stands off the
// plane takes one dot product and no division.
uniform vec4 height_w_from_ndc;
// The NDC range a source's image may lie in for its quadrilateral to reach the target: MAX_IMAGE_STEP
// target texels past its edges, on the target's grid (target_shift included; project.py).
uniform vec2 image_ndc_low;
uniform vec2 image_ndc_high;
// How far the target's texel grid is moved from the RT's, in target texels: a jittered frame of a
// temporal history moves it with its samples (temporal.py), so that each texel shows the point
// its sources sampled; 0 otherwise.
uniform vec2 target_shift;

// Two neighbouring sources lie on one continuous surface when both are geometry, their depths
// (reversed-Z: affine in screen space on a plane, and its relative step that of the distance)
// differ by at most max_depth_step, relative (project.py: a surface turned up to about 86 degrees
// from the view steps less between neighbours; an occluder and what it hides, more) ...
uniform float max_depth_step;
// ... and their images land at most MAX_IMAGE_STEP texels apart (a define: project.py).
// The most target texels a source's quadrilateral may span on each axis.
const int MAX_COVER = 16;
// How far a side the surface does not continue past reaches, in steps from the source's image
// (see the header).
const float HALF_WAY = 0.5;
const float BEHIND_REACH = 1.0;
const float SLIVER_REACH = 0.19;

// Where a point whose mirror image has clip coordinates `clip` and that stands `height` above the
// plane lands, in target texels (texel i's centre at i + 0.5), LR stretch included.
vec2 stretched_target(vec4 clip, float height, ivec2 rt_size) {
    vec2 ndc = clip.xy / clip.w;
    // Screen LR stretch (after the Unity URP SSPR): perspective leaves the reflection narrower
    // than the screen near the left and right edges; push it outwards there, more for sources
    // high above the plane and for a camera looking down.
#if LR_STRETCH
    float beyond_threshold = clamp(abs(ndc.x) - lr_stretch_threshold, 0.0, 1.0);
    ndc.x *= 1.0 + max(height, 0.0) * max(-camera_forward_y, 0.0) * beyond_threshold * lr_stretch_intensity;
#endif
    return (ndc * 0.5 + 0.5) * vec2(rt_size) - target_shift;
}

float height_above_plane(vec4 ndc_point) {
    return dot(relative_y_from_ndc, ndc_point) / dot(relative_w_from_ndc, ndc_point) + camera_height;
}

// Whether a point stands off the plane: higher than min_height_per_distance of its view depth
// (project.py: lower, it could only reflect onto itself).
bool off_the_plane(vec4 ndc_point) {
    return dot(height_w_from_ndc, ndc_point) > min_height_per_distance;
}

// A neighbour's image: (target x, target y, depth, 1) where it is geometry with an image in front
// of the camera, else (0, 0, depth, 0). `column` and `row` are the parts of the mirror's matrix
// product its column and its row of the 3x3 share.
vec4 neighbour_image(vec4 column, vec4 row, float ndc_x, float ndc_y, float fetched, bool inside, ivec2 rt_size) {
    float depth = inside ? fetched : 0.0;
    if (is_background(depth)) return vec4(0.0);
    vec4 clip = column + row + mirror_clip_from_ndc[2] * depth;
    if (clip.w <= 0.0) return vec4(0.0, 0.0, depth, 0.0);
    // The LR stretch needs the neighbour's own height; without it the height is not needed.
#if LR_STRETCH
    float height = height_above_plane(vec4(ndc_x, ndc_y, depth, 1.0));
#else
    const float height = 0.0;
#endif
    return vec4(stretched_target(clip, height, rt_size), depth, 1.0);
}

bool continuous(vec4 a, vec4 b) {
    vec2 apart = a.xy - b.xy;
    return a.w > 0.5 && b.w > 0.5 && abs(a.z - b.z) <= max_depth_step * max(a.z, b.z)
        && dot(apart, apart) <= MAX_IMAGE_STEP * MAX_IMAGE_STEP;
}

float cross2(vec2 a, vec2 b) {
    return a.x * b.y - a.y * b.x;
}

// Twice the signed area of a quadrilateral. The mirror reverses orientation: a patch of surface
// that faces the mirror as it faces the camera maps to a quadrilateral of negative area, one that
// turns away from the mirror (a box's top, seen from above) to a positive one.
float signed_area(vec2 a, vec2 b, vec2 c, vec2 d) {
    return cross2(a, b) + cross2(b, c) + cross2(c, d) + cross2(d, a);
}

// The corner shared by the 2x2 cell of sources p00, p10, p01, p11 (x, then y), as the source
// `self` of them (0 to 3 in that order) sees it: false where the surface does not run through it
// for this source. It is where the cell's images, interpolated bilinearly, put the corner of the
// RT texels (`at`: its place between the four sources' samples, which lie at the full-size texels
// under the RT texels, not always at their centres), where all four are on one surface (pairwise
// continuous, facing the mirror and nearly planar: no crease folds the cell); where the fourth
// belongs to another surface, the same with the fourth replaced by the completion of the
// parallelogram of the other three. Every source of the cell finds it from the same values in
// the same order, so neighbouring quadrilaterals meet exactly. `bottom`, `top`, `left`, `right`
// say which sides of the cell are continuous.
bool cell_corner(vec4 p00, vec4 p10, vec4 p01, vec4 p11, bool bottom, bool top, bool left, bool right, int self,
                 vec2 at, out vec2 corner) {
    vec2 q00 = p00.xy, q10 = p10.xy, q01 = p01.xy, q11 = p11.xy;
    bool tiled = false;
    if (bottom && top && left && right) {
        float twist = abs((p00.z + p11.z) - (p10.z + p01.z));
        float slope = abs(p10.z - p00.z) + abs(p01.z - p00.z) + abs(p11.z - p10.z) + abs(p11.z - p01.z);
        bool planar = twist <= 0.25 * slope + 1e-4 * max(max(p00.z, p10.z), max(p01.z, p11.z));
        tiled = planar && signed_area(q00, q10, q11, q01) < 0.0;
    } else {
        // The one source cut off by the two sides that are not continuous, if exactly two are not
        // and they meet at it; this source must be one of the other three.
        int out_of = (!bottom && !left && top && right) ? 0 : (!bottom && !right && top && left) ? 1
                   : (!top && !left && bottom && right) ? 2 : (!top && !right && bottom && left) ? 3 : -1;
        tiled = out_of >= 0 && out_of != self;
        if (out_of == 0) q00 = q10 + q01 - q11;
        if (out_of == 1) q10 = q00 + q11 - q01;
        if (out_of == 2) q01 = q00 + q11 - q10;
        if (out_of == 3) q11 = q10 + q01 - q00;
    }
    corner = mix(mix(q00, q10, at.x), mix(q01, q11, at.x), at.y);
    return tiled;
}

// The image's step per source texel along one axis, for the corners the surface does not run
// through: the mean of the two one-sided steps where the surface continues alike on both sides,
// else the one side that continues (where the depth steps unlike on the two sides, the side that
// steps less: the other is a silhouette or a crease). `known` is false where neither does.
vec2 axis_step(vec4 minus, vec4 self, vec4 plus, bool m, bool p, out vec2 plus_step, out vec2 minus_step,
               out bool plus_ok, out bool minus_ok, out bool known) {
    float gm = self.z - minus.z, gp = plus.z - self.z;
    if (m && p && !steps_alike(gm, gp, self.z)) {
        m = abs(gm) <= abs(gp);
        p = !m;
    }
    plus_step = plus.xy - self.xy;
    minus_step = self.xy - minus.xy;
    plus_ok = p;
    minus_ok = m;
    known = m || p;
    if (m && p && dot(plus_step, minus_step) > 0.0) return 0.5 * (plus_step + minus_step);
    return p ? plus_step : minus_step;
}

// The step of a flat patch facing the camera at the source's depth, one source texel along
// `offset` (in NDC).
vec2 flat_step(vec4 ndc_point, vec2 offset, vec2 centre, float height, ivec2 rt_size) {
    vec4 clip = mirror_clip_from_ndc * (ndc_point + vec4(offset, 0.0, 0.0));
    return clip.w > 0.0 ? stretched_target(clip, height, rt_size) - centre : vec2(0.0);
}

bool left_of(vec2 a, vec2 b, vec2 point) {
    return (b.x - a.x) * (point.y - a.y) - (b.y - a.y) * (point.x - a.x) > 0.0;
}

// Whether a texel centre lies inside the quadrilateral (negative area, as mirror_footprint keeps
// them) or on its border: where two sources share an edge, both cover the texels on it and the
// lower key wins.
bool covers(vec2 c0, vec2 c1, vec2 c2, vec2 c3, vec2 point) {
    return !(left_of(c0, c1, point) || left_of(c1, c2, point) || left_of(c2, c3, point) || left_of(c3, c0, point));
}

#if SILHOUETTE_SEARCH
uniform int silhouette_search;
// WALK_REACH: where a silhouette's reach comes from. 0: the walk. 1: the walk, kept per source for
// Pick (the exact encoding's Project). 2: what Project kept (the exact encoding's Pick and the
// dump's quadrilaterals): the walk is most of a silhouette source's cost, which Pick would pay
// twice. It is kept in half floats, which Project then uses too, so that both place the corners
// alike, to the bit.
// A margin's side is kept negated: the inner reach where the margin starts (see mirror_footprint).
#if WALK_REACH == 1
layout(rg16f, binding = IMAGE_WALK_REACH) uniform writeonly image2D walk_reach;  // RT size
#elif WALK_REACH == 2
layout(rg16f, binding = IMAGE_WALK_REACH) uniform readonly image2D walk_reach;
#endif
// One step of following a silhouette along its run: true where the run ends at `at`, with the
// reach there in steps across (0 where the surface steps back a texel, the edge crossing the last
// sample's column; 1 where it steps out a texel; -1 where it ends, a corner). `previous` is the
// depth of the run's last sample.
bool silhouette_ends(ivec2 at, ivec2 across, ivec2 rt_size, ivec2 full_size, inout float previous, out float reach) {
    reach = -1.0;
    float here = source_depth(scene_depth, at, rt_size, full_size);
    if (!same_surface(here, previous, max_depth_step)) {
        reach = same_surface(source_depth(scene_depth, at - across, rt_size, full_size), previous, max_depth_step) ? 0.0 : -1.0;
        return true;
    }
    if (same_surface(source_depth(scene_depth, at + across, rt_size, full_size), here, max_depth_step)) {
        reach = 1.0;
        return true;
    }
    previous = here;
    return false;
}

// The reach across (toward `across`, where another surface lies behind) at the source texel's two
// corners along (-0.5 and +0.5 texels along): the silhouette is followed both ways in one loop
// (one loop, not two: a software rasterizer pays for every loop at every source) while it keeps
// between the same two columns of samples; the edge is the line from the run's middle (half way)
// to the middle of the step at either end of it, half way toward an end without a step.
// `stepped`: whether either end has a step. `straight`: whether the run goes on at least a sample
// each way and the depth along it is nearly affine (the slopes from the source to the run's last
// samples either way within a half of each other), as a straight edge in 3D images: a curved
// silhouette (a ball's limb) is not, and the line through its steps' middles is a chord inside it.
vec2 silhouette_reach(ivec2 source, ivec2 across, ivec2 along, float depth, ivec2 rt_size, ivec2 full_size,
                      out bool stepped, out bool straight) {
    float back = -1.0, ahead = -1.0;
    float back_end = float(silhouette_search) + 0.5, ahead_end = back_end;
    float back_depth = depth, ahead_depth = depth;
    bool back_open = true, ahead_open = true;
    for (int k = 1; k <= silhouette_search && (back_open || ahead_open); ++k) {
        if (ahead_open && silhouette_ends(source + k * along, across, rt_size, full_size, ahead_depth, ahead)) {
            ahead_open = false;
            ahead_end = float(k) - 0.5;
        }
        if (back_open && silhouette_ends(source - k * along, across, rt_size, full_size, back_depth, back)) {
            back_open = false;
            back_end = float(k) - 0.5;
        }
    }
    stepped = ahead >= 0.0 || back >= 0.0;
    float ahead_run = ahead_end - 0.5, back_run = back_end - 0.5;  // samples in the run each way
    float ahead_slope = (ahead_depth - depth) / max(ahead_run, 1.0), back_slope = (depth - back_depth) / max(back_run, 1.0);
    straight = ahead_run >= 1.0 && back_run >= 1.0
            && abs(ahead_slope - back_slope) <= 0.5 * max(abs(ahead_slope), abs(back_slope)) + 1e-6 * depth;
    float middle = 0.5 * (ahead_end - back_end);
    vec2 reach;
    for (int corner = 0; corner < 2; ++corner) {
        float at = corner == 0 ? -0.5 : 0.5;
        if (at >= middle) reach[corner] = ahead < 0.0 ? HALF_WAY : mix(HALF_WAY, ahead, (at - middle) / (ahead_end - middle));
        else reach[corner] = back < 0.0 ? HALF_WAY : mix(HALF_WAY, back, (middle - at) / (middle + back_end));
    }
    return reach;
}

// Whether `neighbour`, across a side the surface does not continue past, is a surface it hides
// that reflects too: geometry farther away, above the plane (`ndc_xy` is where it is).
bool hides_reflecting(vec4 self, vec4 neighbour, vec2 ndc_xy) {
    if (neighbour.w < 0.5 || neighbour.z >= self.z) return false;  // reversed-Z: farther is smaller
    vec4 ndc_point = vec4(ndc_xy, neighbour.z, 1.0);
    return off_the_plane(ndc_point);
}
#endif

// Whether a neighbour is geometry nearer the camera than the source (reversed-Z: nearer is larger).
bool nearer(vec4 self, vec4 neighbour) {
    return neighbour.w > 0.5 && neighbour.z > self.z;
}

// The reach of a side the surface does not continue past (see the header): a whole step toward a
// nearer surface, else half way.
float side_reach(vec4 self, vec4 neighbour) {
    return nearer(self, neighbour) ? BEHIND_REACH : HALF_WAY;
}

// A surface turned away from the mirror (or edge-on to it) is behind what the mirror shows, so
// only a quadrilateral that faces it (negative area, as in every triangle of its corners) covers
// texels. One the mirror's own silhouette of a curved surface runs through (the fold, where the
// surface turns away) is folded: part of it faces the mirror and reaches the silhouette, part
// does not. It keeps the triangle of its corners that faces the mirror most, as a quadrilateral
// with one corner twice (c2 == c3 or c0 == c1, which no quadrilateral that faces the mirror whole
// has: its every triangle has an area): culled whole, it leaves empty the texels between the last
// quadrilateral that faces the mirror and the silhouette, which the main view saw. False where no
// triangle faces it.
bool keep_facing_part(inout vec2 c0, inout vec2 c1, inout vec2 c2, inout vec2 c3) {
    float a012 = cross2(c1 - c0, c2 - c0), a023 = cross2(c2 - c0, c3 - c0);
    float a013 = cross2(c1 - c0, c3 - c0), a123 = cross2(c2 - c1, c3 - c1);
    if (max(max(a012, a023), max(a013, a123)) < 0.0) return true;
    float most = min(min(a012, a023), min(a013, a123));
    if (most >= 0.0) return false;
    if (most == a012) c3 = c2;
    else if (most == a023) c1 = c0;
    else if (most == a013) c2 = c3;
    else c0 = c1;
    return true;
}

// How far a folded quadrilateral's margin reaches past its triangle, in target texels, and how many
// times its size the triangle may grow to: a sliver's sharp corners would otherwise run far off.
// How far every other quadrilateral's margin reaches past its sides (CRACK_MARGIN: see the header).
// All measured (docs/design.md, Folds and Cracks).
const float FOLD_MARGIN = 0.2;
const float FOLD_MARGIN_MOST_SCALE = 10.0;
const float CRACK_MARGIN = 0.02;

// How far from its image `centre` a source's quadrilateral may reach: twice its farthest
// neighbour's image (a whole step each way, each no longer than that: the corners' rules in the
// header), a texel where no neighbour is geometry.
float footprint_reach(vec2 centre, vec4 n00, vec4 n10, vec4 n20, vec4 n01, vec4 n21, vec4 n02, vec4 n12, vec4 n22) {
    float farthest = 0.0;
    farthest = max(farthest, n00.w > 0.5 ? distance(n00.xy, centre) : 0.0);
    farthest = max(farthest, n10.w > 0.5 ? distance(n10.xy, centre) : 0.0);
    farthest = max(farthest, n20.w > 0.5 ? distance(n20.xy, centre) : 0.0);
    farthest = max(farthest, n01.w > 0.5 ? distance(n01.xy, centre) : 0.0);
    farthest = max(farthest, n21.w > 0.5 ? distance(n21.xy, centre) : 0.0);
    farthest = max(farthest, n02.w > 0.5 ? distance(n02.xy, centre) : 0.0);
    farthest = max(farthest, n12.w > 0.5 ? distance(n12.xy, centre) : 0.0);
    farthest = max(farthest, n22.w > 0.5 ? distance(n22.xy, centre) : 0.0);
    return farthest > 0.0 ? 2.0 * farthest : 1.0;
}

// The triangle a, b, c grown about its incentre so that each side moves `by` outward, or as far as
// FOLD_MARGIN_MOST_SCALE lets it and its corners stay within `reach` of the source's image.
void grow_triangle(inout vec2 a, inout vec2 b, inout vec2 c, float by, vec2 image, float reach) {
    float la = length(b - c), lb = length(c - a), lc = length(a - b), perimeter = la + lb + lc;
    float inradius = abs(cross2(b - a, c - a)) / perimeter;
    vec2 incentre = (la * a + lb * b + lc * c) / perimeter;
    float farthest_corner = max(max(length(a - incentre), length(b - incentre)), length(c - incentre));
    float within_reach = max(1.0, (reach - length(incentre - image)) / farthest_corner);
    float scale = min(min(1.0 + by / inradius, FOLD_MARGIN_MOST_SCALE), within_reach);
    a = incentre + scale * (a - incentre);
    b = incentre + scale * (b - incentre);
    c = incentre + scale * (c - incentre);
}

// The outward normal of the side from a to b (outside is left of each side: negative area).
vec2 outward(vec2 a, vec2 b) {
    vec2 along = normalize(b - a);
    return vec2(-along.y, along.x);
}

// The corner between sides of outward normals n and m, moved so that both sides move `by` outward
// (the miter; at a corner sharper than about 170 degrees it moves less).
vec2 mitred(vec2 corner, vec2 n, vec2 m, float by) {
    return corner + by * (n + m) / max(1.0 + dot(n, m), 0.1);
}

// The quadrilateral (facing the mirror, so convex) with each side moved `by` outward.
void grow_quadrilateral(inout vec2 c0, inout vec2 c1, inout vec2 c2, inout vec2 c3, float by) {
    vec2 n0 = outward(c0, c1), n1 = outward(c1, c2), n2 = outward(c2, c3), n3 = outward(c3, c0);
    c0 = mitred(c0, n3, n0, by);
    c1 = mitred(c1, n0, n1, by);
    c2 = mitred(c2, n1, n2, by);
    c3 = mitred(c3, n2, n3, by);
}

// Whether the point a source samples reflects something: it stands off the plane (at or under it
// no mirror shows it; a hair above it, a small fraction of a texel's footprint there, it is
// geometry lying in the plane, lifted by depth error, and would only reflect onto itself), and its
// mirror image (clip coordinates `image`) lies in front of the mirror's eye and near the target:
// no corner lies farther from the image than the neighbours' images do (at most MAX_IMAGE_STEP
// apart), so an image farther off covers nothing. The image is taken before the LR stretch, which
// only pushes images outward (mirror_footprint's last test takes the stretched quadrilateral).
// Linear tests only: the Sources pass runs this at every RT texel that samples geometry.
bool reflects(vec4 ndc_point, vec4 image) {
    return off_the_plane(ndc_point) && image.w > 0.0 && all(greaterThanEqual(image.xy, image_ndc_low * image.w))
        && all(lessThanEqual(image.xy, image_ndc_high * image.w));
}

// The homogeneous NDC point of the full-size texel `mid` at `depth`, and its mirror image's clip
// coordinates: false over the background.
bool sample_point(ivec2 mid, float depth, ivec2 full_size, out vec4 ndc_point, out vec4 image) {
    ndc_point = vec4((vec2(mid) + 0.5) / vec2(full_size) * 2.0 - 1.0, depth, 1.0);
    image = mirror_clip_from_ndc * ndc_point;
    return !is_background(depth);
}

// Whether the point at full-size texel `mid` and `depth` reflects something (reflects()): the test
// the list of sources Project runs over is made by (glsl/sspr_sources.comp, which reads the depths
// of four sources at once).
bool sample_reflects(ivec2 mid, float depth, ivec2 full_size) {
    vec4 ndc_point, image;
    return sample_point(mid, depth, full_size, ndc_point, image) && reflects(ndc_point, image);
}

// Where a source's own sample's mirror image lands (in target texels), its homogeneous NDC point
// and its height above the plane; false where it reflects nothing (sample_reflects).
bool source_image(ivec2 source, ivec2 rt_size, ivec2 full_size, out vec4 ndc_point, out float height,
                  out vec2 centre) {
    ivec2 mid = sampled_texel(source, rt_size, full_size);
    vec4 image;
    if (!sample_point(mid, texelFetch(scene_depth, mid, 0).r, full_size, ndc_point, image) || !reflects(ndc_point, image)) {
        return false;
    }
    height = height_above_plane(ndc_point);
    centre = stretched_target(image, height, rt_size);
    return true;
}

// DEFER_EDGES: compiled with it, mirror_footprint places only the corners a surface runs through,
// and a source with any other corner (at an edge: most sources have none) reports `at_edge` and
// covers nothing here; Project and Pick then run the code without it over those sources alone
// (sspr_sources.glsl's EDGE_SOURCES), so that the edge's code and its silhouette walk run in
// vectors of lanes that all need them.
#ifndef DEFER_EDGES
#define DEFER_EDGES 0
#endif

// A quadrilateral's margin (see the header): the quadrilateral without it, whose texels take the
// source's own key; those of the whole outside it, the key with MARGIN_KEY set. Every
// quadrilateral that covers anything has one (over the background, past a fold, or the cracks');
// `kind` says which, and inside mirror_footprint whether one has been placed yet.
struct Margin {
    int kind;
    vec2 c0, c1, c2, c3;
};
// What a margin is for (the dump's quad_margin): none placed yet, the cracks', over the background
// past a silhouette's line, past a fold.
const int NO_MARGIN = 0;
const int MARGIN_CRACKS = 1;
const int MARGIN_SILHOUETTE = 2;
const int MARGIN_FOLD = 3;

// How far past the walk's line a margin starts, in steps.
const float MARGIN_START = 0.25;

// The key a source covering the texel centre `point` writes there: `key`, or with MARGIN_KEY set
// where the point lies in the source's margin.
uint texel_key(uint key, Margin margin, vec2 point) {
    return covers(margin.c0, margin.c1, margin.c2, margin.c3, point) ? key : key | MARGIN_KEY;
}

// False where the source reflects nothing: background, at or under the plane, an image behind the
// camera, turned away from the mirror, or off the screen (or, with DEFER_EDGES, where it is at an
// edge: `at_edge`). Else its height and the corners of the quadrilateral it covers, in target
// texels, in the order (-,-), (+,-), (+,+), (-,+) of source x and y, and its margin.
bool mirror_footprint(ivec2 source, ivec2 rt_size, out float height, out vec2 c0, out vec2 c1, out vec2 c2,
                      out vec2 c3, out Margin margin, out bool at_edge) {
    at_edge = false;
    margin.kind = NO_MARGIN;
    if (any(greaterThanEqual(source, rt_size))) return false;
    ivec2 full_size = textureSize(scene_depth, 0);
    ivec2 low = sampled_texel(source - 1, rt_size, full_size);
    ivec2 mid = sampled_texel(source, rt_size, full_size);
    ivec2 high = sampled_texel(source + 1, rt_size, full_size);
    vec3 xs = (vec3(low.x, mid.x, high.x) + 0.5) / float(full_size.x) * 2.0 - 1.0;
    vec3 ys = (vec3(low.y, mid.y, high.y) + 0.5) / float(full_size.y) * 2.0 - 1.0;
    // Where the source's texel's edges lie between the three columns' and rows' samples. Where the
    // RT is the screen every sample is at its texel's centre, half way, exactly as the division
    // below gives it.
#if SAMPLE_STRIDE == 1
    const vec2 at_low = vec2(0.5), at_high = vec2(0.5);
#else
    vec3 sample_x = (vec3(low.x, mid.x, high.x) + 0.5) * (float(rt_size.x) / float(full_size.x));  // in RT texels
    vec3 sample_y = (vec3(low.y, mid.y, high.y) + 0.5) * (float(rt_size.y) / float(full_size.y));
    vec2 edge_low = vec2(source), edge_high = vec2(source + 1);
    vec2 at_low = (edge_low - vec2(sample_x.x, sample_y.x)) / (vec2(sample_x.y, sample_y.y) - vec2(sample_x.x, sample_y.x));
    vec2 at_high = (edge_high - vec2(sample_x.y, sample_y.y)) / (vec2(sample_x.z, sample_y.z) - vec2(sample_x.y, sample_y.y));
#endif

    // The source itself.
    vec4 ndc_point;
    vec2 centre;
    if (!source_image(source, rt_size, full_size, ndc_point, height, centre)) return false;
    float depth = ndc_point.z;
    vec4 n11 = vec4(centre, depth, 1.0);

    // Its eight neighbours.
    bool left_in = source.x > 0, right_in = source.x + 1 < rt_size.x;
    bool below_in = source.y > 0, above_in = source.y + 1 < rt_size.y;
    vec4 column0 = mirror_clip_from_ndc[0] * xs.x, column1 = mirror_clip_from_ndc[0] * xs.y;
    vec4 column2 = mirror_clip_from_ndc[0] * xs.z;
    vec4 row0 = mirror_clip_from_ndc[1] * ys.x + mirror_clip_from_ndc[3];
    vec4 row1 = mirror_clip_from_ndc[1] * ys.y + mirror_clip_from_ndc[3];
    vec4 row2 = mirror_clip_from_ndc[1] * ys.z + mirror_clip_from_ndc[3];
#if SAMPLE_STRIDE == 1
    // The 3x3 are neighbouring full-size texels: four gathers fetch them all.
    vec2 texel_size = 1.0 / vec2(full_size);
    vec4 below_left = textureGather(scene_depth, vec2(mid) * texel_size);             // (x-1..x, y-1..y)
    vec4 below_right = textureGather(scene_depth, (vec2(mid) + vec2(1.0, 0.0)) * texel_size);
    vec4 above_left = textureGather(scene_depth, (vec2(mid) + vec2(0.0, 1.0)) * texel_size);
    vec4 above_right = textureGather(scene_depth, (vec2(mid) + 1.0) * texel_size);
    // A gather's components: x = (i0, j1), y = (i1, j1), z = (i1, j0), w = (i0, j0).
    float d00 = below_left.w, d10 = below_left.z, d20 = below_right.z;
    float d01 = below_left.x, d21 = below_right.y;
    float d02 = above_left.x, d12 = above_left.y, d22 = above_right.y;
#else
    float d00 = texelFetch(scene_depth, ivec2(low.x, low.y), 0).r, d10 = texelFetch(scene_depth, ivec2(mid.x, low.y), 0).r;
    float d20 = texelFetch(scene_depth, ivec2(high.x, low.y), 0).r, d01 = texelFetch(scene_depth, ivec2(low.x, mid.y), 0).r;
    float d21 = texelFetch(scene_depth, ivec2(high.x, mid.y), 0).r, d02 = texelFetch(scene_depth, ivec2(low.x, high.y), 0).r;
    float d12 = texelFetch(scene_depth, ivec2(mid.x, high.y), 0).r, d22 = texelFetch(scene_depth, ivec2(high.x, high.y), 0).r;
#endif
    vec4 n10 = neighbour_image(column1, row0, xs.y, ys.x, d10, below_in, rt_size);
    vec4 n01 = neighbour_image(column0, row1, xs.x, ys.y, d01, left_in, rt_size);
    vec4 n21 = neighbour_image(column2, row1, xs.z, ys.y, d21, right_in, rt_size);
    vec4 n12 = neighbour_image(column1, row2, xs.y, ys.z, d12, above_in, rt_size);
    vec4 n00 = neighbour_image(column0, row0, xs.x, ys.x, d00, left_in && below_in, rt_size);
    vec4 n20 = neighbour_image(column2, row0, xs.z, ys.x, d20, right_in && below_in, rt_size);
    vec4 n02 = neighbour_image(column0, row2, xs.x, ys.z, d02, left_in && above_in, rt_size);
    vec4 n22 = neighbour_image(column2, row2, xs.z, ys.z, d22, right_in && above_in, rt_size);

    // Which neighbouring pairs lie on one surface: xIJ between (I, J) and (I + 1, J), yIJ between
    // (I, J) and (I, J + 1).
    bool x00 = continuous(n00, n10), x10 = continuous(n10, n20), x01 = continuous(n01, n11);
    bool x11 = continuous(n11, n21), x02 = continuous(n02, n12), x12 = continuous(n12, n22);
    bool y00 = continuous(n00, n01), y01 = continuous(n01, n02), y10 = continuous(n10, n11);
    bool y11 = continuous(n11, n12), y20 = continuous(n20, n21), y21 = continuous(n21, n22);

    // The source is the cell's top right in the (-,-) corner's cell, top left in (+,-)'s, bottom
    // left in (+,+)'s and bottom right in (-,+)'s.
    bool shared0 = cell_corner(n00, n10, n01, n11, x00, x01, y00, y10, 3, vec2(at_low.x, at_low.y), c0);
    bool shared1 = cell_corner(n10, n20, n11, n21, x10, x11, y10, y20, 2, vec2(at_high.x, at_low.y), c1);
    bool shared2 = cell_corner(n11, n21, n12, n22, x11, x12, y11, y21, 0, vec2(at_high.x, at_high.y), c2);
    bool shared3 = cell_corner(n01, n11, n02, n12, x01, x02, y01, y11, 1, vec2(at_low.x, at_high.y), c3);
    if (!(shared0 && shared1 && shared2 && shared3)) {
#if DEFER_EDGES
        at_edge = true;
        return false;
#else
        // Some corner the surface does not run through (most sources have none): there the corner
        // is half a step along each axis from the source's image.
        vec2 px, mx, py, my;
        bool px_ok, mx_ok, py_ok, my_ok, x_known, y_known;
        vec2 step_x = axis_step(n01, n11, n21, x01, x11, px, mx, px_ok, mx_ok, x_known);
        vec2 step_y = axis_step(n10, n11, n12, y10, y11, py, my, py_ok, my_ok, y_known);
        if (!x_known) step_x = flat_step(ndc_point, vec2(2.0 / float(rt_size.x), 0.0), centre, height, rt_size);
        if (!y_known) step_y = flat_step(ndc_point, vec2(0.0, 2.0 / float(rt_size.y)), centre, height, rt_size);
        if (cross2(step_x, step_y) >= 0.0) {
            // Folded (the mirror's own silhouette of a curved surface: beyond it the surface turns
            // away from the mirror): of the one-sided pairs, the first that faces the mirror.
            if (px_ok && py_ok && cross2(px, py) < 0.0) { step_x = px; step_y = py; }
            else if (px_ok && my_ok && cross2(px, my) < 0.0) { step_x = px; step_y = my; }
            else if (mx_ok && py_ok && cross2(mx, py) < 0.0) { step_x = mx; step_y = py; }
            else if (mx_ok && my_ok && cross2(mx, my) < 0.0) { step_x = mx; step_y = my; }
        }
        // Each side's reach at its two corners, (-, +) along the other axis; where the surface
        // continues, half way (the shared corners' place, where the cell could not give it).
        vec2 right = vec2(x11 ? HALF_WAY : side_reach(n11, n21)), left = vec2(x01 ? HALF_WAY : side_reach(n11, n01));
        vec2 up = vec2(y11 ? HALF_WAY : side_reach(n11, n12)), down = vec2(y10 ? HALF_WAY : side_reach(n11, n10));
        // A sliver beside a nearer surface (see the header): its sides away from that surface
        // reach SLIVER_REACH.
        bool x_sliver = !x_known && (nearer(n11, n21) || nearer(n11, n01));
        bool y_sliver = !y_known && (nearer(n11, n12) || nearer(n11, n10));
        if (x_sliver && !nearer(n11, n21)) right = vec2(SLIVER_REACH);
        if (x_sliver && !nearer(n11, n01)) left = vec2(SLIVER_REACH);
        if (y_sliver && !nearer(n11, n12)) up = vec2(SLIVER_REACH);
        if (y_sliver && !nearer(n11, n10)) down = vec2(SLIVER_REACH);
#if SILHOUETTE_SEARCH
        // One silhouette a source at most (one loop: see silhouette_reach): the first side that
        // hides a reflecting surface, else the first over the background (on the RT), where the
        // edge may only reach farther than half way (see the header). A sliver's side keeps its
        // reach unless the walk found a step to place its edge by, and over the background always.
        int hiding = !x11 && hides_reflecting(n11, n21, vec2(xs.z, ys.y)) ? 0
                   : !x01 && hides_reflecting(n11, n01, vec2(xs.x, ys.y)) ? 1
                   : !y11 && hides_reflecting(n11, n12, vec2(xs.y, ys.z)) ? 2
                   : !y10 && hides_reflecting(n11, n10, vec2(xs.y, ys.x)) ? 3 : -1;
        bool over_background = hiding < 0;
        if (over_background) {
            hiding = !x11 && right_in && is_background(n21.z) ? 0 : !x01 && left_in && is_background(n01.z) ? 1
                   : !y11 && above_in && is_background(n12.z) ? 2 : !y10 && below_in && is_background(n10.z) ? 3 : -1;
        }
        vec2 inner_reach = vec2(0.0);
        if (hiding >= 0) {
            // The side's reach, negated where the side has a margin: then the inner reach.
#if WALK_REACH == 2
            vec2 kept = imageLoad(walk_reach, source).xy;
#else
            ivec2 across = hiding == 0 ? ivec2(1, 0) : hiding == 1 ? ivec2(-1, 0) : hiding == 2 ? ivec2(0, 1) : ivec2(0, -1);
            bool stepped, straight;
            vec2 walked = silhouette_reach(source, across, ivec2(across.y != 0, across.x != 0), depth, rt_size,
                                           full_size, stepped, straight);
            vec2 reach = over_background ? max(walked, vec2(HALF_WAY)) : walked;
            bool sliver = hiding < 2 ? x_sliver : y_sliver;
            vec2 kept = hiding == 0 ? right : hiding == 1 ? left : hiding == 2 ? up : down;
            if (!sliver || (stepped && !over_background)) kept = reach;
            if (over_background && !sliver && straight && any(lessThan(walked, reach))) {
                kept = -min(walked + MARGIN_START, reach);  // at least MARGIN_START: negative
            }
#if WALK_REACH == 1
            kept = unpackHalf2x16(packHalf2x16(kept));
            imageStore(walk_reach, source, vec4(kept, 0.0, 0.0));
#endif
#endif
            margin.kind = kept.x < 0.0 ? MARGIN_SILHOUETTE : NO_MARGIN;
            inner_reach = -kept;
            // A margin's reach is half way wherever the walk's line was short of it, else the line.
            vec2 side = margin.kind == MARGIN_SILHOUETTE ? max(inner_reach, vec2(HALF_WAY)) : kept;
            if (hiding == 0) right = side;
            else if (hiding == 1) left = side;
            else if (hiding == 2) up = side;
            else down = side;
        }
        if (margin.kind == MARGIN_SILHOUETTE) {
            vec2 inner_right = hiding == 0 ? inner_reach : right, inner_left = hiding == 1 ? inner_reach : left;
            vec2 inner_up = hiding == 2 ? inner_reach : up, inner_down = hiding == 3 ? inner_reach : down;
            margin.c0 = shared0 ? c0 : centre - inner_left.x * step_x - inner_down.x * step_y;
            margin.c1 = shared1 ? c1 : centre + inner_right.x * step_x - inner_down.y * step_y;
            margin.c2 = shared2 ? c2 : centre + inner_right.y * step_x + inner_up.y * step_y;
            margin.c3 = shared3 ? c3 : centre - inner_left.y * step_x + inner_up.x * step_y;
            if (!keep_facing_part(margin.c0, margin.c1, margin.c2, margin.c3)) margin.kind = NO_MARGIN;
        }
#endif
        if (!shared0) c0 = centre - left.x * step_x - down.x * step_y;
        if (!shared1) c1 = centre + right.x * step_x - down.y * step_y;
        if (!shared2) c2 = centre + right.y * step_x + up.y * step_y;
        if (!shared3) c3 = centre - left.y * step_x + up.x * step_y;
#endif
    }
    if (!keep_facing_part(c0, c1, c2, c3)) return false;
    if (margin.kind == NO_MARGIN) {
        // What it covers is the inner quadrilateral; grown, the whole (a fold's triangle keeps its
        // corner twice).
        margin = Margin(c2 != c3 && c0 != c1 ? MARGIN_CRACKS : MARGIN_FOLD, c0, c1, c2, c3);
        if (margin.kind == MARGIN_CRACKS) {
            grow_quadrilateral(c0, c1, c2, c3, CRACK_MARGIN);
        } else {
            float reach = footprint_reach(centre, n00, n10, n20, n01, n21, n02, n12, n22);
            if (c2 == c3) {
                grow_triangle(c0, c1, c2, FOLD_MARGIN, centre, reach);
                c3 = c2;
            } else {
                grow_triangle(c1, c2, c3, FOLD_MARGIN, centre, reach);
                c0 = c1;
            }
        }
    }
    vec2 lowest = min(min(c0, c1), min(c2, c3)), highest = max(max(c0, c1), max(c2, c3));
    return all(lessThan(lowest, vec2(rt_size))) && all(greaterThan(highest, vec2(0.0)));
}

// The target texels whose centres the bounding box of the corners holds, at most MAX_COVER on
// each axis.
void cover_bounds(vec2 c0, vec2 c1, vec2 c2, vec2 c3, ivec2 rt_size, out ivec2 first, out ivec2 last) {
    vec2 lowest = min(min(c0, c1), min(c2, c3)), highest = max(max(c0, c1), max(c2, c3));
    first = max(ivec2(ceil(lowest - 0.5)), ivec2(0));
    last = min(ivec2(floor(highest - 0.5)), rt_size - 1);
    last = min(last, first + (MAX_COVER - 1));
}
