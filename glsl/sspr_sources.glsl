// The list of sources Project, Pick and the dump's quadrilaterals run over (sspr_sources.comp makes
// it): the RT texels whose sample reflects something (sspr_mirror.glsl's source_image), each as
// x | y << 16.
#define LIST_BINDING STORAGE_SOURCES
#define LIST_ENTRY_UINTS 1
#include "indirect_list.glsl"

void list_source(ivec2 source) {
    listed[list_append()] = uint(source.x) | (uint(source.y) << 16);
}

bool listed_source(out ivec2 source) {
    uint first;
    bool listed_here = list_entry(first);
    uint entry = listed_here ? listed[first] : 0u;
    source = ivec2(entry & 0xFFFFu, entry >> 16);
    return listed_here;
}
