#version 430
// SSPR Sources: one invocation per RT texel; lists the texels whose sample reflects something
// (sspr_mirror.glsl's source_image), for Project, Pick and the dump's quadrilaterals to run over
// (sspr_sources.glsl). The order of the list is the order the atomics ran in; nothing that reads it
// depends on it (Project's and Pick's writes are atomic minimums).
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
#include "sspr_mirror.glsl"
#include "sspr_sources.glsl"

uniform ivec2 rt_size;

void main() {
    ivec2 source = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(source, rt_size))) return;
    vec4 ndc_point;
    float height;
    vec2 centre;
    if (source_image(source, rt_size, textureSize(scene_depth, 0), ndc_point, height, centre)) {
        list_source(source, EVERY_SOURCE);
    }
}
