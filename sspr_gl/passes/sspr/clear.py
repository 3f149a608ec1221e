"""SSPR Clear: the driver's own clears, not a compute pass.

Reads: nothing.
Writes: every layer of targets.projection <- the empty value 0xFFFFFFFF (the passes after it
        keep minimums); targets.reflection <- (0, 0, 0, 0); targets.written_tiles <- 0 (Project
        marks the tiles it writes into); with a history, targets.motion <- MOTION_OFF_SCREEN (what
        a texel that shows nothing has: Resolve writes only the others), and this frame's blend,
        its samples' worth and the rejection view <- 0 (what the temporal pass would write far
        from every reflection, where it does not run: tiles.py).

glClearTexImage (the image) and glClearBufferData (the storage buffer) fill memory at the
driver's speed: on llvmpipe about 30 times faster than a compute shader storing the same value
(0.15 against 5.5 ms at 1024x1024), which made Clear as dear as the bench's bandwidth baseline itself.
Being no shader writes, they need no memory barrier before the passes that follow: GL orders
them before later commands. The previous frame's shader writes reach them through the
TEXTURE_UPDATE and BUFFER_UPDATE barrier SSPR issues at the end of each frame.
"""

import ctypes

from ...gl.bindings import StorageBinding
from ...gl.raw import gl_function, no_collection
from .targets import EMPTY_HASH, MOTION_OFF_SCREEN, SSPRTargets

GL_SHADER_STORAGE_BUFFER = 0x90D2
GL_R32UI = 0x8236
GL_RED_INTEGER = 0x8D94
GL_RED = 0x1903
GL_RG = 0x8227
GL_RGBA = 0x1908
GL_FLOAT = 0x1406
GL_UNSIGNED_INT = 0x1405
GL_UNSIGNED_BYTE = 0x1401

EMPTY = ctypes.c_uint32(EMPTY_HASH)
NO_MOTION = (ctypes.c_float * 2)(MOTION_OFF_SCREEN, MOTION_OFF_SCREEN)


def _clear_texture(texture, data_format: int, data_type: int, value) -> None:
    """Every texel (every layer) of `texture` to `value` (NULL: zero)."""
    gl_function("glClearTexImage", ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p)(
        texture.glo, 0, data_format, data_type, value)


class ClearPass:
    def run(self, targets: SSPRTargets):
        if targets.layout.storage == "ssbo":
            clear_buffer_data = gl_function("glClearBufferData", ctypes.c_uint, ctypes.c_uint, ctypes.c_uint,
                                            ctypes.c_uint, ctypes.c_void_p)
            with no_collection():  # glClearBufferData clears the buffer bound to the target
                targets.projection.bind_to_storage_buffer(StorageBinding.PROJECTION)
                clear_buffer_data(GL_SHADER_STORAGE_BUFFER, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT,
                                  ctypes.byref(EMPTY))
        else:
            _clear_texture(targets.projection, GL_RED_INTEGER, GL_UNSIGNED_INT, ctypes.byref(EMPTY))
        _clear_texture(targets.reflection, GL_RGBA, GL_UNSIGNED_BYTE, None)
        _clear_texture(targets.written_tiles, GL_RED_INTEGER, GL_UNSIGNED_BYTE, None)
        if targets.layout.history is not None:
            _clear_texture(targets.motion, GL_RG, GL_FLOAT, ctypes.byref(NO_MOTION))
            _clear_texture(targets.blended, GL_RGBA, GL_FLOAT, None)
            _clear_texture(targets.blended_samples, GL_RED, GL_FLOAT, None)
            if targets.rejection is not None:
                _clear_texture(targets.rejection, GL_RED, GL_UNSIGNED_BYTE, None)
