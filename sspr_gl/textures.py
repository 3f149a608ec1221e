"""Reading the images a scene names (the SSPR_Bump noise), bounded and checked.

An image file's header says how large it is before any pixel is decoded: one larger than
MAX_SIDE on a side is refused at once, as are files Pillow cannot read or calls a decompression
bomb, so that no image can fill the memory or end a run with a traceback.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from .errors import UserError

MAX_SIDE = 4096  # a tiling noise texture needs far less


def _opened(path: Path, where: str) -> Image.Image:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            image = Image.open(path)
    except (OSError, UnidentifiedImageError, Image.DecompressionBombError, Image.DecompressionBombWarning,
            ValueError) as error:
        raise UserError(f"{where}: cannot read {path} as an image: {error}") from None
    width, height = image.size
    if not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
        image.close()
        raise UserError(f"{where}: {path} is {width}x{height}; an image may be at most {MAX_SIDE}x{MAX_SIDE}")
    return image


def check_image(path: Path, where: str) -> None:
    """Refuse what read_rgba would refuse (the image is at most MAX_SIDE a side, so decoding it to
    find a truncated or corrupt file costs little), naming `where` as the user set it."""
    read_rgba(path, where)


def read_rgba(path: Path, where: str) -> np.ndarray:
    """The image as uint8 RGBA (h, w, 4), top row first, as the file holds it."""
    with _opened(path, where) as image:
        try:
            return np.asarray(image.convert("RGBA"))
        except (OSError, ValueError) as error:  # a header that decodes and pixels that do not
            raise UserError(f"{where}: cannot read {path} as an image: {error}") from None
