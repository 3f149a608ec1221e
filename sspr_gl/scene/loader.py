"""TOML scene files -> Scene, with errors that name the file and the key.

A scene file names only what the scene needs:

    background = [r, g, b]                       # optional
    [camera]  position, target, up, fov_y (degrees), near, far
    [light]   direction, color, ambient
    [floor]   height, extent = [x, z], color, noise_tile, and the SSPR_Bump parameters
    [sspr]    SSPRRender parameter defaults for this scene (see params.py)
    [reflection]  the reflection method and the SSR peer's settings
    [[objects]]  name, shape (box, sphere, ...) and its size keys, or mesh = "file.ply";
                 position, rotation (degrees about x, then y, then z), scale, color

Unknown keys are errors: a typo must not silently fall back to a default. Every number is finite
and within ±WORLD_LIMIT (limits.py), and a primitive has at most primitives.MAX_TRIANGLES
triangles.
"""

from __future__ import annotations

import math
import tomllib
import warnings
from pathlib import Path

import numpy as np
import trimesh

from .. import params as params_module
from .. import resources
from ..errors import UserError, require_file, what_is_at
from . import primitives
from .camera import Camera, CameraError
from .limits import WORLD_LIMIT
from .model import Floor, Light, Scene, SceneObject

MISSING = object()
DEFAULT_SCENE = "default"


def resolve_scene_path(name_or_path: str | None) -> Path:
    """A shipped scene's name ('default', 'hall', ...) or a path to a .toml file."""
    if name_or_path is None:
        name_or_path = DEFAULT_SCENE
    if not str(name_or_path).strip():
        raise UserError(f"the scene name is empty: give a path to a .toml file or one of the shipped scenes: "
                        f"{', '.join(resources.shipped_scene_names())}")
    path = Path(name_or_path)
    if path.suffix == ".toml" or len(path.parts) > 1:
        require_file(path, "scene", f"no such scene file: {path}")
        return path
    shipped = resources.scenes_dir() / f"{name_or_path}.toml"
    if what_is_at(shipped, "scene") != "file":
        raise UserError(f"unknown scene {name_or_path!r}: give a path to a .toml file or one of the "
                        f"shipped scenes: {', '.join(resources.shipped_scene_names())}")
    return shipped


def scene_name(path: Path) -> str:
    """What names a scene file as resolve_scene_path takes it: a shipped scene's name, else its path."""
    return path.stem if path.parent == resources.scenes_dir() else str(path)


def load_scene(name_or_path: str | None = None) -> Scene:
    path = resolve_scene_path(name_or_path)
    return _scene(read_toml(path), path)


def load_scene_text(text: str, name: str) -> Scene:
    """A scene from TOML text (what a file would hold); `name` stands for the file in messages,
    and mesh paths are relative to the working directory."""
    return _scene(Table(parse_toml(text, name), name), Path(name))


def _scene(root: Table, path: Path) -> Scene:
    background = root.vector("background", 3, (0.05, 0.05, 0.07), low=0.0, high=1.0)
    camera_table = root.table("camera")
    light_table = root.table("light")
    floor_table = root.table("floor", {})
    sspr_table = root.table("sspr", {})
    reflection_table = root.table("reflection", {})
    object_tables = root.take("objects", [])
    root.finish()

    scene_params = params_module.Params(**read_params(path, {
        params_module.RENDER: sspr_table, params_module.BUMP: floor_table, params_module.REFLECTION: reflection_table}))
    camera = read_camera(camera_table)
    light = Light(
        direction=_unit(light_table, "direction"),
        color=light_table.vector("color", 3, (1.0, 1.0, 1.0), low=0.0, high=10.0),
        ambient=light_table.vector("ambient", 3, (0.2, 0.2, 0.2), low=0.0, high=10.0),
    )
    light_table.finish()
    floor = Floor(
        height=floor_table.number("height", 0.0),
        extent=floor_table.vector("extent", 2, (20.0, 20.0), low=0.0, low_open=True),
        color=floor_table.vector("color", 3, (0.3, 0.3, 0.3), low=0.0, high=1.0),
        noise_tile=floor_table.number("noise_tile", 4.0, low=0.0, low_open=True),
    )
    floor_table.finish()

    if not isinstance(object_tables, list):
        raise UserError(f"{path}: objects: expected an array of tables ([[objects]])")
    objects = []
    for index, table in enumerate(object_tables):
        obj = _read_object(Table(table, f"{path}: objects[{index}]"), path.parent)
        if any(other.name == obj.name for other in objects):
            raise UserError(f"{path}: objects[{index}] name: {obj.name!r} is used twice")
        objects.append(obj)

    scene = Scene(path=path, camera=camera, light=light, floor=floor, objects=tuple(objects),
                  background=background, params=scene_params)
    scene.plane_height(scene_params)  # a follow_target that names no object fails here, not mid-render
    return scene


