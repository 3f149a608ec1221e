"""What every pass of a frame reads about the view: size, matrices, the reflection plane.

Matrices are named for what they map: `clip_from_eye @ eye_from_world` takes a world point to
clip space. "Relative" coordinates are world coordinates minus the camera's position: the
mirror math runs in them, so that its matrices stay small however far the world is from the
origin and float32 on the GPU keeps them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .errors import UserError
from .scene import Camera

FLOAT32_MAX = float(np.finfo(np.float32).max)


def mirror_matrix(plane_y: float) -> np.ndarray:
    """The reflection about the plane y = plane_y, for column vectors."""
    mirror = np.diag([1.0, -1.0, 1.0, 1.0])
    mirror[1, 3] = 2.0 * plane_y
    return mirror


@dataclass(frozen=True)
class FrameView:
    """A frame's view. The matrices derived from it are computed once per frame, on first use
    (cached_property writes the instance's __dict__, which a frozen dataclass allows)."""
    size: tuple[int, int]         # (width, height) of the full-size targets
    eye_from_world: np.ndarray    # float64, column vectors
    clip_from_eye: np.ndarray
    camera: Camera
    plane_y: float

    @classmethod
    def of(cls, camera: Camera, size: tuple[int, int], plane_y: float) -> FrameView:
        view = cls(size, camera.eye_from_world(), camera.clip_from_eye(size[0] / size[1]), camera, plane_y)
        view.check_float32()
        return view

    def check_float32(self) -> None:
        """Refuse a view whose GPU matrices float32 cannot hold (a near plane or field of view so
        small, or a world so far out, that an entry overflows), before any pass uploads one."""
        def refuse(what: str):
            return UserError(f"camera: {what} of this view does not fit in float32 (camera {self.camera}, "
                             f"plane y = {self.plane_y:g}): bring near, fov_y or the plane into range")

        try:
            uploaded = {"the projection": self.clip_from_eye, "the mirror": self.mirror_clip_from_ndc,
                        "the unprojection": self.relative_from_clip, "the plane": np.array([self.plane_y]),
                        "the height's form": self.height_w_from_ndc}
        except np.linalg.LinAlgError:  # entries so small that double precision finds it singular
            raise refuse("the unprojection") from None
        for what, matrix in uploaded.items():
            if not np.all(np.isfinite(matrix)) or np.abs(matrix).max() > FLOAT32_MAX:
                raise refuse(what)

    @property
    def sees_mirror(self) -> bool:
        """False for a camera at or under the plane: it sees the mirror from behind, so there is
        nothing to reflect."""
        return self.camera.position[1] > self.plane_y

    @cached_property
    def clip_from_world(self) -> np.ndarray:
        return self.clip_from_eye @ self.eye_from_world

    @cached_property
    def clip_from_relative(self) -> np.ndarray:
        rotation = self.eye_from_world.copy()
        rotation[:3, 3] = 0.0
        return self.clip_from_eye @ rotation

    @cached_property
    def relative_from_clip(self) -> np.ndarray:
        return np.linalg.inv(self.clip_from_relative)

    @cached_property
    def mirror_clip_from_ndc(self) -> np.ndarray:
        """Homogeneous NDC of a point -> clip coordinates of its mirror image about the plane, in
        relative coordinates, where the plane is y = -camera_height."""
        return self.clip_from_relative @ mirror_matrix(-self.camera_height) @ self.relative_from_clip

    def history_clip_from_ndc(self, previous: FrameView) -> np.ndarray:
        """Homogeneous NDC of a point in this view -> clip coordinates, in `previous`, of its
        mirror image about `previous`'s plane: where the last frame showed the same reflected
        point. Composed in relative coordinates (this camera's), so that it stays small far from
        the origin: a point relative to this camera is itself plus the step between the cameras
        relative to the last one."""
        step = np.eye(4)
        step[:3, 3] = np.subtract(self.camera.position, previous.camera.position)
        plane = previous.plane_y - float(self.camera.position[1])
        return previous.clip_from_relative @ step @ mirror_matrix(plane) @ self.relative_from_clip

    @cached_property
    def height_w_from_ndc(self) -> np.ndarray:
        """Homogeneous NDC of a point -> its height above the plane times its relative w (row w
        of relative_from_clip, positive in front of the camera): a linear form, so that the GPU
        tests a point's height without a division, and composed here in double precision."""
        return self.relative_from_clip[1] + self.camera_height * self.relative_from_clip[3]

    def footprint_per_distance(self, rows: int) -> float:
        """The width one of `rows` rows across the view covers, per unit of distance from the eye."""
        return 2.0 / (self.clip_from_eye[1, 1] * rows)  # clip_from_eye[1, 1] = 1 / tan(fov_y / 2)

    @property
    def camera_height(self) -> float:
        """The camera's height above the plane, in double precision."""
        return float(self.camera.position[1]) - self.plane_y
