"""The metrics: exact on small synthetic images, and the availability mask against an
independent ray caster on a scene built to have occluded and off-screen regions."""

import math

import numpy as np
import pytest
from scipy import ndimage

from sspr_gl.frame import Renderer
from sspr_gl.scene import load_scene
from sspr_gl.tools import metrics
from sspr_gl.tools.hardcases import box_table


def test_rmse_and_psnr_are_exact():
    reference = np.zeros((2, 2, 4))
    test = reference.copy()
    test[0, 0, :3] = [0.3, 0.0, 0.0]  # one squared error of 0.09 among 12 channel values
    test[1, 1, :3] = [0.5, 0.5, 0.5]  # outside the mask below
    mask = np.array([[True, True], [True, False]])
    rmse, psnr = metrics.rmse_psnr(test, reference, mask)
    assert rmse == pytest.approx(math.sqrt(0.09 / 9))
    assert psnr == pytest.approx(20 * math.log10(1 / rmse))
    assert metrics.rmse_psnr(reference, reference, mask) == (0.0, None)
    assert metrics.rmse_psnr(test, reference, np.zeros((2, 2), bool)) == (None, None)


def test_coverage_holes_and_leak_count_the_right_pixels():
    floor = np.array([[1, 1, 1, 1], [1, 1, 1, 1], [0, 0, 0, 0]], bool)
    available = np.array([[1, 1, 1, 0], [1, 0, 0, 0], [0, 0, 0, 0]], bool)
    filled = np.array([[1, 1, 0, 1], [0, 1, 0, 0], [1, 0, 0, 0]], bool)
    assert metrics.coverage(filled, available, floor) == {
        "floor_pixels": 8, "available_pixels": 4,
        "coverage": 2 / 4, "holes": 2 / 4,
        "leak": 2 / 8,  # (0, 3) and (1, 1); (2, 0) is off the floor
    }
    assert metrics.coverage(filled, np.zeros_like(floor), np.zeros_like(floor))["coverage"] is None


def test_filled_mask_takes_the_nearest_reflection_texel():
    reflection = np.zeros((2, 3, 4))
    reflection[0, 2, 3] = 0.5
    reflection[1, 0, 3] = 1.0
    filled = metrics.filled_mask({"reflection": reflection}, (6, 4))
    expected = np.zeros((4, 6), bool)
    expected[0:2, 4:6] = True
    expected[2:4, 0:2] = True
    assert np.array_equal(filled, expected)


def test_filled_mask_reads_a_screen_size_reflection_and_rt_size_sources_each_at_their_own_size():
    """With an upsampled history the SSPR's reflection is the screen's and its sources the RT's."""
    reflection = np.zeros((4, 6, 4))
    reflection[0, 0, 3] = 1.0
    source = np.full((2, 3, 2), -1)
    source[1, 2] = (0, 0)  # a texel a fade took to nothing: reached, not a hole
    filled = metrics.filled_mask({"reflection": reflection, "source": source}, (6, 4))
    expected = np.zeros((4, 6), bool)
    expected[0, 0] = True
    expected[2:4, 4:6] = True
    assert np.array_equal(filled, expected)


def test_perceptual_metrics_are_zero_error_on_identical_images():
    rng = np.random.default_rng(1)
    image = rng.random((32, 48, 4)).astype(np.float32)
    mean, heat_map = metrics.flip(image, image)
    assert mean == 0.0 and heat_map.shape == (32, 48, 3)
    assert metrics.ssim(image, image) == pytest.approx(1.0)
    assert metrics.ssim(image[:5, :5], image[:5, :5]) is None
    noisy = np.clip(image + 0.2, 0, 1)
    assert metrics.flip(noisy, image)[0] > 0.01 and metrics.ssim(noisy, image) < 0.99


# A wall too tall for the screen (its reflection near the camera shows parts above the top
# edge: off screen) and a floating shelf in front of it (the mirror shows its underside and the
# wall under it, both hidden from a camera above). Axis-aligned boxes only, so the ray caster
# below stays exact.
BOXES = {"wall": ((0.0, 2.5, -3.0), (8.0, 5.0, 0.4)), "shelf": ((0.3, 1.0, 0.0), (2.0, 0.2, 1.5))}
AVAILABILITY_SCENE = """
    [camera]
    position = [0.0, 1.6, 5.0]
    target = [0.0, 0.0, 0.0]
    fov_y = 50.0
    near = 0.1
    far = 50.0
    [light]
    direction = [0.0, -1.0, -0.5]
    [floor]
    extent = [20.0, 20.0]
""" + "".join(box_table(name, size, centre) for name, (centre, size) in BOXES.items())


