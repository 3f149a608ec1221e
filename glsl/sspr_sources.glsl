// The list of sources Project, Pick and the dump's quadrilaterals run over, each packed as the
// exact encoding packs a source (sspr_hash.glsl's encode_source).
// Part 0 (EVERY_SOURCE): the RT texels whose sample reflects something (sspr_mirror.glsl's
// sample_reflects; sspr_sources.comp makes it). Part 1 (EDGE_SOURCES): those of them with a corner the
// surface does not run through (a silhouette, a crease, a fold, the RT's border), which Project's
// first dispatch over part 0 leaves to a second (sspr_project.comp): there corners are extrapolated
// and silhouettes walked, which lanes inside a surface would otherwise wait for. Every source can
// be in both parts, so the list has room for twice the RT's texels.
#define LIST_BINDING STORAGE_SOURCES
#define LIST_ENTRY_UINTS 1
#define LIST_PARTS 2
#include "indirect_list.glsl"
#include "sspr_hash.glsl"
const int EVERY_SOURCE = 0;
const int EDGE_SOURCES = 1;

// Where a source of `part` goes; `index` from list_append_many.
void store_source(int part, uint index, ivec2 source) {
    listed[entry_start(part, index)] = encode_source(source);
}

void list_source(ivec2 source, int part) {
    store_source(part, list_append_many(part, 1u), source);
}

bool listed_source(out ivec2 source) {
    uint first;
    bool listed_here = list_entry(first);
    source = decode_source(listed_here ? listed[first] : 0u);
    return listed_here;
}
