// Which work group of a dispatch over a list (indirect_list.glsl) this is: the groups are laid out
// in rows of LIST_ROW_GROUPS. Apart from the list itself, for a pass that reads one list and
// appends to another (a shader declares one List block).
uint list_group() {
    return gl_WorkGroupID.y * uint(LIST_ROW_GROUPS) + gl_WorkGroupID.x;
}
