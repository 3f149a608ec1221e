"""Making the OpenGL context: the one place that knows about EGL, OSMesa and the driver packages.

The backend is EGL unless asked otherwise, by `create_headless_context(backend)` (the CLI's
--gl-backend) or the SSPR_GL_BACKEND environment variable; OSMesa (gl/osmesa.py) is for machines
where EGL does not work. Both give Mesa's llvmpipe when there is no GPU.
"""

import os

import moderngl

from ..errors import UserError
from .osmesa import OSMesaContext

GL_VERSION = 430  # compute shaders and image atomics
BACKEND_VARIABLE = "SSPR_GL_BACKEND"
INSTALL_HINTS = {
    "egl": "install Mesa's EGL and GL drivers (Debian/Ubuntu: "
           "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri), or run ./setup.sh",
    "osmesa": "install Mesa's off-screen library (Debian/Ubuntu: apt-get install -y libosmesa6), "
              "or run ./setup.sh",
}
BACKENDS = tuple(INSTALL_HINTS)  # the first is the default


def create_headless_context(backend: str | None = None) -> moderngl.Context:
    """An OpenGL 4.3 core context with no window, through `backend` (None: $SSPR_GL_BACKEND, else EGL)."""
    backend = backend or os.environ.get(BACKEND_VARIABLE) or BACKENDS[0]
    if backend not in BACKENDS:
        raise UserError(f"unknown GL backend {backend!r} (from --gl-backend or ${BACKEND_VARIABLE}); "
                        f"choose one of {', '.join(BACKENDS)}")
    major, minor = GL_VERSION // 100, GL_VERSION // 10 % 10
    try:
        if backend == "egl":
            ctx = moderngl.create_standalone_context(require=GL_VERSION, backend="egl")
        else:
            ctx = moderngl.create_standalone_context(require=GL_VERSION, context=OSMesaContext(major, minor))
    except Exception as error:  # glcontext raises bare Exceptions for every kind of failure
        raise UserError(f"cannot create an OpenGL {major}.{minor} context through {backend} ({error}); "
                        f"{INSTALL_HINTS[backend]}") from None
    ctx.extra = {"backend": backend}
    return ctx


def renderer_info(ctx: moderngl.Context) -> dict[str, str]:
    """What render.json and the bench record of the context: how it was made, and the GL strings."""
    return {"backend": ctx.extra["backend"],
            **{key: ctx.info[key] for key in ("GL_VENDOR", "GL_RENDERER", "GL_VERSION")}}


def is_software_renderer(ctx: moderngl.Context) -> bool:
    """Software rasterizers run compute synchronously and read 0 from time-elapsed queries."""
    renderer = ctx.info["GL_RENDERER"].lower()
    return any(name in renderer for name in ("llvmpipe", "softpipe", "swrast", "lavapipe"))


def upload_matrix(matrix) -> bytes:
    """A float64 column-vector matrix as the column-major float32 bytes GLSL's mat4 expects."""
    return matrix.T.astype("f4").tobytes()
