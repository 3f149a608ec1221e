// A list one pass appends to and the next dispatches over (sspr_gl/passes/compute.py's list
// helpers), with the work-group count of that indirect dispatch in front, so that the second pass
// runs only as many invocations as there are entries. Where work is sparse (the texels that
// reflect something, those that show a reflection), a pass over every texel keeps whole groups of
// lanes busy that do nothing, and a CPU's vector lanes run every branch any lane of them reaches
// (docs/design.md, "Only where there is work"). The includer defines LIST_BINDING (its storage
// binding) and LIST_ENTRY_UINTS.
layout(std430, binding = LIST_BINDING) buffer List {
    uint groups_x;  // the indirect dispatch's (x, y, z): ceil(count / LIST_GROUP_SIZE), 1, 1
    uint groups_y;
    uint groups_z;
    uint count;
    uint listed[];  // LIST_ENTRY_UINTS an entry
};

// Where a new entry goes: listed[index * LIST_ENTRY_UINTS] on. The order of the entries is the
// order the atomics ran in.
uint list_append() {
    uint index = atomicAdd(count, 1u);
    // One more group for each LIST_GROUP_SIZE entries: the first of them counts it.
    if (index % uint(LIST_GROUP_SIZE) == 0u) atomicAdd(groups_x, 1u);
    return index * uint(LIST_ENTRY_UINTS);
}

// The entry this invocation of the dispatch over the list takes; false past the end of the list
// (the last group's spare invocations).
bool list_entry(out uint first) {
    first = gl_GlobalInvocationID.x * uint(LIST_ENTRY_UINTS);
    return gl_GlobalInvocationID.x < count;
}