def parse_toml(text: str, where: str) -> dict:
    """TOML text's top-level table; `where` names it in the one error anything unreadable gives."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise UserError(f"{where}: not valid TOML: {error}") from None
    except RecursionError:  # tomllib parses nested arrays and tables by recursion
        raise UserError(f"{where}: not valid TOML here: arrays or tables nested too deeply") from None
    except ValueError as error:  # an integer longer than Python converts (sys.get_int_max_str_digits)
        raise UserError(f"{where}: not valid TOML here: {error}") from None


def read_toml(path: Path) -> Table:
    """A TOML file's top-level table."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise UserError(f"{path}: cannot read: {error}") from None
    return Table(parse_toml(text, f"{path}"), f"{path}")


def read_params(path: Path, tables: dict[str, Table]) -> dict:
    """The parameters each group's table sets, checked; [floor]'s other keys are left for the floor.
    Relative texture paths are anchored at the file's folder."""
    values = {}
    for spec in params_module.SPECS.values():
        table = tables[spec.group]
        table.known.append(spec.name)
        if spec.name in table.data:
            value = params_module.coerce(spec, table.take(spec.name), f"{table.where} {spec.name}")
            if spec.kind == "texture":
                value = params_module.anchor_texture(value, path.parent)
                params_module.texture_path(value, f"{table.where} {spec.name}")
            values[spec.name] = value
    tables[params_module.RENDER].finish()
    tables[params_module.REFLECTION].finish()
    return values


def read_camera(table: Table) -> Camera:
    values = {"position": table.vector("position", 3), "target": table.vector("target", 3),
              "up": table.vector("up", 3, (0.0, 1.0, 0.0)), "fov_y": table.number("fov_y", 50.0),
              "near": table.number("near", 0.1), "far": table.number("far", 100.0)}
    table.finish()
    try:
        return Camera(**values)
    except CameraError as error:
        raise UserError(f"{table.where}: {error.problem}") from None


def _unit(table: Table, key: str) -> tuple[float, float, float]:
    vector = np.array(table.vector(key, 3))
    length = np.linalg.norm(vector)
    if length == 0.0:
        raise UserError(f"{table.where} {key}: must not be the zero vector")
    return tuple(vector / length)


def _read_object(table: Table, base_dir: Path) -> SceneObject:
    name = table.string("name")
    table.where = f"{table.where} ({name!r})"
    if ("shape" in table.data) == ("mesh" in table.data):
        raise UserError(f"{table.where}: give exactly one of shape = \"...\" or mesh = \"file\"")
    if "shape" in table.data:
        shape = table.string("shape")
        if shape not in primitives.SHAPES:
            raise UserError(f"{table.where} shape: unknown shape {shape!r} "
                            f"(known: {', '.join(primitives.SHAPES)})")
        spec = primitives.SHAPES[shape]
        args = {}
        for key, default in spec.defaults.items():
            if isinstance(default, tuple):
                args[key] = table.vector(key, len(default), default, low=0.0, low_open=True)
            elif isinstance(default, int):
                args[key] = table.integer(key, default, low=spec.minimums[key], high=primitives.MAX_TRIANGLES)
            else:
                args[key] = table.number(key, default, low=0.0, low_open=True)
        triangles = spec.triangles(**args)
        if triangles > primitives.MAX_TRIANGLES:
            asked = ", ".join(f"{key} = {value}" for key, value in args.items() if isinstance(value, int))
            many = f"{triangles:,}" if triangles < 10 ** 15 else "more than 10^15"
            raise UserError(f"{table.where}: {asked} makes {many} triangles; a primitive may have at "
                            f"most {primitives.MAX_TRIANGLES:,} (use a mesh file for more)")
        mesh = primitives.build(shape, args)
        if mesh is None:
            sizes = ", ".join(f"{key} = {value}" for key, value in args.items() if not isinstance(value, int))
            raise UserError(f"{table.where}: {sizes} is too small for a {shape}: at float precision no "
                            f"triangle of it is left")
    else:
        mesh = _load_mesh_file(table, base_dir)

    scale = table.vector("scale", 3, 1.0, low=0.0, low_open=True, scalar_allowed=True)
    rotation = np.radians(table.vector("rotation", 3, (0.0, 0.0, 0.0)))
    position = table.vector("position", 3, (0.0, 0.0, 0.0))
    color = table.vector("color", 3, (0.8, 0.8, 0.8), low=0.0, high=1.0)
    table.finish()

    transform = trimesh.transformations.euler_matrix(*rotation, axes="sxyz")
    transform[:3, :3] *= np.asarray(scale)  # scale first, then rotate, then move
    transform[:3, 3] = position
    mesh = mesh.apply_transform(transform)
    reach = float(np.abs(mesh.vertices).max())
    if not reach <= WORLD_LIMIT:
        raise UserError(f"{table.where}: scaled and placed, it reaches {reach:.3g} units from the origin; "
                        f"the world is ±{WORLD_LIMIT:g}")
    return SceneObject(name=name, mesh=mesh, color=color)


