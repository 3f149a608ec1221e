"""Writing results: PNGs from OpenGL-ordered arrays, and a set of files that appears whole or not
at all, with nothing of an earlier run left beside it."""

from __future__ import annotations

import contextlib
import os
import signal
import tempfile
from collections.abc import Callable, Iterable
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from PIL import Image

from .errors import UserError, what_is_at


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


@contextmanager
def _ctrl_c_held():
    """Ctrl-C waits until the block is done (the set of files is moved into place whole)."""
    held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)


def make_directory(directory: Path, flag: str = "--out") -> None:
    """`directory` and its parents, or UserError naming `flag`."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UserError(f"{flag} {directory}: cannot create the directory: {error}") from None


def check_writable_directory(directory: Path, flag: str = "--out") -> None:
    """Whether a file can be written in `directory` (made for the test and removed again where it
    was not there), else UserError naming `flag`: what a long run checks before it starts, so that
    an output it cannot write ends it at once, not when its work is done."""
    missing = [path for path in (directory, *directory.parents) if what_is_at(path, flag) is None]  # deepest first
    make_directory(directory, flag)
    try:
        with tempfile.TemporaryFile(dir=directory):
            pass
    except OSError as error:
        raise UserError(f"{flag} {directory}: cannot write: {error}") from None
    finally:
        for path in missing:
            with contextlib.suppress(OSError):
                path.rmdir()


def write_outputs(directory: Path, outputs: dict[str, Callable[[Path], None]], owned: Iterable[str] = (),
                  flag: str = "--out") -> None:
    """Write every output under a temporary name, then move them all into place and remove the
    files of `owned` (the names this kind of run may write) that this run does not write, so
    that nothing of an earlier run is left beside its outputs. `flag` is what gave `directory`,
    for the messages."""
    make_directory(directory, flag)
    staged = []
    try:
        for name, write in outputs.items():
            temporary = directory / f".{name}.{os.getpid()}.partial"
            staged.append((temporary, directory / name))
            write(temporary)
        # What a move or a removal could not replace (a directory, a device) is refused before
        # anything moves: the set lands whole or not at all.
        stale = [directory / name for name in set(owned) - set(outputs)]
        for path in [final for _, final in staged] + stale:
            if (path.exists() or path.is_symlink()) and not (path.is_file() or path.is_symlink()):
                raise UserError(f"{flag} {directory}: {path.name} is there and is not a file: remove it")
        with _ctrl_c_held():
            for temporary, final in staged:
                os.replace(temporary, final)
            for path in stale:
                path.unlink(missing_ok=True)
    except OSError as error:
        raise UserError(f"{flag} {directory}: cannot write: {error}") from None
    finally:
        for temporary, _ in staged:
            temporary.unlink(missing_ok=True)
