"""Making the OpenGL context: the one place that knows about EGL and the driver packages."""

import moderngl

from ..errors import UserError

GL_VERSION = 430  # compute shaders and image atomics
INSTALL_HINT = (
    "install Mesa's EGL and GL drivers (Debian/Ubuntu: "
    "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri), or run ./setup.sh"
)


def create_headless_context() -> moderngl.Context:
    """An OpenGL 4.3 core context with no window, through EGL (Mesa llvmpipe when there is no GPU)."""
    try:
        return moderngl.create_standalone_context(require=GL_VERSION, backend="egl")
    except Exception as error:  # glcontext raises bare Exceptions for every kind of failure
        raise UserError(f"cannot create an OpenGL {GL_VERSION // 100}.{GL_VERSION // 10 % 10} context "
                        f"through EGL ({error}); {INSTALL_HINT}") from None


def renderer_info(ctx: moderngl.Context) -> dict[str, str]:
    return {key: ctx.info[key] for key in ("GL_VENDOR", "GL_RENDERER", "GL_VERSION")}


def is_software_renderer(ctx: moderngl.Context) -> bool:
    """Software rasterizers run compute synchronously and read 0 from time-elapsed queries."""
    renderer = ctx.info["GL_RENDERER"].lower()
    return any(name in renderer for name in ("llvmpipe", "softpipe", "swrast", "lavapipe"))


def upload_matrix(matrix) -> bytes:
    """A float64 column-vector matrix as the column-major float32 bytes GLSL's mat4 expects."""
    return matrix.T.astype("f4").tobytes()
