"""Accuracy against the ground truth, the planar reference, and against the ceiling.

A screen-space method can only show what the main camera saw, so each floor pixel is classed:

- floor: the floor is drawn there (inside its extent, in front of the scene);
- available: a floor pixel where the world point the ideal mirror shows (from the planar
  reference's depth) is really visible to the main camera: it projects onto the screen, and the
  point the main depth buffer holds at the pixel it lands in is within AVAILABLE_FOOTPRINTS pixel
  footprints of it (a footprint: the width one pixel covers at the point's distance). The pixel's
  centre is up to 0.7 pixels from where the point lands, so on a surface facing the camera the
  two points are that far apart; one and a half footprints also hold a surface turned up to about
  60 degrees away, and are far less than the distance between an occluder and what it hides, or
  between a solid's front and its back (what a lenient tolerance counted as seen).

Of the available pixels, those *within the samples*: the four main-view samples around where the
mirror's point lands are geometry of one surface, and their depths, interpolated bilinearly
there, give a point within AVAILABLE_FOOTPRINTS footprints of it (see within_samples_mask). The
rest lie *beyond the samples*: between a surface's last sample and the next surface (a
silhouette, or a fold the four straddle) or past the screen's outermost samples, where only an
extrapolation of the surface reaches the point and the samples say neither where the surface
ends nor how it bends. The ceiling knows the point exactly there, a method must guess; so the gap
is also given on each part.

On the available pixels three images are compared with the truth: the method's final image, and
the ceiling's (tools/ceiling.py: the main colour image read where the mirror's point projects,
nearest and bilinear; the better is reported), drawn through the same floor pass. The ceiling's
error there is what no screen-space method can avoid; a method's gap (ceiling PSNR minus its
PSNR) is its own. The method's error on the available pixels is split into classes:

- holes: the method left the pixel empty (its nearest reflection texel has no alpha);
- edges: within EDGE_REACH pixels of a step in the truth's reflection (a colour or alpha change
  of more than EDGE_STEP between neighbours): silhouettes, creases and the sky's border;
- interior: the rest,

each with its RMSE, its share of the squared error and the gap there. Errors are also reported over the whole
floor (what the user sees). All of it is numpy on read-back buffers in OpenGL texel order; the
perceptual metrics come from flip-evaluator and scikit-image.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import flip_evaluator
import numpy as np
from scipy import ndimage
from skimage.metrics import structural_similarity

from ..frame import Frame, Renderer
from ..gl.depth import BACKGROUND_DEPTH, NEAR_DEPTH
from ..params import Params
from ..scene import Camera, Floor
from ..view import FrameView, mirror_matrix
from .ceiling import FILTERS, CeilingReflection

AVAILABLE_FOOTPRINTS = 1.5
# The settings that move or hide content on purpose (the bump's offsets, the border fades, the
# LR stretch) off: where a method's own reconstruction is measured, as in the ceiling's gap.
NOTHING_HIDDEN = {"noise_intensity": 0.0, "fade_vertical": 0.0, "fade_horizontal": 0.0, "lr_stretch_intensity": 0.0}
EDGE_STEP = 0.05
EDGE_REACH = 2
ERROR_CLASSES = ("holes", "edges", "interior")
DEFINITIONS = {"truth": "planar reflection at full size", "available_footprints": AVAILABLE_FOOTPRINTS,
               "edge_step": EDGE_STEP, "edge_reach_pixels": EDGE_REACH,
               "ceiling": "the main colour image read where the ideal mirror's point projects, the better of "
                          "nearest and bilinear", "gap_db": "ceiling PSNR minus the method's, on the available pixels",
               "samples": "the available pixels whose mirrored point the main view's four samples around it "
                          "interpolate (within) and the rest (beyond)"}


def world_from_depth(depth: np.ndarray, clip_from_world: np.ndarray) -> np.ndarray:
    """World points (h, w, 3) at the pixel centres of a (reversed-Z) depth buffer drawn through
    `clip_from_world`."""
    height, width = depth.shape
    u, v = np.meshgrid((np.arange(width) + 0.5) / width, (np.arange(height) + 0.5) / height)
    return world_from_screen(u, v, depth, clip_from_world)


def world_from_screen(u: np.ndarray, v: np.ndarray, depth: np.ndarray, clip_from_world: np.ndarray) -> np.ndarray:
    """World points at screen uv and depth-buffer value, through `clip_from_world` (inf where the
    point is at infinity)."""
    ndc = np.stack([u * 2 - 1, v * 2 - 1, depth.astype(np.float64), np.ones_like(u)], axis=-1)
    point = ndc @ np.linalg.inv(clip_from_world).T
    w = point[..., 3:]
    finite = np.abs(w) > 0
    return np.where(finite, point[..., :3] / np.where(finite, w, 1.0), np.inf)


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


@dataclass
class MirrorPoints:
    """The world point the ideal mirror shows at each pixel (from the planar reference's mirror
    depth), where it lands on the main view's screen (uv; 0 where it does not, so that nothing
    reads past the screen), and the width a main-view pixel covers at its distance."""
    points: np.ndarray
    uv: np.ndarray
    on_screen: np.ndarray
    footprint: np.ndarray

    @classmethod
    def of(cls, mirror_depth: np.ndarray, view: FrameView, mirror_plane_y: float) -> MirrorPoints:
        clip_from_world = view.clip_from_world
        points = world_from_depth(mirror_depth, clip_from_world @ mirror_matrix(mirror_plane_y))
        uv, _, w = to_depth(points, clip_from_world)
        on_screen = (mirror_depth > BACKGROUND_DEPTH) & (w > 0) & np.all((uv >= 0) & (uv < 1), axis=-1)
        distance = np.linalg.norm(points - np.asarray(view.camera.position), axis=-1)
        footprint = distance * view.footprint_per_distance(mirror_depth.shape[0])
        return cls(points, np.where(on_screen[..., None], uv, 0.0), on_screen, footprint)

    def near(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Where the world points `a` and `b` lie within AVAILABLE_FOOTPRINTS footprints (at these
        points' distance) of each other."""
        with np.errstate(invalid="ignore"):  # inf - inf where neither is defined: not near
            return np.linalg.norm(a - b, axis=-1) <= AVAILABLE_FOOTPRINTS * self.footprint


