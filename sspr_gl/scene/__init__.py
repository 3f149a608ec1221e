"""The scene on the CPU: what the TOML files describe, loaded and baked into world space."""

from . import primitives
from .camera import Camera
from .loader import load_scene, resolve_scene_path, scene_name
from .model import Floor, Light, Scene, SceneObject

__all__ = ["Camera", "Floor", "Light", "Scene", "SceneObject", "load_scene", "primitives",
           "resolve_scene_path", "scene_name"]
