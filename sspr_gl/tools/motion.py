"""Flicker along camera paths: how much a method's error changes from frame to frame.

A still image's error says how far a frame is from the truth; in motion what the eye sees is the
error changing. For each frame t of a path, e_t is the final image minus the planar reference's
(metrics' truth, drawn with the same parameters) over the floor; the flicker of a path is the
mean over frames of the mean over the floor pixels of both frames of |e_t - e_(t-1)| summed over
RGB. Content that moves with the camera is in both the frame and the reference, so it cancels;
what is left is the method's own shimmer (texels that snap between sources, holes that open and
close) and, for a method with history, its lag (ghosts). The error of a path is the mean over its
frames of the floor RMSE. A cut's own frame changes the view wholesale, so it counts in neither;
the frames after it show whether a history was dropped (their error is then a fresh frame's).

The reference is aliased: its edges snap from pixel to pixel as they move, as a method's do at
RT scale 1, so the two cancel there, and a method that antialiases them (a temporal history
does) is counted as flickering where it is steadier than the reference. So the same two numbers
can also be measured against the reference drawn at SUPERSAMPLING times the size on each axis
and box-filtered down (`antialiased`): the truth a steady picture would show.

The paths start from a scene's camera and move per frame by what a slow or a fast real camera
would: a dolly sideways (camera and target along the camera's right by DOLLY_STEP of their
distance), an orbit about the target's vertical, a pan (the camera turning in place) and a cut
(a dolly that jumps to the orbit's far end half-way).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from ..frame import Renderer
from ..params import Params
from ..scene import Camera
from ..scene.camera import yawed
from . import metrics

DOLLY_STEP = 0.002        # of the distance to the target, per frame
ORBIT_DEGREES = 0.5       # per frame
PAN_DEGREES = 2.0         # per frame: fast, but no cut (temporal.CUT_DEGREES)
CUT_ORBIT_DEGREES = 60.0  # where the cut jumps to
SUPERSAMPLING = 2         # the antialiased reference's samples per pixel, on each axis


def _right(camera: Camera) -> np.ndarray:
    right = np.cross(camera.forward, camera.up)
    return right / np.linalg.norm(right)


def dolly(camera: Camera, frames: int) -> list[Camera]:
    step = _right(camera) * DOLLY_STEP * float(np.linalg.norm(np.subtract(camera.target, camera.position)))
    return [dataclasses.replace(camera, position=tuple(np.add(camera.position, step * t)),
                                target=tuple(np.add(camera.target, step * t))) for t in range(frames)]


def orbit(camera: Camera, frames: int, degrees: float = ORBIT_DEGREES, start: float = 0.0) -> list[Camera]:
    target = np.asarray(camera.target, float)
    offset = np.subtract(camera.position, target)
    return [dataclasses.replace(camera, position=tuple(target + yawed(offset, start + degrees * t)))
            for t in range(frames)]


def pan(camera: Camera, frames: int) -> list[Camera]:
    position = np.asarray(camera.position, float)
    look = np.subtract(camera.target, position)
    return [dataclasses.replace(camera, target=tuple(position + yawed(look, PAN_DEGREES * t))) for t in range(frames)]


def cut(camera: Camera, frames: int) -> list[Camera]:
    half = frames // 2
    far = orbit(camera, 1, start=CUT_ORBIT_DEGREES)[0]
    return dolly(camera, half) + dolly(far, frames - half)


PATHS: dict[str, Callable[[Camera, int], list[Camera]]] = {"dolly": dolly, "orbit": orbit, "pan": pan, "cut": cut}


def cut_frames(path: str, frames: int) -> set[int]:
    """The frames whose view jumped from the one before."""
    return {frames // 2} if path == "cut" else set()


@dataclasses.dataclass(frozen=True)
class PathTruth:
    """The planar reference along one path: what every method's frames there are measured
    against, drawn once for as many methods and settings as share its parameters."""
    path: str
    cameras: list[Camera]
    finals: list[np.ndarray]  # the reference's final image per frame
    floors: list[np.ndarray]  # the floor's pixels per frame
    antialiased: list[np.ndarray] | None = None  # the supersampled reference's, where it was asked for

    @classmethod
    def of(cls, renderer: Renderer, size: tuple[int, int], truth_params: Params, path: str, frames: int,
           camera: Camera | None = None, antialiased: bool = False) -> PathTruth:
        """The reference along `path` from `camera` (the scene's by default), drawn with
        `truth_params` (the planar method, and the floor look the methods are measured with);
        with `antialiased`, the supersampled reference too (the module's docstring)."""
        cameras = PATHS[path](camera or renderer.scene.camera, frames)
        finals, floors = [], []
        for view_camera in cameras:
            reference = renderer.render(size, truth_params, view_camera, dump=True)
            finals.append(reference.final)
            floors.append(metrics.floor_mask(reference.buffers["depth"], reference.view.clip_from_world,
                                             renderer.scene.floor))
        smooth = None
        if antialiased:  # after the frames at the size, so that the targets are made once for each size
            large = (size[0] * SUPERSAMPLING, size[1] * SUPERSAMPLING)
            smooth = [renderer.render(large, truth_params, view_camera).final
                      .reshape(size[1], SUPERSAMPLING, size[0], SUPERSAMPLING, -1).mean(axis=(1, 3))
                      for view_camera in cameras]
        return cls(path, cameras, finals, floors, smooth)


def measure(renderer: Renderer, size: tuple[int, int], params: Params, path: str, frames: int,
            camera: Camera | None = None, truth_params: Params | None = None, truth: PathTruth | None = None) -> dict:
    """A method's flicker and error along one path from `camera` (the scene's by default),
    against the planar reference drawn with `truth_params` (by default `params` with the planar
    method), or against `truth` where it was drawn already (PathTruth.of with the same path,
    frames and camera). The method's own state (a history) starts fresh."""
    truth = truth or PathTruth.of(renderer, size, truth_params or params.replace(method="planar"), path, frames,
                                  camera)
    renderer.method(params.method).reset_history()  # a history from an earlier path must not leak into this one
    finals = [renderer.render(size, params, view_camera).final for view_camera in truth.cameras]
    measured = _against(finals, truth.finals, truth.floors, path, frames)
    after = [measured["rmse_per_frame"][index] for index in range(frames) if index - 1 in cut_frames(path, frames)]
    smooth = {}
    if truth.antialiased is not None:
        against_smooth = _against(finals, truth.antialiased, truth.floors, path, frames)
        smooth = {"flicker_antialiased": against_smooth["flicker"],
                  "rmse_floor_antialiased": against_smooth["rmse_floor"]}
    return {"path": path, "frames": frames, **measured, **({"rmse_after_cut": after[0]} if after else {}), **smooth}


def _against(finals: list[np.ndarray], references: list[np.ndarray], floors: list[np.ndarray], path: str,
             frames: int) -> dict:
    """A path's flicker and error of the frames `finals` against `references` (the module's docstring)."""
    errors, rmse, changes = [], [], []
    for index, (final, reference, mask) in enumerate(zip(finals, references, floors, strict=True)):
        error = final[..., :3].astype(np.float64) - reference[..., :3]
        rmse.append(metrics.rmse_psnr(final, reference, mask)[0] or 0.0)
        if errors and index not in cut_frames(path, frames):
            previous_error, previous_mask = errors[-1]
            both = mask & previous_mask
            if both.any():
                changes.append(float(np.abs(error - previous_error).sum(axis=-1)[both].mean()))
        errors.append((error, mask))
    return {"flicker": float(np.mean(changes)) if changes else 0.0, "rmse_floor": float(np.mean(rmse)),
            "rmse_per_frame": rmse}
