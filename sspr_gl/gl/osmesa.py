"""An OpenGL core context through OSMesa (Mesa's off-screen library, Debian package libosmesa6),
for machines where Mesa is installed but EGL does not work.

glcontext, which makes moderngl's EGL context, has no OSMesa backend, so this is the loader
`moderngl.create_context(context=...)` takes instead: `load_opengl_function`, `__enter__`,
`__exit__` and `release`, with glcontext's meaning (enter makes the context current, exit
unbinds it). It loads libOSMesa with ctypes, asks for a core profile of the requested version,
and makes it current on a 1x1 RGBA buffer: moderngl renders into its own framebuffers, so the
default one only has to exist. Reads and writes nothing else.
"""

import ctypes

LIBRARY = "libOSMesa.so.8"

# From Mesa's include/GL/osmesa.h.
OSMESA_FORMAT = 0x22
OSMESA_RGBA = 0x1908  # GL_RGBA
OSMESA_PROFILE = 0x33
OSMESA_CORE_PROFILE = 0x34
OSMESA_CONTEXT_MAJOR_VERSION = 0x36
OSMESA_CONTEXT_MINOR_VERSION = 0x37
GL_UNSIGNED_BYTE = 0x1401


def _load_library() -> ctypes.CDLL:
    library = ctypes.CDLL(LIBRARY)  # OSError when libosmesa6 is not installed
    library.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
    library.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
    library.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint,
                                          ctypes.c_int, ctypes.c_int]
    library.OSMesaMakeCurrent.restype = ctypes.c_ubyte
    library.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
    library.OSMesaGetProcAddress.restype = ctypes.c_void_p
    library.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
    library.OSMesaDestroyContext.restype = None
    return library


class OSMesaContext:
    """One OSMesa context, current on this thread from the moment it is made."""

    def __init__(self, major: int, minor: int):
        self._library = _load_library()
        attributes = (OSMESA_FORMAT, OSMESA_RGBA, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                      OSMESA_CONTEXT_MAJOR_VERSION, major, OSMESA_CONTEXT_MINOR_VERSION, minor, 0)
        self._handle = self._library.OSMesaCreateContextAttribs((ctypes.c_int * len(attributes))(*attributes), None)
        if not self._handle:
            raise RuntimeError(f"OSMesaCreateContextAttribs gave no OpenGL {major}.{minor} core context")
        self._buffer = (ctypes.c_ubyte * 4)()  # kept alive as long as the context may draw into it
        self.__enter__()

    def load_opengl_function(self, name: str) -> int:
        return self._library.OSMesaGetProcAddress(name.encode()) or 0

    def __enter__(self):
        if not self._library.OSMesaMakeCurrent(self._handle, self._buffer, GL_UNSIGNED_BYTE, 1, 1):
            raise RuntimeError("OSMesaMakeCurrent failed")

    def __exit__(self, *exception):
        self._library.OSMesaMakeCurrent(None, None, GL_UNSIGNED_BYTE, 0, 0)

    def release(self):
        if self._handle:
            self._library.OSMesaDestroyContext(self._handle)
            self._handle = None