def _load_mesh_file(table: Table, base_dir: Path) -> trimesh.Trimesh:
    path = base_dir / table.string("mesh")
    require_file(path, f"{table.where} mesh", f"file not found: {path}")
    try:
        # Coordinates beyond a float's reach warn inside trimesh; the world's bounds reject them after.
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            mesh = trimesh.load(path, force="mesh")
    except Exception as error:  # trimesh raises many types, one per file format
        raise UserError(f"{table.where} mesh: cannot load {path}: {error}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise UserError(f"{table.where} mesh: {path} holds no triangles")
    return mesh


class Table:
    """One TOML table being read. Each read takes its key out; `finish` rejects any key left over
    and lists the keys this table knows."""

    def __init__(self, data, where: str):
        if not isinstance(data, dict):
            raise UserError(f"{where}: expected a table")
        self.data = dict(data)
        self.where = where
        self.known: list[str] = []

    def take(self, key: str, default=MISSING):
        self.known.append(key)
        if key in self.data:
            return self.data.pop(key)
        if default is MISSING:
            raise UserError(f"{self.where}: missing key {key!r}")
        return default

    def table(self, key: str, default=MISSING) -> Table:
        return Table(self.take(key, default), f"{self.where}: [{key}]")

    def finish(self):
        if self.data:
            unknown = ", ".join(repr(key) for key in self.data)
            known = ", ".join(dict.fromkeys(self.known))
            raise UserError(f"{self.where}: unknown key {unknown} (known: {known})")

    def string(self, key: str, default=MISSING) -> str:
        value = self.take(key, default)
        if not isinstance(value, str) or not value:
            raise UserError(f"{self.where} {key}: expected a non-empty string, got {value!r}")
        return value

    def number(self, key: str, default=MISSING, *, low=-math.inf, high=math.inf,
               low_open=False, high_open=False) -> float:
        return self._check_number(self.take(key, default), key, low, high, low_open, high_open)

    def integer(self, key: str, default=MISSING, *, low: int, high: int) -> int:
        value = self.take(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            raise UserError(f"{self.where} {key}: expected an integer in {low} .. {high}, got {value!r}")
        return value

    def vector(self, key: str, size: int, default=MISSING, *, low=-math.inf, high=math.inf,
               low_open=False, scalar_allowed=False) -> tuple[float, ...]:
        """`size` numbers; with `scalar_allowed`, one number stands for all of them."""
        value = self.take(key, default)
        if scalar_allowed and not isinstance(value, (list, tuple)):
            value = [value] * size
        if not isinstance(value, (list, tuple)) or len(value) != size:
            raise UserError(f"{self.where} {key}: expected {size} numbers, got {value!r}")
        return tuple(self._check_number(v, key, low, high, low_open, False) for v in value)

    def _check_number(self, value, key, low, high, low_open, high_open) -> float:
        low, high = max(low, -WORLD_LIMIT), min(high, WORLD_LIMIT)
        ok = (not isinstance(value, bool) and isinstance(value, (int, float)) and params_module.is_finite(value)
              and (low < value if low_open else low <= value)
              and (value < high if high_open else value <= high))
        if not ok:
            bounds = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
            raise UserError(f"{self.where} {key}: expected a number in {bounds}, got {value!r}")
        return float(value)
