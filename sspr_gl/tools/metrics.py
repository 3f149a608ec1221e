"""Accuracy against the ground truth, the planar reference.

Screen-space methods can only show what the main camera sees, so each floor pixel is classed:

- floor: the floor is drawn there (inside its extent, in front of the scene);
- available: a floor pixel where the world point an ideal mirror shows (from the planar
  reference's depth) is also visible to the main camera: on screen, and the main depth buffer
  there holds that same point within AVAILABLE_DEPTH_TOLERANCE.

No screen-space method can be right off the available pixels, so errors are reported on them
(the algorithm's own error) and on the whole floor (what the user sees). All of it is numpy on
read-back buffers in OpenGL texel order; the perceptual metrics come from flip-evaluator and
scikit-image.
"""

from __future__ import annotations

import math

import flip_evaluator
import numpy as np
from skimage.metrics import structural_similarity

from ..frame import Frame, Renderer
from ..gl.depth import BACKGROUND_DEPTH, NEAR_DEPTH
from ..scene import Floor
from ..view import mirror_matrix

# How far (relative to its distance from the eye) the point the main depth buffer holds may be
# from the mirror's world point and still count as that point: wide enough for a surface's slope
# across one pixel, far narrower than the gap between an occluder and what it hides.
AVAILABLE_DEPTH_TOLERANCE = 0.02


def world_from_depth(depth: np.ndarray, clip_from_world: np.ndarray) -> np.ndarray:
    """World points (h, w, 3) at the pixel centres of a (reversed-Z) depth buffer drawn through
    `clip_from_world`."""
    height, width = depth.shape
    x, y = np.meshgrid((np.arange(width) + 0.5) / width, (np.arange(height) + 0.5) / height)
    ndc = np.stack([x * 2 - 1, y * 2 - 1, depth.astype(np.float64), np.ones_like(x)], axis=-1)
    point = ndc @ np.linalg.inv(clip_from_world).T
    return point[..., :3] / point[..., 3:]


