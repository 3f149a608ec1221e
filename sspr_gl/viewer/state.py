"""What the viewer shows, without a window: the scene, the parameters, the camera and the
display mode.

Every parameter edit goes through `ViewerState.set`, the one path the panel's controls, the
`--set` flags of automated runs and the tests take; it checks the value against params.SPECS as
a scene file's would be, so the viewer can never hold a value the CLI would refuse.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from .. import params as params_module
from ..params import SPECS, Params
from ..preset import load_preset, write_preset
from ..scene import Scene, load_scene
from .camera_rig import CameraRig

DISPLAY_MODES = {
    "final": "Final image",
    "reflection": "Reflection only",
    "hash": "Decoded hash (SSPR)",
    "rejection": "History rejected (SSPR with history)",
    "reference": "Planar reference",
    "error": "Error vs planar",
    "split": "Split: method | planar",
    "ceiling": "Ceiling (best from this colour)",
    "ceiling_error": "Ceiling's error vs planar",
}
NEEDS_CEILING = ("ceiling", "ceiling_error")  # the modes that render the ceiling (tools/ceiling.py) too
NEEDS_REFERENCE = ("reference", "error", "split", "ceiling_error")  # ... and the planar reference


@dataclasses.dataclass
class ViewerState:
    scene: Scene
    params: Params
    rig: CameraRig
    display_mode: str = "final"

    @classmethod
    def of(cls, scene: Scene) -> ViewerState:
        return cls(scene, scene.params, CameraRig(scene.camera))

    @property
    def camera(self):
        return self.rig.camera

    def set(self, name: str, value) -> None:
        """Set one parameter, checked as a scene file's value is; UserError if it is refused."""
        value = params_module.coerce(SPECS[name], value, name)
        changed = self.params.replace(**{name: value})
        self.scene.plane_height(changed)   # a follow_target the scene lacks
        changed.noise_texture_path()       # a texture that is not there
        self.params = changed

    def set_text(self, assignment: str, cwd: Path) -> None:
        """A `--set name=value` flag, parsed as the CLI parses it, then set as a control sets it."""
        name = assignment.partition("=")[0].strip()
        parsed = params_module.parse_assignments([assignment], self.params, cwd)
        self.set(name, getattr(parsed, name))

    def modes(self) -> list[str]:
        """The display modes this method has: the decoded hash exists only for SSPR, the history's
        rejection only for SSPR with a history."""
        sspr = self.params.method == "sspr"
        return [mode for mode in DISPLAY_MODES if (mode != "hash" or sspr)
                and (mode != "rejection" or (sspr and self.params.temporal_history > 0.0))]

    def set_mode(self, mode: str) -> None:
        if mode not in DISPLAY_MODES:
            raise ValueError(f"unknown display mode {mode!r}")
        self.display_mode = mode

    @property
    def shown_mode(self) -> str:
        """The mode drawn: the chosen one, or the final image where this method lacks it."""
        return self.display_mode if self.display_mode in self.modes() else "final"

    def reset(self) -> None:
        """Back to the scene file's parameters and camera."""
        self.params = self.scene.params
        self.rig = CameraRig(self.scene.camera)

    def save_preset(self, path: Path) -> None:
        write_preset(path, self.params, self.camera)

    def load_preset(self, path: Path) -> None:
        """The preset's parameters and camera over this scene's; UserError on a bad file."""
        loaded = load_preset(path, self.scene)
        self.params = loaded.params
        self.rig = CameraRig(loaded.camera)

    def switch_scene(self, name_or_path: str) -> None:
        self.scene = load_scene(name_or_path)
        self.reset()

    def move_object(self, name: str, height: float) -> None:
        """Put the object's lowest point at `height` (the panel drags the follow target with it)."""
        obj = next(obj for obj in self.scene.objects if obj.name == name)
        self.scene = self.scene.with_object_moved(name, (0.0, height - obj.base_height, 0.0))
