"""What a scene is, on the CPU: the camera, one directional light, the reflective floor and the
objects, baked into world space once when the scene is loaded (scenes are static)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import trimesh

from ..errors import UserError
from ..params import Params
from .camera import Camera

Color = tuple[float, float, float]


@dataclass(frozen=True)
class Light:
    direction: tuple[float, float, float]  # the way the light travels
    color: Color = (1.0, 1.0, 1.0)
    ambient: Color = (0.2, 0.2, 0.2)


@dataclass(frozen=True)
class Floor:
    """The reflective floor: a rectangle at y = height, centred on the world origin."""
    height: float = 0.0
    extent: tuple[float, float] = (20.0, 20.0)  # full size along x and z
    color: Color = (0.3, 0.3, 0.3)
    noise_tile: float = 4.0  # world size of one tile of the SSPR_Bump noise texture


@dataclass(frozen=True)
class SceneObject:
    name: str
    mesh: trimesh.Trimesh  # world space
    color: Color

    @property
    def base_height(self) -> float:
        return float(self.mesh.bounds[0][1])


@dataclass(frozen=True)
class Scene:
    path: Path
    camera: Camera
    light: Light
    floor: Floor
    objects: tuple[SceneObject, ...]
    background: Color = (0.05, 0.05, 0.07)
    params: Params = field(default_factory=Params)

    @property
    def triangle_count(self) -> int:
        return sum(len(obj.mesh.faces) for obj in self.objects)

    def plane_height(self, params: Params) -> float:
        """The reflection plane's height: FollowTarget's lowest point, or the floor, plus FollowOffset."""
        if params.follow_target is None:
            return self.floor.height + params.follow_offset
        for obj in self.objects:
            if obj.name == params.follow_target:
                return obj.base_height + params.follow_offset
        names = ", ".join(obj.name for obj in self.objects)
        raise UserError(f"follow_target: no object named {params.follow_target!r} in {self.path} "
                        f"(objects: {names})")

    def with_object_moved(self, name: str, offset: tuple[float, float, float]) -> Scene:
        """The scene with one object translated by `offset` (the viewer moves its follow target)."""
        objects = tuple(dataclasses.replace(obj, mesh=obj.mesh.copy().apply_translation(offset))
                        if obj.name == name else obj for obj in self.objects)
        return dataclasses.replace(self, objects=objects)

    def with_camera(self, **changes) -> Scene:
        return dataclasses.replace(self, camera=dataclasses.replace(self.camera, **changes))
