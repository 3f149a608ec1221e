"""The SSPR against the mirror math: where reflections land, which source wins, what each hash
holds. Every expectation is computed in numpy from the dumped depth and matrices (mirror_math.py)
or from the scene's known geometry, never from another render."""

import numpy as np
import pytest
from mirror_math import edge_fade, footprint_reach, mirror, polygon_mask, project, rt_sources, smoothstep, source_images
from scipy import ndimage
from support import BOX_SCENE, FRONT_FACE, WALL, render_dump

from sspr_gl.errors import UserError
from sspr_gl.frame import Renderer
from sspr_gl.params import ENCODINGS, PROJECTION_BUFFERS
from sspr_gl.passes.sspr import rt_size
from sspr_gl.passes.sspr.shown import HOLE_MARCH
from sspr_gl.passes.sspr.targets import EMPTY_HASH
from sspr_gl.scene import Camera, load_scene
from sspr_gl.tools import metrics
from sspr_gl.view import mirror_matrix


def written_mask(frame) -> np.ndarray:
    """RT texels some source reached, in either encoding."""
    return frame.buffers["source"][..., 0] >= 0


def mirrored_face_mask(frame, face=FRONT_FACE) -> np.ndarray:
    """RT texels inside the screen image of the face's mirror image."""
    clip_from_world = frame.view.clip_from_world
    uv, w = project(clip_from_world, mirror(face, frame.view.plane_y))
    assert (w > 0).all()
    return polygon_mask(uv * frame.reflection_size, frame.reflection_size)


