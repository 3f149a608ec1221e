// Where a pixel of a grid laid over the RT (a temporal history's: the RT's own size, or the
// screen's) lies on the RT's texel grid, moved with the frame's samples (sspr_mirror.glsl's
// target_shift), and the RT texel nearest it. The temporal pass reads there, and the Tiles pass
// lists a tile of such a grid by the texels its pixels lie on: one mapping for both, so that the
// tiles hold every pixel that reads near a reflection.
vec2 on_rt_grid(ivec2 pixel, ivec2 grid_size, ivec2 rt_size, vec2 target_shift) {
    vec2 scale = vec2(grid_size) / vec2(rt_size);
    return (vec2(pixel) + 0.5) / scale - target_shift;
}

// Monotonic in the pixel: a tile's pixels lie on the texels between its first's and its last's.
ivec2 rt_texel_at(vec2 on_grid, ivec2 rt_size) {
    return clamp(ivec2(floor(on_grid)), ivec2(0), rt_size - 1);
}
