// The list of texels that show a source, which Resolve runs over (sspr_shown.comp makes it): each
// entry the texel and the source it shows, each as x | y << 16. Texels that show nothing keep
// Clear's values.
#define LIST_BINDING STORAGE_SHOWN
#define LIST_ENTRY_UINTS 2
#define LIST_PARTS 1
#include "indirect_list.glsl"

void list_shown(ivec2 texel, ivec2 source) {
    uint first = list_append(0);
    listed[first] = uint(texel.x) | (uint(texel.y) << 16);
    listed[first + 1u] = uint(source.x) | (uint(source.y) << 16);
}

bool listed_shown(out ivec2 texel, out ivec2 source) {
    uint first;
    bool listed_here = list_entry(first);
    uint texel_entry = listed_here ? listed[first] : 0u, source_entry = listed_here ? listed[first + 1u] : 0u;
    texel = ivec2(texel_entry & 0xFFFFu, texel_entry >> 16);
    source = ivec2(source_entry & 0xFFFFu, source_entry >> 16);
    return listed_here;
}
