"""The planar reference and the SSR peer against the mirror math."""

import numpy as np
from mirror_math import mirror, polygon_mask, project
from scipy import ndimage
from scipy.spatial import ConvexHull
from support import BOX_SCENE, FRONT_FACE

from sspr_gl.frame import Renderer
from sspr_gl.scene import load_scene

BOX_CORNERS = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (0.0, 1.0) for z in (-0.5, 0.5)])
ONE_PIXEL = np.ones((3, 3), bool)


def convex_hull_mask(points_px: np.ndarray, size) -> np.ndarray:
    hull = points_px[ConvexHull(points_px).vertices]
    return polygon_mask(hull, size)


def test_planar_reference_is_the_mirrored_box(ctx, write_scene):
    scene = load_scene(write_scene(BOX_SCENE.format(extra="")))
    size = (200, 150)
    frame = Renderer(ctx, scene).render(size, scene.params.replace(method="planar"), dump=True)
    uv, w = project(frame.view.clip_from_world, mirror(BOX_CORNERS, frame.view.plane_y))
    assert (w > 0).all()
    expected = convex_hull_mask(uv * size, size)  # a convex solid's image is its corners' hull
    shown = frame.reflection[..., 3] > 0
    assert not (shown & ~ndimage.binary_dilation(expected, ONE_PIXEL)).any()
    assert not (ndimage.binary_erosion(expected, ONE_PIXEL) & ~shown).any()
    assert np.all(frame.reflection[shown][:, 3] == 1.0) and np.all(frame.reflection[~shown] == 0.0)

    # The mirror shows the box's front face lit as the front face is lit in the world.
    front = ndimage.binary_erosion(mirrored(frame, FRONT_FACE, size), ONE_PIXEL, iterations=2)
    scene_front = ndimage.binary_erosion(polygon_mask(project(frame.view.clip_from_world, FRONT_FACE)[0] * size, size),
                                         ONE_PIXEL, iterations=2)
    mirrored_colour = np.median(frame.reflection[front][:, :3], axis=0)
    world_colour = np.median(frame.buffers["color"][scene_front][:, :3], axis=0)
    assert np.abs(mirrored_colour - world_colour).max() <= 2 / 255


def mirrored(frame, face, size):
    uv, _ = project(frame.view.clip_from_world, mirror(face, frame.view.plane_y))
    return polygon_mask(uv * size, size)


def test_planar_reference_is_empty_for_a_camera_under_the_plane(ctx, renderers):
    renderer = renderers("default")
    camera = renderer.scene.camera
    under = type(camera)(position=(0.0, -1.0, 6.0), target=(0.0, 0.5, 0.0), fov_y=camera.fov_y)
    frame = renderer.render((80, 60), renderer.scene.params.replace(method="planar"), camera=under)
    assert np.all(frame.reflection == 0.0)


def test_ssr_hits_only_the_mirror_image_and_most_of_it(ctx, write_scene):
    scene = load_scene(write_scene(BOX_SCENE.format(extra="")))
    size = (200, 150)
    frame = Renderer(ctx, scene).render(size, scene.params.replace(method="ssr", rt_scale=1), dump=True)
    hit = frame.reflection[..., 3] > 0
    expected = mirrored(frame, FRONT_FACE, size)  # all of the box the camera can see
    assert not (hit & ~ndimage.binary_dilation(expected, ONE_PIXEL)).any(), "SSR hit where the mirror shows sky"
    interior = ndimage.binary_erosion(expected, ONE_PIXEL, iterations=2)
    assert (hit & interior).sum() >= 0.95 * interior.sum()
    assert np.all(frame.reflection[hit][:, 0] > 0.4) and np.all(frame.reflection[hit][:, 2] < 0.2)
