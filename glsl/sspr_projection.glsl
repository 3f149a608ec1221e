// The projection buffer, as an r32ui image array or a storage buffer (PROJECTION_SSBO is 0 or
// 1): the passes reach it only through these functions, so both hold the same values in the
// same places. It has one layer per value the encoding keeps per texel (see sspr_hash.glsl).
uniform ivec2 rt_size;

#if PROJECTION_SSBO
layout(std430, binding = STORAGE_PROJECTION) buffer Projection { uint projection[]; };

int projection_index(ivec2 texel, int layer) {
    return (layer * rt_size.y + texel.y) * rt_size.x + texel.x;
}
uint projection_load(ivec2 texel, int layer) { return projection[projection_index(texel, layer)]; }
void projection_min(ivec2 texel, int layer, uint value) { atomicMin(projection[projection_index(texel, layer)], value); }
#else
layout(r32ui, binding = IMAGE_PROJECTION) uniform uimage2DArray projection;

uint projection_load(ivec2 texel, int layer) { return imageLoad(projection, ivec3(texel, layer)).r; }
void projection_min(ivec2 texel, int layer, uint value) { imageAtomicMin(projection, ivec3(texel, layer), value); }
#endif

const int PROJECTION_LAYERS = ENCODING_EXACT + 1;
