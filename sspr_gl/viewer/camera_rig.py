"""Camera controls of the viewer, on the CPU: orbit, pan and zoom about a target, and a fly mode.

Reads: mouse and key motion, already in pixels and seconds (the window layer gives them only when
       imgui does not want them).
Writes: nothing; `camera` is the scene Camera the renderer draws through. It keeps the scene
        camera's fov, near, far and up; until the user moves, `camera` is the scene's own.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..scene import Camera

ORBIT_RADIANS_PER_PIXEL = 0.005
ZOOM_PER_WHEEL_STEP = 0.9
FLY_SPEED = 2.0          # world units per second; shift makes it 4x
MIN_DISTANCE = 0.05
MAX_PITCH = np.radians(89.0)  # the view never lines up with up, where look-at is undefined


@dataclasses.dataclass
class CameraRig:
    camera: Camera

    @property
    def _offset(self) -> np.ndarray:
        return np.subtract(self.camera.position, self.camera.target)

    def _basis(self):
        forward = self.camera.forward
        right = np.cross(forward, self.camera.up)
        right /= np.linalg.norm(right)
        return forward, right, np.cross(right, forward)

    def _place(self, position, target):
        self.camera = dataclasses.replace(self.camera, position=tuple(map(float, position)),
                                          target=tuple(map(float, target)))

    def orbit(self, dx: float, dy: float):
        """Turn the camera about its target: dx pixels round the up axis, dy pixels up and down."""
        offset = self._offset
        distance = np.linalg.norm(offset)
        up = np.asarray(self.camera.up, float) / np.linalg.norm(self.camera.up)
        pitch = np.arcsin(np.clip(offset @ up / distance, -1.0, 1.0))
        new_pitch = np.clip(pitch + dy * ORBIT_RADIANS_PER_PIXEL, -MAX_PITCH, MAX_PITCH)
        flat = offset - (offset @ up) * up
        flat /= np.linalg.norm(flat)
        yaw = -dx * ORBIT_RADIANS_PER_PIXEL
        side = np.cross(up, flat)
        flat = flat * np.cos(yaw) + side * np.sin(yaw)
        new_offset = distance * (flat * np.cos(new_pitch) + up * np.sin(new_pitch))
        self._place(np.add(self.camera.target, new_offset), self.camera.target)

    def pan(self, dx: float, dy: float, viewport_height: int):
        """Move camera and target together so the point under the mouse follows it."""
        _, right, up = self._basis()
        distance = np.linalg.norm(self._offset)
        world_per_pixel = 2.0 * distance * np.tan(np.radians(self.camera.fov_y) / 2) / viewport_height
        shift = (-dx * right + dy * up) * world_per_pixel
        self._place(np.add(self.camera.position, shift), np.add(self.camera.target, shift))

    def zoom(self, wheel_steps: float):
        """Move toward the target (positive steps) or away from it."""
        offset = self._offset * ZOOM_PER_WHEEL_STEP ** wheel_steps
        length = np.linalg.norm(offset)
        if length < MIN_DISTANCE:
            offset *= MIN_DISTANCE / length
        self._place(np.add(self.camera.target, offset), self.camera.target)

    def fly(self, forward: float, right: float, up: float, seconds: float, fast: bool = False):
        """Move camera and target along the view (WASD, Q/E): each axis in -1 .. 1."""
        ahead, side, _ = self._basis()
        world_up = np.asarray(self.camera.up, float) / np.linalg.norm(self.camera.up)
        step = (forward * ahead + right * side + up * world_up) * FLY_SPEED * (4.0 if fast else 1.0) * seconds
        self._place(np.add(self.camera.position, step), np.add(self.camera.target, step))

    def look(self, dx: float, dy: float):
        """Fly mode's mouse look: turn the target about the camera, as orbit turns the camera
        about the target."""
        turned = CameraRig(dataclasses.replace(self.camera, position=self.camera.target,
                                               target=self.camera.position))
        turned.orbit(-dx, -dy)
        self._place(self.camera.position, turned.camera.position)
