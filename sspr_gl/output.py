"""Writing results: PNGs from OpenGL-ordered arrays, and a set of files that appears whole or not
at all."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from PIL import Image

from .errors import UserError


def table_number(value, digits: int = 3) -> str:
    """A number for a Markdown report's table: `digits` decimals (none from 1000 up), "-" for none."""
    if value is None:
        return "-"
    return f"{value:.{digits}f}" if abs(value) < 1000 else f"{value:.0f}"


def unpremultiply(rgba: np.ndarray) -> np.ndarray:
    """Premultiplied RGBA (as every reflection method gives it) -> the straight alpha of PNG."""
    alpha = rgba[..., 3:]
    rgb = np.divide(rgba[..., :3], alpha, out=np.zeros_like(rgba[..., :3]), where=alpha > 0)
    return np.concatenate([rgb, alpha], axis=-1)


def write_png(path: Path, rgba: np.ndarray) -> None:
    """An RGB or RGBA image in OpenGL texel order (row 0 = bottom) as an 8-bit PNG, top row first."""
    pixels = (np.clip(rgba[::-1], 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
    Image.fromarray(pixels, "RGBA" if pixels.shape[-1] == 4 else "RGB").save(path, format="PNG")


def save_npz(path: Path, arrays: dict) -> None:
    with path.open("wb") as file:  # a file object, so numpy does not append ".npz" to the name
        np.savez_compressed(file, **arrays)


def write_outputs(directory: Path, outputs: dict) -> None:
    """Write every output under a temporary name, then move them all into place."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UserError(f"--out {directory}: cannot create the directory: {error}") from None
    staged = []
    try:
        for name, write in outputs.items():
            temporary = directory / f".{name}.{os.getpid()}.partial"
            staged.append((temporary, directory / name))
            write(temporary)
        for temporary, final in staged:
            os.replace(temporary, final)
    except OSError as error:
        raise UserError(f"--out {directory}: cannot write: {error}") from None
    finally:
        for temporary, _ in staged:
            temporary.unlink(missing_ok=True)
