#version 430
// Scene pass and planar reference: the objects, baked on load in world space less the scene's
// origin (scene_pass.py: float32 keeps them precise however far the scene is from the world's).
// The planar reference draws them mirrored (clip_from_stored includes the mirror) and clipped to
// the half space dot(clip_plane, p) >= 0; the scene pass leaves clipping off.
uniform mat4 clip_from_stored;
uniform vec4 clip_plane;  // in the same stored coordinates

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_color;

out vec3 v_normal;
out vec3 v_color;

void main() {
    gl_Position = clip_from_stored * vec4(in_position, 1.0);
    gl_ClipDistance[0] = dot(clip_plane, vec4(in_position, 1.0));
    v_normal = in_normal;
    v_color = in_color;
}
