"""What every pass of a frame reads about the view: size, matrices, the reflection plane."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .scene import Camera


def mirror_matrix(plane_y: float) -> np.ndarray:
    """The reflection about the plane y = plane_y, for column vectors."""
    mirror = np.diag([1.0, -1.0, 1.0, 1.0])
    mirror[1, 3] = 2.0 * plane_y
    return mirror


@dataclass(frozen=True)
class FrameView:
    """A frame's view. The matrices derived from it are computed once per frame, on first use
    (cached_property writes the instance's __dict__, which a frozen dataclass allows)."""
    size: tuple[int, int]  # (width, height) of the full-size targets
    view: np.ndarray       # float64, column vectors: clip = proj @ view @ p
    proj: np.ndarray
    camera: Camera
    plane_y: float

    @classmethod
    def of(cls, camera: Camera, size: tuple[int, int], plane_y: float) -> FrameView:
        return cls(size, camera.view(), camera.projection(size[0] / size[1]), camera, plane_y)

    @property
    def sees_mirror(self) -> bool:
        """False for a camera at or under the plane: it sees the mirror from behind, so there is
        nothing to reflect."""
        return self.camera.position[1] > self.plane_y

    @cached_property
    def view_proj(self) -> np.ndarray:
        return self.proj @ self.view

    @cached_property
    def clip_from_camera(self) -> np.ndarray:
        """proj @ view for camera-relative points (world minus the camera's position): its entries
        stay small however far the world is from the origin, so float32 on the GPU keeps them."""
        rotation = self.view.copy()
        rotation[:3, 3] = 0.0
        return self.proj @ rotation

    @cached_property
    def camera_from_clip(self) -> np.ndarray:
        return np.linalg.inv(self.clip_from_camera)

    @cached_property
    def mirror_clip_from_ndc(self) -> np.ndarray:
        """Homogeneous NDC of a point -> clip coordinates of its mirror image about the plane, in
        camera-relative coordinates, where the plane is y = -camera_height."""
        return self.clip_from_camera @ mirror_matrix(-self.camera_height) @ self.camera_from_clip

    @property
    def camera_height(self) -> float:
        """The camera's height above the plane, in double precision."""
        return float(self.camera.position[1]) - self.plane_y
