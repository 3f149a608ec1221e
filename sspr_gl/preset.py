"""Presets: the parameters and the camera of a view, saved as TOML in the scene file's own tables.

    [camera]      position, target, up, fov_y, near, far
    [reflection]  method and the SSR settings
    [sspr]        the SSPRRender parameters
    [floor]       the SSPR_Bump parameters (only those: a preset does not change the floor itself)

A preset is what the viewer saves and loads, what `sspr tune` writes as best.toml and what
`sspr render --preset` applies; because its tables are the scene file's, a block of it pasted
into a scene file means the same there. Loading applies it over a scene: what the preset leaves
out keeps the scene's value.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import tomli_w

from . import params as params_module
from .output import write_outputs
from .params import SPECS, Params
from .scene.camera import Camera
from .scene.loader import read_camera, read_params, read_toml
from .scene.model import Scene


def preset_toml(params: Params, camera: Camera) -> str:
    tables = {"camera": {name: _toml_value(value) for name, value in dataclasses.asdict(camera).items()}}
    for group in params_module.GROUPS:
        tables[group] = {spec.name: _toml_value(getattr(params, spec.name))
                         for spec in SPECS.values() if spec.group == group}
    return tomli_w.dumps(tables)


def write_preset(path: Path, params: Params, camera: Camera) -> None:
    """Write the preset whole or not at all (see output.write_outputs)."""
    text = preset_toml(params, camera)
    write_outputs(path.parent, {path.name: lambda temporary: temporary.write_text(text, encoding="utf-8")})


def load_preset(path: Path, scene: Scene) -> Scene:
    """`scene` with the preset's parameters and camera; a bad file raises UserError naming the key."""
    root = read_toml(path)
    root.known.append("camera")  # optional, and named among the known keys where another is not
    camera = read_camera(root.table("camera")) if "camera" in root.data else scene.camera
    tables = {group: root.table(group, {}) for group in params_module.GROUPS}
    root.finish()
    changes = read_params(path, tables)
    tables[params_module.BUMP].finish()  # in a preset, [floor] holds SSPR_Bump parameters only
    loaded = dataclasses.replace(scene, params=scene.params.replace(**changes), camera=camera)
    loaded.plane_height(loaded.params)  # a follow_target the scene lacks fails here, not mid-render
    return loaded


def _toml_value(value):
    # TOML has no null: "none" is what the parameter parser reads as no follow target.
    if value is None:
        return "none"
    return list(value) if isinstance(value, tuple) else value
