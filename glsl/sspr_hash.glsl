// The seed's projection hash: source y (12 bits) | source x (12 bits) | fade (8 bits).
// Source texels are in OpenGL order (row 0 at the bottom), so for an upright camera the smallest
// hash at a texel is the source nearest the plane: the one a mirror shows in front.
const uint EMPTY_HASH = 0xFFFFFFFFu;  // the clear value; imageAtomicMin keeps anything below it

uint encode_hash(ivec2 source, float fade) {
    return (uint(source.y) << 20) | (uint(source.x) << 8) | uint(round(clamp(fade, 0.0, 1.0) * 255.0));
}

ivec2 hash_source(uint hash) {
    return ivec2((hash >> 8) & 0xFFFu, hash >> 20);
}

float hash_fade(uint hash) {
    return float(hash & 0xFFu) / 255.0;
}
