"""Where the files shipped beside the code live: glsl/ and scenes/ at the top of the repository,
installed as the sspr_gl.glsl and sspr_gl.scenes packages (see pyproject.toml)."""

from functools import cache
from importlib.resources import files
from pathlib import Path

CHECKOUT = Path(__file__).resolve().parent.parent


def _shipped(package: str, folder: str) -> Path:
    """The installed package's folder; run from a checkout that is not installed editable (`python
    app.py` there, with the wheel or nothing installed), where sspr_gl has no such subpackage, the
    checkout's own."""
    try:
        return Path(str(files(package)))
    except ModuleNotFoundError:
        return CHECKOUT / folder


@cache
def glsl_dir() -> Path:
    return _shipped("sspr_gl.glsl", "glsl")


@cache
def scenes_dir() -> Path:
    return _shipped("sspr_gl.scenes", "scenes")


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
