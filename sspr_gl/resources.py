"""Where the files shipped beside the code live: glsl/ and scenes/ at the top of the repository,
installed as the sspr_gl.glsl and sspr_gl.scenes packages (see pyproject.toml)."""

from functools import cache
from importlib.resources import files
from pathlib import Path


@cache
def glsl_dir() -> Path:
    return Path(str(files("sspr_gl.glsl")))


@cache
def scenes_dir() -> Path:
    return Path(str(files("sspr_gl.scenes")))


def textures_dir() -> Path:
    return scenes_dir() / "textures"


def presets_dir() -> Path:
    return scenes_dir() / "presets"


def shipped_preset_names() -> list[str]:
    return sorted(p.stem for p in presets_dir().glob("*.toml"))


def shipped_scene_names() -> list[str]:
    return sorted(p.stem for p in scenes_dir().glob("*.toml"))


def shipped_texture_names() -> list[str]:
    return sorted(p.stem for p in textures_dir().glob("*.png"))
