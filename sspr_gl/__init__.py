"""sspr-gl: Screen Space Planar Reflections with OpenGL 4.3 compute shaders.

The public API, for embedding the renderer:

    from sspr_gl import Renderer, create_headless_context, load_scene, parse_params

    scene = load_scene("hall")                 # a shipped scene's name, or a path to a .toml file
    renderer = Renderer(create_headless_context(), scene)
    frame = renderer.render((640, 360), parse_params(["rt_scale=1"], scene.params))
    frame.final                                # float32 (360, 640, 4), row 0 at the bottom

- `Renderer(ctx, scene)`: the GPU side of one scene. `render(size, params, camera)` draws a
  frame and reads it back as a `Frame`; `draw` draws without reading back (for a window).
- `load_scene(name_or_path)` -> `Scene`; `Camera(position, target, up, fov_y, near, far)`.
- `Params`, every parameter with its default; `parse_params(["name=value", ...], base)` makes
  them from strings as `--set` takes them; `Params.replace(name=value)` from Python values.
- `create_headless_context(backend=None)`: an OpenGL 4.3 context through EGL or OSMesa.
- `UserError`: what every bad input raises, with a message that names the file, key or value.
"""

from .errors import UserError
from .frame import Frame, Renderer
from .gl.context import create_headless_context
from .params import Params, parse_params
from .scene import Camera, Scene, load_scene

__all__ = ["Camera", "Frame", "Params", "Renderer", "Scene", "UserError", "create_headless_context", "load_scene",
           "parse_params"]
