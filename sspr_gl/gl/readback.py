"""Reading textures back into numpy, in OpenGL texel order (row 0 = bottom)."""

import moderngl
import numpy as np


def read_rgba(texture: moderngl.Texture) -> np.ndarray:
    """An RGBA8 (normalised) or RGBA16F texture as float32 (h, w, 4)."""
    width, height = texture.size
    if texture.dtype == "f2":
        return np.frombuffer(texture.read(), np.float16).reshape(height, width, 4).astype(np.float32)
    return np.frombuffer(texture.read(), np.uint8).reshape(height, width, 4).astype(np.float32) / 255.0


def read_depth(texture: moderngl.Texture) -> np.ndarray:
    """A depth texture as float32 (h, w) in [0, 1]."""
    width, height = texture.size
    return np.frombuffer(texture.read(), np.float32).reshape(height, width).copy()


def read_uint(texture: moderngl.Texture) -> np.ndarray:
    """An R32UI texture as uint32 (h, w)."""
    width, height = texture.size
    return np.frombuffer(texture.read(), np.uint32).reshape(height, width).copy()
