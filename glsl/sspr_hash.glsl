// What the projection buffer holds, in each encoding (ENCODING_EXACT is 0 or 1).
//
// seed: layer 0 holds the seed's hash of the source, y (12 bits) above x (12 bits), with the low
//   7 bits zero: source rows count from the bottom (OpenGL order), so for an upright camera the
//   smallest hash at a texel is the source nearest the plane, the one a mirror shows in front.
//   (The seed's listing keeps the source's fade in the low bits; here Resolve finds the fade from
//   the source's position, as the exact encoding must, so the hash orders by position alone.)
// exact: layer 0 holds the height above the plane of the nearest source, as float bits (for
//   non-negative floats the bit patterns sort as the numbers do, so a uint min is a float min),
//   and layer 1 the source that has that height, x (16 bits) | y (16 bits) << 16. Along every
//   reflected ray the height grows with distance, so the lowest source is the first one hit,
//   whatever the camera's roll or pitch.
// In both, the top bit (a hash's spare bit, a height's sign) is MARGIN_KEY: a source's key with it
//   set is above every key without it, so where a source covers a texel only by its margin
//   (sspr_mirror.glsl) it wins only where no other source covers the texel.
const uint EMPTY_HASH = 0xFFFFFFFFu;  // the clear value; an atomic min keeps anything below it
const uint MARGIN_KEY = 0x80000000u;

uint encode_hash(ivec2 source) {
    return (uint(source.y) << 19) | (uint(source.x) << 7);
}

ivec2 hash_source(uint hash) {
    return ivec2((hash >> 7) & 0xFFFu, (hash >> 19) & 0xFFFu);
}

uint encode_source(ivec2 source) {
    return uint(source.x) | (uint(source.y) << 16);
}

ivec2 decode_source(uint record) {
    return ivec2(record & 0xFFFFu, record >> 16);
}