def available_mask(main_depth: np.ndarray, mirrored: MirrorPoints, view: FrameView, floor: np.ndarray) -> np.ndarray:
    """Floor pixels whose mirrored world point the main camera really sees (see the module's
    docstring): on screen, and the point the main depth buffer holds at the pixel it lands in
    within AVAILABLE_FOOTPRINTS footprints of it."""
    height, width = main_depth.shape
    column = np.clip((mirrored.uv[..., 0] * width).astype(int), 0, width - 1)
    row = np.clip((mirrored.uv[..., 1] * height).astype(int), 0, height - 1)
    seen = world_from_depth(main_depth, view.clip_from_world)[row, column]
    geometry = main_depth[row, column] > BACKGROUND_DEPTH
    return floor & mirrored.on_screen & geometry & mirrored.near(seen, mirrored.points)


def within_samples_mask(main_depth: np.ndarray, mirrored: MirrorPoints, view: FrameView,
                        available: np.ndarray) -> np.ndarray:
    """Available pixels whose mirrored world point the main view's samples interpolate (see the
    module's docstring): the point lands between four samples (none past the screen's outermost
    ones), all geometry of one surface, and their depths, interpolated bilinearly there, give a
    point within AVAILABLE_FOOTPRINTS footprints of it. Depth is affine in screen space on a plane,
    so the interpolation is exact there and a straight edge across the four puts the point far
    off; an edge that cuts one sample off them may not, so that sample's point is also taken
    from the parallelogram of the other three, which must be within AVAILABLE_FOOTPRINTS
    footprints of its own (the four are symmetric in this: one sample's test is every one's)."""
    height, width = main_depth.shape
    clip_from_world = view.clip_from_world
    # Where the point lands, in the coordinates of the samples (sample i at i).
    x = mirrored.uv[..., 0] * width - 0.5
    y = mirrored.uv[..., 1] * height - 0.5
    inside = (x >= 0) & (x <= width - 1) & (y >= 0) & (y <= height - 1)
    column = np.clip(np.floor(x).astype(int), 0, width - 2)
    row = np.clip(np.floor(y).astype(int), 0, height - 2)
    fx, fy = np.clip(x - column, 0, 1), np.clip(y - row, 0, 1)
    depth = main_depth.astype(np.float64)
    d00, d10, d01, d11 = (depth[row + j, column + i] for j in (0, 1) for i in (0, 1))
    geometry = np.all([corner > BACKGROUND_DEPTH for corner in (d00, d10, d01, d11)], axis=0)
    u11, v11 = (column + 1.5) / width, (row + 1.5) / height  # sample (1, 1) of the four
    one_surface = mirrored.near(world_from_screen(u11, v11, d11, clip_from_world),
                                world_from_screen(u11, v11, d10 + d01 - d00, clip_from_world))
    interpolated = (d00 * (1 - fx) + d10 * fx) * (1 - fy) + (d01 * (1 - fx) + d11 * fx) * fy
    seen = world_from_screen(mirrored.uv[..., 0], mirrored.uv[..., 1], interpolated, clip_from_world)
    return available & inside & geometry & one_surface & mirrored.near(seen, mirrored.points)


