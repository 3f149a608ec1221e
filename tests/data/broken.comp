#version 430
#include "sspr_hash.glsl"
layout(local_size_x = 1) in;
void main() { nope(); }
