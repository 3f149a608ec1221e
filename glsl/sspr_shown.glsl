// The list of texels that show a source, which Resolve runs over (sspr_shown.comp makes it): each
// entry the texel and the source it shows, each packed as the exact encoding packs a source
// (sspr_hash.glsl's encode_source). Texels that show nothing keep Clear's values.
#define LIST_BINDING STORAGE_SHOWN
#define LIST_ENTRY_UINTS 2
#define LIST_PARTS 1
#include "indirect_list.glsl"
#include "sspr_hash.glsl"

// Where the texel and the source of an entry go; `index` from list_append_many.
void store_shown(uint index, ivec2 texel, ivec2 source) {
    uint first = entry_start(0, index);
    listed[first] = encode_source(texel);
    listed[first + 1u] = encode_source(source);
}

bool listed_shown(out ivec2 texel, out ivec2 source) {
    uint first;
    bool listed_here = list_entry(first);
    texel = decode_source(listed_here ? listed[first] : 0u);
    source = decode_source(listed_here ? listed[first + 1u] : 0u);
    return listed_here;
}