@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize("size", [(160, 120), (161, 97)])
@pytest.mark.parametrize("rt_scale", [1, 2, 4, 8])
def test_box_reflects_to_its_mirror_image_within_one_texel(ctx, write_scene, size, rt_scale, encoding):
    frame = render_dump(ctx, write_scene(BOX_SCENE.format(extra="")), size, rt_scale=rt_scale, encoding=encoding)
    assert frame.reflection_size == (-(-size[0] // rt_scale), -(-size[1] // rt_scale))
    covered = written_mask(frame)
    expected = mirrored_face_mask(frame)
    assert expected.sum() >= 2, "the mirror image must cover texels for the test to mean anything"

    one_texel = np.ones((3, 3), bool)
    stray = covered & ~ndimage.binary_dilation(expected, one_texel)
    assert not stray.any(), f"{stray.sum()} texels covered more than one texel from the mirror image"
    missed = ndimage.binary_erosion(expected, one_texel) & ~covered
    assert not missed.any(), f"{missed.sum()} texels inside the mirror image left empty"
    # With the fades off, every covered texel is fully present; a texel no source reached shows a
    # reflection only where Resolve fills a hole from a texel within its reach.
    assert np.all(frame.reflection[covered][:, 3] == 1.0)
    shown = frame.reflection[..., 3] > 0
    reach = np.ones((2 * HOLE_MARCH + 1,) * 2, bool)
    assert not (shown & ~covered & ~ndimage.binary_dilation(covered, reach)).any()
    assert np.all(frame.reflection[~shown] == 0.0)


# Views that stress the numbers: a depth range of 10^7 (24-bit depth, reconstruction from a
# steep non-linear depth), a camera 8 cm above the plane (mirror images squeezed into a few rows),
# a rolled camera (source rows no longer run along the plane), and a camera close to the box.
HARD_VIEWS = {
    "near 0.001 far 10000": {"position": (0.0, 1.6, 4.0), "target": (0.0, 0.3, 0.0), "near": 0.001, "far": 10000.0},
    "grazing": {"position": (0.0, 0.08, 4.0), "target": (0.0, 0.3, 0.0)},
    "rolled 20 degrees": {"position": (0.0, 1.6, 4.0), "target": (0.0, 0.3, 0.0), "up": (0.36, 1.0, 0.0)},
    "close up": {"position": (0.0, 1.2, 1.2), "target": (0.0, 0.3, 0.0), "near": 0.01},
}


@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize("rt_scale", [1, 2])
@pytest.mark.parametrize("view", HARD_VIEWS)
def test_box_mirror_image_holds_on_hard_views(ctx, write_scene, view, rt_scale, encoding):
    scene = load_scene(write_scene(BOX_SCENE.format(extra="")))
    frame = Renderer(ctx, scene).render((200, 150), scene.params.replace(rt_scale=rt_scale, encoding=encoding),
                                        camera=Camera(**HARD_VIEWS[view]), dump=True)
    covered = written_mask(frame)
    expected = mirrored_face_mask(frame)
    assert expected.sum() > 50
    one_texel = np.ones((3, 3), bool)
    assert not (covered & ~ndimage.binary_dilation(expected, one_texel)).any()
    assert not (ndimage.binary_erosion(expected, one_texel) & ~covered).any()


def test_source_nearest_the_plane_wins(ctx, write_scene):
    """A tall wall behind the box: its sources above the box's silhouette mirror into the box's
    mirror image too, and the box, nearer the plane, must win there, as in a real mirror."""
    frame = render_dump(ctx, write_scene(BOX_SCENE.format(extra=WALL)), (200, 150), rt_scale=1)
    box_image = ndimage.binary_erosion(mirrored_face_mask(frame), np.ones((3, 3), bool))

    sources = rt_sources(frame.buffers)
    on_wall = sources["world"][..., 2] < -1.0
    target_uv, _ = project(sources["clip_from_world"], mirror(sources["world"][on_wall], frame.view.plane_y))
    target = np.floor(target_uv * frame.reflection_size).astype(int)
    inside = (target >= 0).all(axis=1) & (target < frame.reflection_size).all(axis=1)
    wall_hits = box_image[target[inside, 1], target[inside, 0]]
    assert wall_hits.sum() > 20, "the wall's sources must compete for the box's texels"

    color = frame.reflection[box_image]
    assert np.all(color[:, 0] > 0.5) and np.all(color[:, 2] < 0.3), "the box (red) must win over the wall (blue)"


STRETCHES = {"off": {"lr_stretch_intensity": 0.0}, "default": {},
             "strongest": {"lr_stretch_threshold": 0.0, "lr_stretch_intensity": 8.0}}


@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize("scene_name", ["default", "hall"])
@pytest.mark.parametrize("stretch", STRETCHES)
def test_every_source_mirrors_back_near_where_it_was_written(ctx, renderers, scene_name, stretch, encoding):
    """Decode each texel's source, redo the mirror projection (and the LR stretch) in float64 from
    the dumped depth and matrices, and find the texel within the reach of that source's
    quadrilateral (mirror_math.footprint_reach), and the texels more a hole Resolve fills from
    a neighbour may be away."""
    renderer = renderers(scene_name)
    params = renderer.scene.params.replace(rt_scale=2, encoding=encoding, **STRETCHES[stretch])
    frame = renderer.render((240, 160), params, dump=True)
    buffers = frame.buffers
    written = np.argwhere(written_mask(frame))  # (row, column)
    assert len(written) > 100
    images, world = source_images(buffers, params, frame.view.plane_y, -buffers["view"][2, 1])
    source = buffers["source"][written[:, 0], written[:, 1]]
    assert np.isfinite(world[source[:, 1], source[:, 0]]).all(), "every written source is a real surface point"
    assert (world[source[:, 1], source[:, 0], 1] > frame.view.plane_y).all(), "no source at or under the plane"

    reach = footprint_reach(images)
    distance = np.linalg.norm(images[source[:, 1], source[:, 0]] - (written[:, ::-1] + 0.5), axis=-1)
    assert (distance <= reach[source[:, 1], source[:, 0]] + HOLE_MARCH + 1e-3).all()


@pytest.mark.parametrize("scene_name", ["default", "hall", "dense"])
def test_each_texel_shows_the_point_the_ideal_mirror_shows(ctx, renderers, scene_name):
    """At RT scale 1, on the floor pixels the main camera really sees (metrics.available_mask),
    the source a texel shows is the world point the planar reference's mirror shows there: within
    the pixel footprints that availability allows, bar a sliver at silhouettes, where a source's
    square straddles the edge and which surface a texel shows is a matter of sub-pixel position."""
    renderer = renderers(scene_name)
    params = renderer.scene.params.replace(rt_scale=1, fade_vertical=0.0, fade_horizontal=0.0,
                                           lr_stretch_intensity=0.0, noise_intensity=0.0)
    size = (320, 180)
    frame = renderer.render(size, params, dump=True)
    truth = metrics.Truth.of(renderer, size, params)
    filled = (frame.buffers["source"][..., 0] >= 0) & truth.available  # RT scale 1: texels are pixels
    assert filled.sum() > 500
    source = frame.buffers["source"][filled]
    shown = metrics.world_from_depth(frame.buffers["depth"], frame.view.clip_from_world)[source[:, 1], source[:, 0]]
    seen = metrics.world_from_depth(truth.reference.buffers["mirror_depth"],
                                    frame.view.clip_from_world @ mirror_matrix(frame.view.plane_y))[filled]
    distance = np.linalg.norm(seen - np.asarray(frame.view.camera.position), axis=-1)
    footprint = 2.0 * distance / (frame.view.clip_from_eye[1, 1] * size[1])
    wrong = np.linalg.norm(shown - seen, axis=-1) > 3.0 * footprint
    assert wrong.mean() <= 0.01, f"{wrong.sum()} of {filled.sum()} texels show another surface than the mirror"


def test_the_fade_follows_the_source_position(ctx, renderers):
    renderer = renderers("default")
    params = renderer.scene.params.replace(fade_vertical=0.6, fade_horizontal=0.8, rt_scale=2)
    frame = renderer.render((200, 120), params, dump=True)
    written = frame.buffers["source"][..., 0] >= 0
    uv = (frame.buffers["source"][written] + 0.5) / frame.reflection_size
    expected = (smoothstep(0.0, 0.6, 1.0 - uv[:, 1]) * smoothstep(0.0, 0.8, 1.0 - np.abs(uv[:, 0] * 2 - 1)))
    alpha = frame.reflection[written][:, 3]
    assert np.abs(alpha - expected).max() <= 1 / 255 + 1e-6
    assert alpha.min() < alpha.max(), "the fades must vary over the image for the test to mean anything"


def test_zero_fade_widths_give_full_alpha(ctx, renderers):
    renderer = renderers("hall")
    params = renderer.scene.params.replace(fade_vertical=0.0, fade_horizontal=0.0)
    frame = renderer.render((150, 101), params, dump=True)
    written = frame.buffers["source"][..., 0] >= 0
    assert written.sum() > 100
    assert np.all(frame.reflection[written][:, 3] == 1.0)


def test_resolve_reads_the_source_colour(ctx, renderers):
    """Read at the sample (color_read = sample; the surface read has tests of its own), the
    resolved colour is the scene colour at the decoded source, times its fade."""
    renderer = renderers("default")
    params = renderer.scene.params.replace(rt_scale=1, fade_vertical=0.3, fade_horizontal=0.35, color_read="sample")
    frame = renderer.render((160, 90), params, dump=True)
    buffers = frame.buffers
    written = buffers["source"][..., 0] >= 0
    source = buffers["source"][written]
    color = buffers["color"][source[:, 1], source[:, 0], :3]
    fade = edge_fade(1.0 - (source[:, 1] + 0.5) / frame.reflection_size[1], params.fade_vertical) * \
        edge_fade(1.0 - np.abs((source[:, 0] + 0.5) / frame.reflection_size[0] * 2 - 1), params.fade_horizontal)
    assert np.abs(buffers["reflection"][written][:, :3] - color * fade[:, None]).max() <= 1.5 / 255


def test_camera_under_the_plane_sees_no_reflection(ctx, renderers):
    renderer = renderers("default")
    camera = renderer.scene.camera
    under = type(camera)(position=(0.0, -1.0, 6.0), target=(0.0, 0.5, 0.0), fov_y=camera.fov_y)
    frame = renderer.render((120, 80), camera=under, dump=True)
    assert np.all(frame.buffers["hash"] == EMPTY_HASH)
    assert np.all(frame.reflection == 0.0)


def test_rt_size_is_the_ceiling_of_size_over_scale():
    assert rt_size((1280, 720), 2, "seed") == (640, 360)
    assert rt_size((161, 97), 4, "seed") == (41, 25)
    assert rt_size((1, 1), 8, "exact") == (1, 1)


def test_the_seed_hash_refuses_what_it_cannot_address():
    assert rt_size((8192, 64), 2, "seed") == (4096, 32)
    with pytest.raises(UserError, match="addresses source texels only up to 4096 per side: use encoding=exact"):
        rt_size((8194, 64), 2, "seed")
    assert rt_size((8194, 64), 1, "exact") == (8194, 64)


@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize("scene_name, rt_scale", [("default", 1), ("hall", 2), ("dense", 4)])
def test_the_storage_buffer_path_matches_the_image_path_bit_for_bit(renderers, scene_name, rt_scale, encoding):
    renderer = renderers(scene_name)
    params = renderer.scene.params.replace(rt_scale=rt_scale, encoding=encoding, lr_stretch_intensity=2.0)
    image = renderer.render((200, 120), params.replace(projection_buffer="image"), dump=True)
    ssbo = renderer.render((200, 120), params.replace(projection_buffer="ssbo"), dump=True)
    assert (image.buffers["source"] >= 0).sum() > 100
    for key in image.buffers:
        assert np.array_equal(image.buffers[key], ssbo.buffers[key]), key
    assert np.array_equal(image.final, ssbo.final)


def test_a_rolled_camera_keeps_the_box_in_front_with_the_exact_encoding(ctx, write_scene):
    """Upside down, the seed's row order puts the wall's sources first; the exact pick does not."""
    scene = load_scene(write_scene(BOX_SCENE.format(extra=WALL)))
    renderer = Renderer(ctx, scene)
    upside_down = Camera(position=(0.0, 1.6, 4.0), target=(0.0, 0.3, 0.0), up=(0.0, -1.0, 0.0))
    for encoding, box_wins in (("exact", True), ("seed", False)):
        frame = renderer.render((200, 150), scene.params.replace(rt_scale=1, encoding=encoding),
                                camera=upside_down, dump=True)
        box_image = ndimage.binary_erosion(mirrored_face_mask(frame), np.ones((3, 3), bool))
        red = frame.reflection[box_image][:, 0] > 0.5
        assert red.all() if box_wins else red.mean() < 0.5, encoding


@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize("storage", PROJECTION_BUFFERS)
def test_a_frame_keeps_nothing_of_the_frame_before(ctx, renderers, encoding, storage):
    """Clear empties every layer: a frame after another view is the frame a fresh renderer makes."""
    scene = renderers("default").scene
    params = scene.params.replace(rt_scale=2, encoding=encoding, projection_buffer=storage)
    other = Camera(position=(3.0, 0.8, 2.0), target=(-1.0, 0.4, 0.0))
    used = Renderer(ctx, scene)
    used.render((120, 80), params, camera=other, dump=True)
    after = used.render((120, 80), params, dump=True)
    fresh = Renderer(ctx, scene).render((120, 80), params, dump=True)
    written = fresh.buffers["source"][..., 0] >= 0
    assert written.any() and not written.all()  # empty texels are empty, not left as allocated
    for key in fresh.buffers:
        assert np.array_equal(after.buffers[key], fresh.buffers[key]), key