def first_box_hits(origin, direction):
    """Ray parameter t of the nearest box each ray meets (slab test), inf where none, and the
    box's index in BOXES (-1 where none)."""
    nearest = np.full(origin.shape[:-1], np.inf)
    which = np.full(origin.shape[:-1], -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        for index, (centre, size) in enumerate(BOXES.values()):
            low, high = np.subtract(centre, np.divide(size, 2)), np.add(centre, np.divide(size, 2))
            t1, t2 = (low - origin) / direction, (high - origin) / direction
            enter = np.nanmax(np.minimum(t1, t2), axis=-1)
            leave = np.nanmin(np.maximum(t1, t2), axis=-1)
            hit = (leave >= np.maximum(enter, 0)) & (enter > 1e-9) & (enter < nearest)
            nearest = np.where(hit, enter, nearest)
            which = np.where(hit, index, which)
    return nearest, which


def first_box_hit(origin, direction):
    return first_box_hits(origin, direction)[0]


def ray_cast_availability(camera, size):
    """The truth, from the camera's definition alone: floor pixels, and those whose mirror point
    the camera sees."""
    width, height = size
    eye = np.array(camera.position)
    forward = camera.forward
    right = np.cross(forward, camera.up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    tan_y = math.tan(math.radians(camera.fov_y) / 2)
    tan_x = tan_y * width / height
    x, y = np.meshgrid((np.arange(width) + 0.5) / width * 2 - 1, (np.arange(height) + 0.5) / height * 2 - 1)
    direction = forward + x[..., None] * tan_x * right + y[..., None] * tan_y * up
    with np.errstate(divide="ignore", invalid="ignore"):
        t_floor = -eye[1] / direction[..., 1]
    point = eye + direction * np.where(t_floor > 0, t_floor, 0)[..., None]
    floor = (t_floor > 0) & (first_box_hit(np.broadcast_to(eye, direction.shape), direction) > t_floor)
    floor &= (np.abs(point[..., 0]) <= 10) & (np.abs(point[..., 2]) <= 10)

    bounced = direction * [1, -1, 1]
    t_mirror = first_box_hit(point, bounced)
    shows = floor & np.isfinite(t_mirror)
    target = point + bounced * np.where(shows, t_mirror, 0)[..., None]
    to_target = target - eye
    depth = to_target @ forward
    on_screen = shows & (depth > camera.near) & (np.abs(to_target @ right) < tan_x * depth) & \
        (np.abs(to_target @ up) < tan_y * depth)
    seen = first_box_hit(np.broadcast_to(eye, to_target.shape), to_target) >= 1 - 1e-6
    return floor, shows, on_screen, on_screen & seen


def test_availability_matches_a_ray_caster_on_occluded_and_off_screen_regions(ctx, write_scene):
    scene = load_scene(write_scene(AVAILABILITY_SCENE))
    size = (160, 120)
    renderer = Renderer(ctx, scene)
    frame = renderer.render(size, scene.params, dump=True)
    reference = renderer.render(size, scene.params.replace(method="planar"), dump=True)

    floor_truth, shows, on_screen, available_truth = ray_cast_availability(scene.camera, size)
    assert (shows & ~on_screen).sum() > 100, "the case must have mirror points off screen"
    assert (on_screen & ~available_truth).sum() > 100, "the case must have mirror points hidden from the camera"
    assert available_truth.sum() > 500

    clip_from_world = frame.view.clip_from_world
    floor = metrics.floor_mask(frame.buffers["depth"], clip_from_world, scene.floor)
    mirrored = metrics.MirrorPoints.of(reference.buffers["mirror_depth"], frame.view, 0.0)
    available = metrics.available_mask(frame.buffers["depth"], mirrored, frame.view, floor)
    for computed, truth in ((floor, floor_truth), (available, available_truth)):
        boundary = ndimage.binary_dilation(truth, np.ones((3, 3), bool)) & \
            ~ndimage.binary_erosion(truth, np.ones((3, 3), bool))
        wrong = computed != truth
        # Within a pixel of an edge, pixel-centre sampling of the rasterized buffers and of the
        # exact rays may disagree; anywhere else is a real error.
        assert not (wrong & ~boundary).any(), f"{(wrong & ~boundary).sum()} pixels wrong away from any boundary"
        # A mask shifted by a pixel would be wrong on about half of the band.
        assert wrong.sum() <= 0.25 * boundary.sum()


def test_within_samples_are_the_points_whose_four_samples_see_their_box(ctx, write_scene):
    """A mirrored point is within the samples where the four main-view samples around where it
    lands all see the box it lies on (a box's faces are planes, so interpolation there is exact
    but at a crease), checked against rays cast through those four samples."""
    scene = load_scene(write_scene(AVAILABILITY_SCENE))
    size = (160, 120)
    width, height = size
    renderer = Renderer(ctx, scene)
    reference = renderer.render(size, scene.params.replace(method="planar"), dump=True)
    view = reference.view
    depth, mirror_depth = reference.buffers["depth"], reference.buffers["mirror_depth"]
    floor = metrics.floor_mask(depth, view.clip_from_world, scene.floor)
    mirrored = metrics.MirrorPoints.of(mirror_depth, view, 0.0)
    available = metrics.available_mask(depth, mirrored, view, floor)
    within = metrics.within_samples_mask(depth, mirrored, view, available)

    eye = np.asarray(scene.camera.position, float)
    _, mirrored_box = first_box_hits(np.broadcast_to(eye, mirrored.points.shape), mirrored.points - eye)
    x, y = mirrored.uv[..., 0] * width - 0.5, mirrored.uv[..., 1] * height - 0.5
    column, row = np.floor(x).astype(int), np.floor(y).astype(int)
    inside = (column >= 0) & (column < width - 1) & (row >= 0) & (row < height - 1)
    near, far = metrics.pixel_rays(size, view.clip_from_world)
    _, sample_box = first_box_hits(near, far)
    same_box = inside.copy()
    for j in (0, 1):
        for i in (0, 1):
            seen = sample_box[np.clip(row + j, 0, height - 1), np.clip(column + i, 0, width - 1)]
            same_box &= seen == mirrored_box
    truth = available & same_box
    beyond = available & ~truth
    assert beyond.sum() > 50 and truth.sum() > 500, "the case must have points within and beyond the samples"
    # Every point the mask puts within the samples has them on its box.
    assert not (within & ~truth).any()
    # Of those whose samples see their box, only a crease the cell straddles may put the
    # interpolated point off the surface by more than the tolerance.
    assert (truth & ~within).sum() <= 0.01 * truth.sum()