def edge_mask(truth_reflection: np.ndarray) -> np.ndarray:
    """Pixels within EDGE_REACH of a step in the truth's reflection: a change of more than
    EDGE_STEP in any channel, alpha included, between horizontal or vertical neighbours."""
    step = np.zeros(truth_reflection.shape[:2], bool)
    across = np.abs(np.diff(truth_reflection, axis=1)).max(axis=-1) > EDGE_STEP
    along = np.abs(np.diff(truth_reflection, axis=0)).max(axis=-1) > EDGE_STEP
    step[:, 1:] |= across
    step[:, :-1] |= across
    step[1:] |= along
    step[:-1] |= along
    return ndimage.binary_dilation(step, np.ones((2 * EDGE_REACH + 1,) * 2, bool)) if step.any() else step


def filled_mask(buffers: dict, size: tuple[int, int]) -> np.ndarray:
    """Full-size pixels whose nearest reflection texel holds a reflection: it has any alpha, or
    (where the method says which texels a source reached, as the SSPR's "source" does) a source
    reached it, so that a texel a fade has taken to nothing is not counted a hole."""
    filled = _nearest(buffers["reflection"][..., 3] > 0, size)
    if "source" in buffers:  # at the RT's size, also where an upsampled history makes the reflection the screen's
        filled |= _nearest(buffers["source"][..., 0] >= 0, size)
    return filled


