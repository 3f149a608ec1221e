"""The camera and the matrix convention of the whole project.

Matrices are float64 numpy arrays for column vectors: clip = clip_from_eye @ eye_from_world @
[x, y, z, 1]. pyrr builds them for row vectors (p @ M), so its look-at matrix is transposed
here, once; the GPU gets them through gl.context.upload_matrix. World space is y up. The
projection is reversed-Z (see gl/depth.py), which pyrr does not build.

A camera the GPU cannot draw through is refused when it is made: its coordinates within the
world (limits.WORLD_LIMIT), a field of view in FOV_RANGE, and far / near at most MAX_DEPTH_RATIO
(float32 depth keeps its relative precision over any range, but past that the projection's
entries leave float32's range).
"""

from dataclasses import dataclass

import numpy as np
import pyrr

from ..errors import UserError
from .limits import WORLD_LIMIT

FOV_RANGE = (0.01, 179.0)  # degrees, vertical
MAX_DEPTH_RATIO = 1e9


class CameraError(UserError):
    """A camera refused; `problem` says why without saying where the camera came from."""

    def __init__(self, problem: str):
        super().__init__(f"camera: {problem}")
        self.problem = problem


@dataclass(frozen=True)
class Camera:
    position: tuple[float, float, float]
    target: tuple[float, float, float]
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    fov_y: float = 50.0  # degrees, vertical
    near: float = 0.1
    far: float = 100.0

    def __post_init__(self):
        for key in ("position", "target", "up"):
            vector = np.asarray(getattr(self, key), float)
            if vector.shape != (3,) or not np.all(np.isfinite(vector)) or np.abs(vector).max() > WORLD_LIMIT:
                raise CameraError(f"{key} must be three finite numbers within ±{WORLD_LIMIT:g}, "
                                  f"got {getattr(self, key)}")
        forward = np.subtract(self.target, self.position)
        if np.linalg.norm(forward) < 1e-9:
            raise CameraError("position and target are the same point")
        up = np.asarray(self.up, float)
        if np.linalg.norm(up) == 0.0 or np.linalg.norm(np.cross(forward / np.linalg.norm(forward),
                                                                 up / np.linalg.norm(up))) < 1e-6:
            raise CameraError("up is zero or parallel to the view direction")
        if not FOV_RANGE[0] <= self.fov_y <= FOV_RANGE[1]:
            raise CameraError(f"fov_y must be {FOV_RANGE[0]:g} .. {FOV_RANGE[1]:g} degrees, got {self.fov_y}")
        if not 0.0 < self.near < self.far <= WORLD_LIMIT:
            raise CameraError(f"need 0 < near < far <= {WORLD_LIMIT:g}, got near={self.near}, far={self.far}")
        if self.far / self.near > MAX_DEPTH_RATIO:
            raise CameraError(f"far / near must be at most {MAX_DEPTH_RATIO:g}, got near={self.near}, "
                              f"far={self.far}")

    @property
    def forward(self) -> np.ndarray:
        direction = np.subtract(self.target, self.position)
        return direction / np.linalg.norm(direction)

    def eye_from_world(self) -> np.ndarray:
        return pyrr.matrix44.create_look_at(
            np.asarray(self.position, float), np.asarray(self.target, float), np.asarray(self.up, float),
            dtype=np.float64).T

    def clip_from_eye(self, aspect: float) -> np.ndarray:
        """Perspective for reversed-Z with a [0, 1] clip range (gl/depth.py): NDC z, which is the
        stored depth, is 1 at the near plane and 0 at the far one."""
        focal = 1.0 / np.tan(np.radians(self.fov_y) / 2.0)
        near, far = self.near, self.far
        return np.array([
            [focal / aspect, 0.0, 0.0, 0.0],
            [0.0, focal, 0.0, 0.0],
            [0.0, 0.0, near / (far - near), near * far / (far - near)],
            [0.0, 0.0, -1.0, 0.0],
        ])


def yawed(vector, degrees: float) -> np.ndarray:
    """`vector` turned about the world's vertical (y) by `degrees`: how the tools move cameras
    around a scene."""
    angle = np.radians(degrees)
    x, y, z = vector
    return np.array([x * np.cos(angle) + z * np.sin(angle), y, -x * np.sin(angle) + z * np.cos(angle)])
