"""The independent truth the rendering tests measure against: the mirror math in numpy, float64,
written from the definitions (depth -> world -> mirror -> screen), not from the shaders."""

import numpy as np


def world_from_depth(inv_view_proj: np.ndarray, uv: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """World points (..., 3) from screen uv (..., 2) in [0, 1] and reversed-Z depth-buffer values
    (NDC z itself: 1 at the near plane, 0 at the far one)."""
    ndc = np.concatenate([uv * 2.0 - 1.0, depth[..., None], np.ones_like(depth)[..., None]], axis=-1)
    world = ndc @ inv_view_proj.T
    return world[..., :3] / world[..., 3:]


def project(clip_from_world: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Screen uv (..., 2) of world points (..., 3), and clip w (> 0 in front of the camera)."""
    clip = np.concatenate([points, np.ones_like(points[..., :1])], axis=-1) @ clip_from_world.T
    return clip[..., :2] / clip[..., 3:] * 0.5 + 0.5, clip[..., 3]


def mirror(points: np.ndarray, plane_y: float) -> np.ndarray:
    mirrored = points.copy()
    mirrored[..., 1] = 2.0 * plane_y - points[..., 1]
    return mirrored


def rt_sources(buffers: dict) -> dict:
    """For every RT texel as a source: the full-size depth texel under its centre, and the world
    point there (NaN where the depth is background)."""
    width, height = buffers["rt_size"]
    full_h, full_w = buffers["depth"].shape
    x, y = np.meshgrid(np.arange(width), np.arange(height))
    uv = (np.stack([x, y], -1) + 0.5) / [width, height]
    texel = (2 * np.stack([x, y], -1) + 1) * [full_w, full_h] // (2 * np.array([width, height]))
    depth = buffers["depth"][texel[..., 1], texel[..., 0]].astype(np.float64)
    clip_from_world = buffers["proj"].astype(np.float64) @ buffers["view"].astype(np.float64)
    exact_uv = (texel + 0.5) / [full_w, full_h]
    world = world_from_depth(np.linalg.inv(clip_from_world), exact_uv, depth)
    world[depth <= 0.0] = np.nan
    return {"uv": uv, "world": world, "clip_from_world": clip_from_world}


def smoothstep(edge0, edge1, x):
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def edge_fade(distance_to_edge, width):
    """glsl/sspr_fade.glsl's: 1 inside, falling to 0 over `width` toward an edge; width 0 is a hard edge."""
    return smoothstep(0.0, width, distance_to_edge) if width > 0 else np.ones_like(distance_to_edge)


def polygon_mask(corners_px: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Texels (h, w) whose centres lie inside the convex polygon with these pixel-space corners."""
    width, height = size
    x, y = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    following = np.roll(corners_px, -1, axis=0)
    orientation = np.sign(np.sum(corners_px[:, 0] * following[:, 1] - following[:, 0] * corners_px[:, 1]))
    inside = np.ones((height, width), bool)
    for a, b in zip(corners_px, following, strict=True):
        inside &= ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0])) * orientation >= 0
    return inside


def source_images(buffers: dict, params, plane_y: float, forward_y: float) -> tuple[np.ndarray, np.ndarray]:
    """Where each RT texel's source mirrors to, in RT texels (h, w, 2), LR stretch included, and
    its world point (h, w, 3); NaN over background."""
    sources = rt_sources(buffers)
    world = sources["world"]
    homogeneous = np.concatenate([mirror(world, plane_y), np.ones(world.shape[:-1] + (1,))], axis=-1)
    clip = homogeneous @ sources["clip_from_world"].T
    ndc = clip[..., :2] / clip[..., 3:]
    if params.lr_stretch_intensity > 0:
        beyond = np.clip(np.abs(ndc[..., 0]) - params.lr_stretch_threshold, 0.0, 1.0)
        height = world[..., 1] - plane_y
        ndc[..., 0] *= 1.0 + np.maximum(height, 0.0) * max(-forward_y, 0.0) * beyond * params.lr_stretch_intensity
    return (ndc * 0.5 + 0.5) * buffers["rt_size"], world


def image_steps(images: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per source, the longest and the shortest step (in RT texels) from its image to the images of
    its neighbours along x and along y, over the sides that are geometry (NaN where neither is)."""
    padded = np.pad(images, ((1, 1), (1, 1), (0, 0)), constant_values=np.nan)
    longest, shortest = [], []
    for axis in (1, 0):  # x (columns), then y (rows)
        forward = np.linalg.norm(np.roll(padded, -1, axis=axis)[1:-1, 1:-1] - images, axis=-1)
        backward = np.linalg.norm(images - np.roll(padded, 1, axis=axis)[1:-1, 1:-1], axis=-1)
        longest.append(np.fmax(forward, backward))
        shortest.append(np.fmin(forward, backward))
    return np.stack(longest, -1), np.stack(shortest, -1)


def footprint_reach(images: np.ndarray) -> np.ndarray:
    """How far from its image a source's quadrilateral can reach, in RT texels: its corners are
    interpolated from the images of its eight neighbours, or where a corner's fourth source is off
    the surface, from the completion of the other three (within twice the farthest neighbour's
    distance), or extrapolated by up to a whole step along each axis (toward a nearer surface, or
    at a silhouette's staircase), each step no longer than the farthest neighbour's distance: twice
    the farthest of the eight holds every case. One texel where no neighbour is geometry."""
    padded = np.pad(images, ((1, 1), (1, 1), (0, 0)), constant_values=np.nan)
    height, width = images.shape[:2]
    farthest = np.full((height, width), np.nan)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dx or dy:
                neighbour = padded[1 + dy:1 + dy + height, 1 + dx:1 + dx + width]
                farthest = np.fmax(farthest, np.linalg.norm(neighbour - images, axis=-1))
    return 2.0 * np.nan_to_num(farthest, nan=1.0)
