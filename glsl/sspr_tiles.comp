#version 430
// SSPR Tiles: one invocation per tile of a grid (GROUP_SIZE x GROUP_SIZE texels of the RT, or
// pixels of a temporal history); lists the tiles that lie within `reach` RT texels of one Project
// wrote a key into, for the pass over that grid to run over those alone (sspr_tiles.glsl reads
// the list). A texel shows a source only within the hole march of a written one
// (sspr_winner.glsl), and the temporal pass's result is 0 wherever its texel and their neighbours
// show nothing: past that reach the passes would only rewrite Clear's values, and a CPU's lanes
// would pay for it (docs/design.md, "Only where there is work").
layout(local_size_x = GROUP_SIZE, local_size_y = GROUP_SIZE) in;
layout(r8ui, binding = IMAGE_WRITTEN_TILES) uniform readonly uimage2D written_tiles;  // RT tiles: Project's
#define LIST_BINDING STORAGE_TILES
#define LIST_ENTRY_UINTS 1
#define LIST_PARTS 1
#define LIST_GROUP_ENTRIES 1  // a group of the pass over the list takes a whole tile
#include "indirect_list.glsl"
#include "sspr_hash.glsl"
uniform ivec2 rt_size;
uniform ivec2 grid_size;      // the grid whose tiles are listed: the RT's, or the history's
uniform vec2 target_shift;    // sspr_mirror.glsl's: how far the RT's grid is moved (0 for the RT's own)
uniform int reach;            // in RT texels around those under the tile
#include "sspr_grid.glsl"

// The RT texel under a texel of the grid, as the temporal pass finds it.
ivec2 rt_texel(ivec2 texel) {
    return rt_texel_at(on_rt_grid(texel, grid_size, rt_size, target_shift), rt_size);
}

void main() {
    ivec2 tile = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(tile * GROUP_SIZE, grid_size))) return;
    ivec2 first = rt_texel(tile * GROUP_SIZE) - reach;
    ivec2 last = rt_texel(min(tile * GROUP_SIZE + GROUP_SIZE, grid_size) - 1) + reach;
    ivec2 first_tile = max(first, ivec2(0)) / GROUP_SIZE;
    ivec2 last_tile = min(last, rt_size - 1) / GROUP_SIZE;
    bool near = false;
    for (int y = first_tile.y; y <= last_tile.y && !near; ++y) {
        for (int x = first_tile.x; x <= last_tile.x && !near; ++x) {
            near = imageLoad(written_tiles, ivec2(x, y)).r != 0u;
        }
    }
    if (near) listed[list_append(0)] = encode_source(tile);
}
