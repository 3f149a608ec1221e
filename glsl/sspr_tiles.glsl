// The tiles a pass over a grid runs over (sspr_tiles.comp lists them through indirect_list.glsl):
// the tiles of GROUP_SIZE x GROUP_SIZE texels (of the RT, or pixels of a temporal history) where
// something may show, each packed as the exact encoding packs a source (sspr_hash.glsl's
// encode_source), one work group of the dispatch over the list to each. The other texels keep
// Clear's values. Declared read-only here, apart from indirect_list.glsl's List, so that a pass
// over the tiles can append to a list of its own (Shown).
#include "indirect_groups.glsl"
#include "sspr_hash.glsl"
layout(std430, binding = STORAGE_TILES) readonly buffer Tiles {
    uint tiles_header[4];  // indirect_list.glsl's part header: the dispatch's groups, then the count
    uint tiles[];
};

// The first texel of the listed tile this work group takes; false in the spare groups of the last
// row.
bool listed_tile(out ivec2 origin) {
    uint tile = list_group();
    bool listed_here = tile < tiles_header[3];
    origin = decode_source(listed_here ? tiles[tile] : 0u) * GROUP_SIZE;
    return listed_here;
}

// The texel of the listed tile this invocation takes, where a work group is the tile's
// GROUP_SIZE x GROUP_SIZE texels; false in the spare groups of the last row.
bool listed_texel(out ivec2 texel) {
    ivec2 origin;
    bool listed_here = listed_tile(origin);
    texel = origin + ivec2(gl_LocalInvocationID.xy);
    return listed_here;
}