def pixel_rays(size: tuple[int, int], clip_from_world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World-space origin (on the near plane) and direction (to the far plane), (h, w, 3), of the
    ray through each pixel centre."""
    width, height = size
    near = world_from_depth(np.full((height, width), NEAR_DEPTH), clip_from_world)
    return near, world_from_depth(np.full((height, width), BACKGROUND_DEPTH), clip_from_world) - near


def to_depth(points: np.ndarray, clip_from_world: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Screen uv (..., 2), depth-buffer value and clip w of world points."""
    clip = np.concatenate([points, np.ones_like(points[..., :1])], axis=-1) @ clip_from_world.T
    w = clip[..., 3]
    safe_w = np.where(w > 0, w, 1.0)
    ndc = clip[..., :3] / safe_w[..., None]
    return ndc[..., :2] * 0.5 + 0.5, ndc[..., 2], w


def floor_mask(depth: np.ndarray, clip_from_world: np.ndarray, floor: Floor) -> np.ndarray:
    """Pixels where the floor is drawn: the pixel's ray meets the floor inside its extent, in
    front of the camera and in front of whatever the scene's depth buffer holds there."""
    height, width = depth.shape
    origin, direction = pixel_rays((width, height), clip_from_world)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (floor.height - origin[..., 1]) / direction[..., 1]
    hit = origin + direction * np.nan_to_num(t)[..., None]
    inside = ((t > 0) & (t <= 1) & (np.abs(hit[..., 0]) <= floor.extent[0] / 2)
              & (np.abs(hit[..., 2]) <= floor.extent[1] / 2))
    _, floor_depth, _ = to_depth(hit, clip_from_world)
    return inside & (floor_depth >= depth)  # reversed-Z: nearer is larger


def available_mask(main_depth: np.ndarray, mirror_depth: np.ndarray, clip_from_world: np.ndarray,
                   mirror_view_proj: np.ndarray, eye, floor: np.ndarray) -> np.ndarray:
    """Floor pixels whose mirrored world point is visible to the main camera: it projects onto
    the screen, and the main depth buffer at that pixel holds the same point (within the
    tolerance, relative to its distance from the eye)."""
    height, width = main_depth.shape
    points = world_from_depth(mirror_depth, mirror_view_proj)  # the real points the mirror shows
    uv, _, w = to_depth(points, clip_from_world)
    on_screen = floor & (mirror_depth > BACKGROUND_DEPTH) & (w > 0) & np.all((uv >= 0) & (uv < 1), axis=-1)
    column = np.clip((uv[..., 0] * width).astype(int), 0, width - 1)
    row = np.clip((uv[..., 1] * height).astype(int), 0, height - 1)
    seen = world_from_depth(main_depth, clip_from_world)[row, column]
    gap = np.linalg.norm(seen - points, axis=-1)
    distance = np.linalg.norm(points - np.asarray(eye), axis=-1)
    return on_screen & (main_depth[row, column] > BACKGROUND_DEPTH) & (gap <= AVAILABLE_DEPTH_TOLERANCE * distance)


def filled_mask(reflection: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Full-size pixels whose nearest reflection texel holds anything (alpha > 0)."""
    width, height = size
    rt_height, rt_width = reflection.shape[:2]
    column = (np.arange(width) + 0.5) * rt_width // width
    row = (np.arange(height) + 0.5) * rt_height // height
    return reflection[row.astype(int)][:, column.astype(int), 3] > 0


def coverage(filled: np.ndarray, available: np.ndarray, floor: np.ndarray) -> dict:
    """coverage: the fraction of available pixels filled; holes: of available pixels left empty;
    leak: the fraction of floor pixels filled where nothing is available."""
    n_available, n_floor = int(available.sum()), int(floor.sum())
    return {
        "floor_pixels": n_floor,
        "available_pixels": n_available,
        "coverage": _fraction(filled & available, n_available),
        "holes": _fraction(~filled & available, n_available),
        "leak": _fraction(filled & floor & ~available, n_floor),
    }


def _fraction(mask: np.ndarray, total: int) -> float | None:
    return float(mask.sum()) / total if total else None


def rmse_psnr(test: np.ndarray, reference: np.ndarray, mask: np.ndarray) -> tuple[float | None, float | None]:
    """RMSE over the RGB channels of the masked pixels (values in [0, 1]) and the PSNR it gives;
    PSNR is None (infinite) for identical pixels, both are None for an empty mask."""
    if not mask.any():
        return None, None
    difference = test[mask][:, :3].astype(np.float64) - reference[mask][:, :3]
    rmse = math.sqrt(float(np.mean(difference ** 2)))
    return rmse, (20.0 * math.log10(1.0 / rmse) if rmse > 0 else None)


def flip(test: np.ndarray, reference: np.ndarray) -> tuple[float, np.ndarray]:
    """Mean LDR-FLIP of two images and its magma heat map (both in OpenGL row order)."""
    error_map, mean, _ = flip_evaluator.evaluate(
        np.ascontiguousarray(reference[..., :3], np.float32), np.ascontiguousarray(test[..., :3], np.float32), "LDR")
    return float(mean), np.asarray(error_map, np.float32)


def ssim(test: np.ndarray, reference: np.ndarray) -> float | None:
    """SSIM over RGB; None when an image is smaller than SSIM's 7-pixel window."""
    if min(test.shape[:2]) < 7:
        return None
    return float(structural_similarity(reference[..., :3], test[..., :3], channel_axis=-1, data_range=1.0))


def evaluate(frame: Frame, reference: Frame, floor: Floor) -> tuple[dict, np.ndarray]:
    """Every metric of a method's frame against the planar reference's frame of the same view
    (both rendered with dump=True). Returns the metrics and the FLIP heat map."""
    buffers = frame.buffers
    clip_from_world = frame.view.clip_from_world
    main_depth = buffers["depth"]
    height, width = main_depth.shape
    floor_pixels = floor_mask(main_depth, clip_from_world, floor)
    # The mirror depth is the reference's, so it unprojects through the reference's plane (sspr
    # tune measures frames whose follow_offset differs from the reference's).
    available = available_mask(main_depth, reference.buffers["mirror_depth"], clip_from_world,
                               clip_from_world @ mirror_matrix(reference.view.plane_y), frame.view.camera.position,
                               floor_pixels)
    filled = filled_mask(buffers["reflection"], (width, height))
    rmse_available, psnr_available = rmse_psnr(frame.final, reference.final, available)
    rmse_floor, psnr_floor = rmse_psnr(frame.final, reference.final, floor_pixels)
    flip_mean, heat_map = flip(frame.final, reference.final)
    metrics = {
        **coverage(filled, available, floor_pixels),
        "rmse_available": rmse_available, "psnr_available": psnr_available,
        "rmse_floor": rmse_floor, "psnr_floor": psnr_floor,
        "flip": flip_mean, "ssim": ssim(frame.final, reference.final),
    }
    return metrics, heat_map


def against_reference(renderer: Renderer, frame: Frame) -> tuple[dict, np.ndarray, Frame]:
    """Render the planar reference of `frame`'s view and measure `frame` against it."""
    reference = renderer.render(frame.view.size, frame.params.replace(method="planar"), frame.view.camera,
                                dump=True)
    metrics, heat_map = evaluate(frame, reference, renderer.scene.floor)
    return metrics, heat_map, reference
