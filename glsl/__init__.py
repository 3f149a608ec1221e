"""The GLSL sources, installed with sspr_gl as sspr_gl.glsl (this file only makes the folder a package)."""
