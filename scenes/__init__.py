"""The shipped scenes and their assets, installed with sspr_gl as sspr_gl.scenes (this file only makes the folder a package)."""