def _nearest(texels: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """A mask of texels read at the nearest texel of each full-size pixel."""
    width, height = size
    texel_height, texel_width = texels.shape[:2]
    column = (np.arange(width) + 0.5) * texel_width // width
    row = (np.arange(height) + 0.5) * texel_height // height
    return texels[row.astype(int)][:, column.astype(int)]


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


@dataclass
class Truth:
    """What every method's frame of one view is measured against: the planar reference, the
    ceiling in each filter, and the masks (see the module's docstring)."""
    reference: Frame
    ceilings: dict[str, Frame]
    floor: np.ndarray
    available: np.ndarray
    within_samples: np.ndarray
    edges: np.ndarray

    @classmethod
    def of(cls, renderer: Renderer, size: tuple[int, int], params: Params, camera: Camera | None = None) -> Truth:
        """The truth of a view drawn with `params` (its plane and floor look; the method is the
        planar reference's)."""
        truth_params = params.replace(method="planar")
        reference = renderer.render(size, truth_params, camera, dump=True)
        ceilings = {name: renderer.render(size, truth_params, camera, method=_ceiling(renderer, name))
                    for name in FILTERS}
        depth = reference.buffers["depth"]
        floor = floor_mask(depth, reference.view.clip_from_world, renderer.scene.floor)
        view = reference.view
        mirrored = MirrorPoints.of(reference.buffers["mirror_depth"], view, view.plane_y)
        available = available_mask(depth, mirrored, view, floor)
        within_samples = within_samples_mask(depth, mirrored, view, available)
        return cls(reference, ceilings, floor, available, within_samples, edge_mask(reference.reflection))


_CEILINGS: weakref.WeakKeyDictionary[Renderer, dict[str, CeilingReflection]] = weakref.WeakKeyDictionary()


def _ceiling(renderer: Renderer, filter: str) -> CeilingReflection:
    """The ceiling in `filter` for this renderer's scene, made on first use and kept while the
    renderer lives (its shader and targets are made once, as a method's are)."""
    ceilings = _CEILINGS.setdefault(renderer, {})
    if filter not in ceilings:
        ceilings[filter] = CeilingReflection(renderer.ctx, renderer.scene_pass, filter)
    return ceilings[filter]


def _squared_error(image: Frame, truth: Truth) -> np.ndarray:
    """Each pixel's squared RGB error against the truth, the mean of the three channels."""
    return np.mean((image.final[..., :3].astype(np.float64) - truth.reference.final[..., :3]) ** 2, axis=-1)


def _scored(mask: np.ndarray, squared: np.ndarray, ceiling_squared: np.ndarray | None, available: np.ndarray) -> dict:
    """The pixels of `mask`, the method's RMSE there and its share of its squared error on the
    available pixels; with the ceiling's squared error, the ceiling's RMSE and PSNR there, its
    share and the gap."""
    def rmse_share(values: np.ndarray) -> tuple[float | None, float | None]:
        total = float(values[available].sum())
        return (math.sqrt(float(values[mask].mean())) if mask.any() else None,
                float(values[mask].sum()) / total if total > 0 else None)

    def psnr(rmse: float | None) -> float | None:
        return 20.0 * math.log10(1.0 / rmse) if rmse else None

    rmse, share = rmse_share(squared)
    scores = {"pixels": int(mask.sum()), "rmse": rmse, "share": share}
    if ceiling_squared is not None:
        ceiling_rmse, ceiling_share = rmse_share(ceiling_squared)
        scores |= {"ceiling_rmse": ceiling_rmse, "ceiling_psnr": psnr(ceiling_rmse), "ceiling_share": ceiling_share,
                   "gap_db": gap_db(psnr(rmse), psnr(ceiling_rmse))}
    return scores


def class_masks(truth: Truth, filled: np.ndarray) -> dict[str, np.ndarray]:
    """The available pixels of each error class (see the module's docstring)."""
    available = truth.available
    return {"holes": available & ~filled, "edges": available & filled & truth.edges,
            "interior": available & filled & ~truth.edges}


def sample_masks(truth: Truth) -> dict[str, np.ndarray]:
    """The available pixels within the samples and beyond them (see the module's docstring)."""
    return {"within": truth.within_samples, "beyond": truth.available & ~truth.within_samples}


def _scored_parts(masks: dict[str, np.ndarray], squared: np.ndarray, ceiling_squared: np.ndarray | None,
                  truth: Truth) -> dict:
    return {name: _scored(mask, squared, ceiling_squared, truth.available) for name, mask in masks.items()}


def ceiling_scores(truth: Truth) -> dict:
    """The ceiling's PSNR on the available pixels in each filter, and the better one."""
    by_filter = {}
    for name, ceiling in truth.ceilings.items():
        rmse, psnr = rmse_psnr(ceiling.final, truth.reference.final, truth.available)
        filled = ceiling.reflection[..., 3] > 0
        by_filter[name] = {"rmse_available": rmse, "psnr_available": psnr,
                           "classes": _scored_parts(class_masks(truth, filled), _squared_error(ceiling, truth),
                                                    None, truth)}
    best = max(by_filter, key=lambda name: math.inf if by_filter[name]["psnr_available"] is None
               else by_filter[name]["psnr_available"])
    return {"filter": best, **by_filter[best], "by_filter": by_filter}


def gap_db(method_psnr: float | None, ceiling_psnr: float | None) -> float | None:
    """How far under the ceiling a method is, in dB (None where either is exact or unmeasured)."""
    return None if method_psnr is None or ceiling_psnr is None else ceiling_psnr - method_psnr


def evaluate(frame: Frame, truth: Truth) -> tuple[dict, np.ndarray]:
    """Every metric of a method's frame (rendered with dump=True) against the truth of its view.
    Returns the metrics and the FLIP heat map."""
    height, width = frame.final.shape[:2]
    reference = truth.reference
    filled = filled_mask(frame.buffers, (width, height))
    rmse_available, psnr_available = rmse_psnr(frame.final, reference.final, truth.available)
    rmse_floor, psnr_floor = rmse_psnr(frame.final, reference.final, truth.floor)
    ceiling = ceiling_scores(truth)
    # The method's squared error and the better ceiling's, which every class and part is scored on.
    squared = _squared_error(frame, truth)
    ceiling_squared = _squared_error(truth.ceilings[ceiling["filter"]], truth)
    flip_mean, heat_map = flip(frame.final, reference.final)
    metrics = {
        **coverage(filled, truth.available, truth.floor),
        "rmse_available": rmse_available, "psnr_available": psnr_available,
        "ceiling": ceiling, "gap_db": gap_db(psnr_available, ceiling["psnr_available"]),
        "classes": _scored_parts(class_masks(truth, filled), squared, ceiling_squared, truth),
        "samples": _scored_parts(sample_masks(truth), squared, ceiling_squared, truth),
        "rmse_floor": rmse_floor, "psnr_floor": psnr_floor,
        "flip": flip_mean, "ssim": ssim(frame.final, reference.final),
    }
    return metrics, heat_map


def against_reference(renderer: Renderer, frame: Frame, truth: Truth | None = None) -> tuple[dict, np.ndarray, Truth]:
    """Measure `frame` against the truth of its view (made here unless given, with the frame's
    own parameters: the same plane and floor look)."""
    truth = truth or Truth.of(renderer, frame.view.size, frame.params, frame.view.camera)
    metrics, heat_map = evaluate(frame, truth)
    return metrics, heat_map, truth
