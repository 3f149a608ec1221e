"""Reading the images a scene names (the SSPR_Bump noise), bounded and checked.

An image file's header says how large it is before any pixel is decoded: one larger than
MAX_SIDE on a side is refused at once, as are files Pillow cannot read or calls a decompression
bomb, so that no image can fill the memory or end a run with a traceback.
"""

from __future__ import annotations

import warnings
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from .errors import UserError

MAX_SIDE = 4096  # a tiling noise texture needs far less


class _Unreadable(Exception):
    """What is wrong with an image file, for read_rgba to name where the user set it."""


@contextmanager
def _pillow_quiet():
    """Pillow's warnings about what it reads (corrupt EXIF data, an odd palette) unsaid: the
    image is read or refused in one line; but a decompression bomb's warning is an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        warnings.simplefilter("error", Image.DecompressionBombWarning)
        yield


def _opened(path: Path) -> Image.Image:
    try:
        with _pillow_quiet():
            image = Image.open(path)
    except (OSError, UnidentifiedImageError, Image.DecompressionBombError, Image.DecompressionBombWarning,
            ValueError) as error:
        raise _Unreadable(f"cannot read {path} as an image: {error}") from None
    width, height = image.size
    if not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
        image.close()
        raise _Unreadable(f"{path} is {width}x{height}; an image may be at most {MAX_SIDE}x{MAX_SIDE}")
    return image


# One file's pixels, decoded once per version of it (its modification time and size): a parameter
# check decodes the file, and the pass that uses it, or the next check (each change of a viewer
# control checks every parameter), reads the same pixels again.
@lru_cache(maxsize=1)
def _decoded(path: Path, modified_ns: int, size: int) -> np.ndarray:
    with _opened(path) as image:
        try:
            with _pillow_quiet():
                pixels = np.asarray(image.convert("RGBA"))
        except (OSError, ValueError) as error:  # a header that decodes and pixels that do not
            raise _Unreadable(f"cannot read {path} as an image: {error}") from None
    pixels.setflags(write=False)  # shared by every caller
    return pixels


def check_image(path: Path, where: str) -> None:
    """Refuse what read_rgba would refuse (the image is at most MAX_SIDE a side, so decoding it to
    find a truncated or corrupt file costs little, and once), naming `where` as the user set it."""
    read_rgba(path, where)


def read_rgba(path: Path, where: str) -> np.ndarray:
    """The image as uint8 RGBA (h, w, 4), top row first, as the file holds it (read-only)."""
    try:
        stat = path.stat()
        return _decoded(path, stat.st_mtime_ns, stat.st_size)
    except OSError as error:  # gone since it was named
        raise UserError(f"{where}: cannot read {path} as an image: {error}") from None
    except _Unreadable as problem:
        raise UserError(f"{where}: {problem}") from None
