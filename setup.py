"""The package layout; the metadata is in pyproject.toml.

setuptools finds the code packages itself. glsl/ and scenes/ sit at the top of the repository, where
they are easy to find and edit, and are installed inside the package as sspr_gl.glsl and
sspr_gl.scenes (pyproject.toml maps the folders), so that an installed sspr finds them too.
"""

from setuptools import find_packages, setup

# The scenes' data folders are listed too: setuptools warns of any folder of package data that is
# not a package (each is importable as a namespace package).
setup(packages=[*find_packages(include=["sspr_gl", "sspr_gl.*"]), "sspr_gl.glsl", "sspr_gl.scenes",
                *(f"sspr_gl.scenes.{folder}" for folder in ("meshes", "presets", "textures"))])
