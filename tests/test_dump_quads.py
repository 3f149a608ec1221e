"""The dump's mirrored quadrilaterals (sspr/quads.py) are the ones Project wrote with: every texel a
source won lies in that source's quadrilateral, the exact encoding's least height is its winner's
own, and every corner of a quadrilateral without its margin lies within the reach the mirror math
(numpy, from the dumped depth) gives around the source's image."""

import numpy as np
import pytest
from mirror_math import footprint_reach, source_images
from support import glsl_constant

from sspr_gl.params import ENCODINGS
from sspr_gl.tools import metrics

SIZE = (160, 90)


def dumped(renderers, scene_name, **changes):
    renderer = renderers(scene_name)
    return renderer.render(SIZE, renderer.scene.params.replace(**changes), dump=True)


def winners(buffers):
    """The texels some source won, (x, y) each, and those sources."""
    source = buffers["source"]
    ys, xs = np.nonzero(source[..., 0] >= 0)
    return xs, ys, source[ys, xs, 0], source[ys, xs, 1]


@pytest.mark.parametrize("scene_name", ["default", "hall"])
@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize("rt_scale", [1, 2])
def test_every_texel_lies_in_the_quadrilateral_of_the_source_that_won_it(renderers, scene_name, encoding, rt_scale):
    buffers = dumped(renderers, scene_name, encoding=encoding, rt_scale=rt_scale).buffers
    xs, ys, sources_x, sources_y = winners(buffers)
    assert xs.size > 100
    assert buffers["quad_covers"][sources_y, sources_x].all()
    corners = buffers["quads"][sources_y, sources_x].astype(np.float64)  # (n, 4, 2)
    centres = np.stack([xs + 0.5, ys + 0.5], axis=-1)[:, None, :]
    edges = np.roll(corners, -1, axis=1) - corners
    to_centre = centres - corners
    cross = edges[..., 0] * to_centre[..., 1] - edges[..., 1] * to_centre[..., 0]
    # Inside or on the border, as sspr_mirror.glsl's covers() has it (never left of an edge), to
    # float32's rounding of corners some hundreds of texels from the origin.
    rounding = 1e-5 * np.linalg.norm(edges, axis=-1) * (np.abs(corners).max() + 1.0)
    assert (cross <= rounding).all()


@pytest.mark.parametrize("scene_name, rt_scale", [("hall", 1), ("default", 2)])
def test_every_exact_least_height_names_the_source_whose_own_it_is(renderers, scene_name, rt_scale):
    """Pick places each source's quadrilateral as Project did (its silhouettes' from the walk's
    reach Project kept), so every texel that holds a least height names a source, and that
    source's own height is the texel's, to the bit."""
    renderer = renderers(scene_name)
    params = renderer.scene.params.replace(rt_scale=rt_scale, encoding="exact", **metrics.NOTHING_HIDDEN)
    buffers = renderer.render((320, 180), params, dump=True).buffers
    reached = buffers["height"] >= 0.0
    assert reached.sum() > 500
    np.testing.assert_array_equal(buffers["source"][..., 0] >= 0, reached)
    xs, ys, sources_x, sources_y = winners(buffers)
    np.testing.assert_array_equal(buffers["height"][ys, xs], buffers["source_height"][sources_y, sources_x])


@pytest.mark.parametrize("scene_name", ["default", "arcade"])
def test_every_corner_lies_within_reach_of_the_mirror_math_image(renderers, scene_name):
    frame = dumped(renderers, scene_name)
    buffers = frame.buffers
    images, _ = source_images(buffers, frame.params, frame.view.plane_y, frame.view.camera.forward[1])
    covering = buffers["quad_covers"]
    reach = footprint_reach(images)[covering]

    def apart(corners):
        return np.linalg.norm(corners[covering] - images[covering][:, None, :], axis=-1).max(axis=-1)

    inner, whole = apart(buffers["inner_quads"]), apart(buffers["quads"])
    assert covering.sum() > 100 and np.isfinite(whole).all()
    assert (inner <= reach + 1e-3).all()
    # A fold's margin is its triangle grown about the incentre (inside the triangle, so within
    # reach) at most FOLD_MARGIN_MOST_SCALE times: its corners stay within 1 + 2 x that reaches.
    most_scale = glsl_constant("sspr_mirror.glsl", "FOLD_MARGIN_MOST_SCALE")
    assert (whole <= (1.0 + 2.0 * most_scale) * reach + 1e-3).all()
    assert not buffers["quads"][~covering].any() and not buffers["source_height"][~covering].any()


def cross_to(corners, points):
    """(..., 4, p): for each quadrilateral of `corners` (..., 4, 2) and each point, the cross product
    of each edge with the point (positive: left of it, outside), and float32's rounding of it for
    corners some hundreds of texels from the origin."""
    edges = np.roll(corners, -1, axis=-2) - corners
    to_point = points[..., None, :, :] - corners[..., :, None, :]
    cross = edges[..., None, 0] * to_point[..., 1] - edges[..., None, 1] * to_point[..., 0]
    rounding = 1e-5 * np.linalg.norm(edges, axis=-1) * (np.abs(corners).max() + 1.0)
    return cross, rounding[..., None]


# Margins of every kind: arcade's thin columns over the sky (and others behind them in the mirror),
# dense's balls and tori, whose quadrilaterals the mirror's own silhouettes fold, and cracks everywhere.
@pytest.mark.parametrize("scene_name", ["arcade", "dense"])
@pytest.mark.parametrize("encoding", ENCODINGS)
def test_a_margin_wins_only_where_no_source_covers_the_texel_without_one(renderers, scene_name, encoding):
    """A margin's key is above every other key, so a texel some source covers by more than its
    margin (its inner quadrilateral) is never won by a margin, and where no margin won, the
    winner's inner quadrilateral holds the texel."""
    renderer = renderers(scene_name)
    params = renderer.scene.params.replace(encoding=encoding, **metrics.NOTHING_HIDDEN)
    buffers = renderer.render((640, 360), params, dump=True).buffers
    won_by_margin = buffers["margin"]
    ys, xs = np.nonzero(won_by_margin)
    kinds = {kind: int(np.count_nonzero(buffers["quad_margin"] == glsl_constant("sspr_mirror.glsl", kind)))
             for kind in ("MARGIN_CRACKS", "MARGIN_SILHOUETTE", "MARGIN_FOLD")}
    assert min(kinds.values()) > 20 and xs.size > 3, kinds
    # Every quadrilateral that covers has a margin of one kind, and none that does not.
    np.testing.assert_array_equal(buffers["quad_margin"] > 0, buffers["quad_covers"])
    centres = np.stack([xs + 0.5, ys + 0.5], axis=-1).astype(np.float64)
    inner = buffers["inner_quads"][buffers["quad_covers"]].astype(np.float64)
    for chunk in np.array_split(inner, max(1, len(inner) // 2000)):
        cross, rounding = cross_to(chunk, centres)
        assert not (cross < -rounding).all(axis=-2).any()

    ys, xs = np.nonzero((buffers["source"][..., 0] >= 0) & ~won_by_margin)
    source = buffers["source"][ys, xs]
    corners = buffers["inner_quads"][source[:, 1], source[:, 0]].astype(np.float64)
    cross, rounding = cross_to(corners, np.stack([xs + 0.5, ys + 0.5], axis=-1)[:, None, :])
    assert (cross <= rounding).all()
