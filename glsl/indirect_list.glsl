// A list one pass appends to and the next dispatches over (sspr_gl/passes/compute.py's list
// helpers), with the work-group count of that indirect dispatch in front, so that the second pass
// runs only as many invocations as there are entries. Where work is sparse (the texels that
// reflect something, those that show a reflection), a pass over every texel keeps whole groups of
// lanes busy that do nothing, and a CPU's vector lanes run every branch any lane of them reaches
// (docs/design.md, "Only where there is work"). A list may have parts, kinds of entry that the
// pass over it runs one dispatch each, so that lanes side by side do alike work: part 0 fills the
// entries from the front, part 1 from the back, each part with its own header. The includer
// defines LIST_BINDING (its storage binding), LIST_ENTRY_UINTS and LIST_PARTS (1 or 2), and may
// define LIST_GROUP_ENTRIES, how many entries a work group of the dispatch over the list takes: by
// default one for each of its LIST_GROUP_SIZE invocations, 1 where an entry is a tile that a whole
// group works on (sspr_tiles.comp); compute.py defines LIST_GROUP_SIZE and LIST_ROW_GROUPS for every
// shader.
//
// The groups of a dispatch over a part are laid out in rows of LIST_ROW_GROUPS: GL promises only
// 65535 groups along an axis, which one row of 64 entries a group would exceed past about four
// million entries (an RT of 3840x2160 where half its texels reflect).
#include "indirect_groups.glsl"
#ifndef LIST_GROUP_ENTRIES
#define LIST_GROUP_ENTRIES LIST_GROUP_SIZE
#endif
layout(std430, binding = LIST_BINDING) buffer List {
    // Each part's indirect dispatch (x: its groups up to LIST_ROW_GROUPS, y: its rows, z: 1), then
    // its count.
    uint headers[4 * LIST_PARTS];
    uint listed[];  // LIST_ENTRY_UINTS an entry
};
uniform int list_part;  // the part a dispatch over the list runs over

// Where the entry `index` of `part` starts.
uint entry_start(int part, uint index) {
    uint capacity = uint(listed.length()) / uint(LIST_ENTRY_UINTS);
    return (part == 0 ? index : capacity - 1u - index) * uint(LIST_ENTRY_UINTS);
}

// Room for `count` new entries of `part`, taken with one atomic (each atomic on the one counter
// costs a software rasterizer a locked operation, lane by lane): the index of the first, whose
// place is entry_start(part, index), the others' at the indices after it. The order of the
// entries is the order the atomics ran in.
uint list_append_many(int part, uint count) {
    uint index = atomicAdd(headers[4 * part + 3], count);
    // The groups these entries begin (one for each LIST_GROUP_ENTRIES entries), and the rows those
    // begin (one for each LIST_ROW_GROUPS groups): the counts before and after them, rounded up.
    uint group_entries = uint(LIST_GROUP_ENTRIES), row_groups = uint(LIST_ROW_GROUPS);
    uint groups_before = (index + group_entries - 1u) / group_entries;
    uint groups_after = (index + count + group_entries - 1u) / group_entries;
    if (groups_after > groups_before) {
        uint first_row_added = min(groups_after, row_groups) - min(groups_before, row_groups);
        if (first_row_added > 0u) atomicAdd(headers[4 * part], first_row_added);
        uint rows_added = (groups_after + row_groups - 1u) / row_groups - (groups_before + row_groups - 1u) / row_groups;
        if (rows_added > 0u) atomicAdd(headers[4 * part + 1], rows_added);
    }
    return index;
}

// Where a new entry of `part` goes.
uint list_append(int part) {
    return entry_start(part, list_append_many(part, 1u));
}

// Where the entry this invocation of the dispatch over `list_part` takes starts; false past the
// end of the part (the last row's and the last group's spare invocations).
bool list_entry(out uint first) {
    uint index = list_group() * uint(LIST_GROUP_ENTRIES) + gl_LocalInvocationIndex % uint(LIST_GROUP_ENTRIES);
    first = entry_start(list_part, index);
    return index < headers[4 * list_part + 3];
}
