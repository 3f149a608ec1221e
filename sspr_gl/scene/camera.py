"""The camera and the matrix convention of the whole project.

Matrices are float64 numpy arrays for column vectors: clip = proj @ view @ [x, y, z, 1].
pyrr builds them for row vectors (p @ M), so its view matrix is transposed here, once; the GPU
gets them through gl.context.upload_matrix. World space is y up. The projection is reversed-Z
(see gl/depth.py), which pyrr does not build.
"""

from dataclasses import dataclass

import numpy as np
import pyrr

from ..errors import UserError


@dataclass(frozen=True)
class Camera:
    position: tuple[float, float, float]
    target: tuple[float, float, float]
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    fov_y: float = 50.0  # degrees, vertical
    near: float = 0.1
    far: float = 100.0

    def __post_init__(self):
        forward = np.subtract(self.target, self.position)
        if not np.all(np.isfinite([*self.position, *self.target, *self.up, self.fov_y, self.near, self.far])):
            raise UserError("camera: every value must be a finite number")
        if np.linalg.norm(forward) < 1e-9:
            raise UserError("camera: position and target are the same point")
        if np.linalg.norm(np.cross(forward / np.linalg.norm(forward), self.up)) < 1e-6:
            raise UserError("camera: up is zero or parallel to the view direction")
        if not 0.0 < self.fov_y < 180.0:
            raise UserError(f"camera: fov_y must be between 0 and 180 degrees, got {self.fov_y}")
        if not 0.0 < self.near < self.far:
            raise UserError(f"camera: need 0 < near < far, got near={self.near}, far={self.far}")

    @property
    def forward(self) -> np.ndarray:
        direction = np.subtract(self.target, self.position)
        return direction / np.linalg.norm(direction)

    def view(self) -> np.ndarray:
        return pyrr.matrix44.create_look_at(
            np.asarray(self.position, float), np.asarray(self.target, float), np.asarray(self.up, float),
            dtype=np.float64).T

    def projection(self, aspect: float) -> np.ndarray:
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
