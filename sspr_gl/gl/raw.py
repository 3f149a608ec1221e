"""The few GL functions moderngl does not wrap, called through ctypes.

Their addresses come from whichever platform library (EGL, GLX, OSMesa) holds the current
context, so the same call works headless, in the viewer's window and on OSMesa.
"""

import contextlib
import ctypes
import gc
from functools import cache

from ..errors import UserError

# (library, its current-context query, its GetProcAddress), tried in turn.
PLATFORMS = (
    ("libEGL.so.1", "eglGetCurrentContext", "eglGetProcAddress"),
    ("libGL.so.1", "glXGetCurrentContext", "glXGetProcAddressARB"),
    ("libOSMesa.so.8", "OSMesaGetCurrentContext", "OSMesaGetProcAddress"),
)


def _python_frame(function):
    def call(*args):
        # A Python frame of its own, so that a profiler can tell time inside GL from the caller's
        # Python (timing.cpu_side_per_frame): ctypes calls show as neither.
        function(*args)
    return call


@cache
def gl_function(name: str, *argtypes):
    """The GL function `name` of the current context, taking `argtypes` and returning nothing."""
    for library_name, current_query, get_address in PLATFORMS:
        try:
            library = ctypes.CDLL(library_name)
        except OSError:
            continue
        current = getattr(library, current_query)
        current.restype = ctypes.c_void_p
        if not current():
            continue
        lookup = getattr(library, get_address)
        lookup.restype, lookup.argtypes = ctypes.c_void_p, [ctypes.c_char_p]
        address = lookup(name.encode())
        if address:
            return _python_frame(ctypes.CFUNCTYPE(None, *argtypes)(address))
    raise UserError(f"the current OpenGL context offers no {name} (sspr-gl needs OpenGL 4.5, or "
                    f"4.3 with ARB_clip_control and ARB_clear_texture)")


@contextlib.contextmanager
def no_collection():
    """No garbage collection inside: for a raw call that depends on a binding made just before it.
    A context in gc_mode "auto" releases collected moderngl objects whenever Python collects, and
    a release in between can change the binding (seen: a depth texture's re-specification missed
    it, and its framebuffer came out incomplete)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
