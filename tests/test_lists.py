"""The lists Project and Resolve run over (glsl/indirect_list.glsl): Project runs over exactly the
sources whose sample stands off the plane, found in numpy from the dumped depth and matrices
(mirror_math.py), those at an edge once more, Shown over the tiles near what Project wrote, and
Resolve over exactly the texels that show a source."""

import dataclasses
import math

import numpy as np
import pytest
from mirror_math import rt_sources, source_images
from scipy import ndimage
from support import BOX_SCENE, WALL, render_dump

from sspr_gl.errors import UserError
from sspr_gl.frame import Renderer
from sspr_gl.params import ENCODINGS
from sspr_gl.passes import compute
from sspr_gl.passes.compute import GROUP_SIZE, LIST_GROUP_SIZE, LIST_ROW_GROUPS
from sspr_gl.passes.sspr.project import MAX_IMAGE_STEP, SELF_REFLECTION_FOOTPRINTS
from sspr_gl.passes.sspr.shown import HOLE_MARCH
from sspr_gl.passes.sspr.targets import EMPTY_HASH, Layout, _check_fits
from sspr_gl.passes.sspr.tiles import SHOWN_REACH
from sspr_gl.scene import load_scene

# A rug a millimetre thick before the box: geometry in the plane for the SSPR (its top is well under
# SELF_REFLECTION_FOOTPRINTS footprints high), which must not be listed.
RUG = """
    [[objects]]
    name = "rug"
    shape = "box"
    size = [3.0, 0.001, 1.0]
    position = [0.0, 0.0005, 1.2]
    color = [0.2, 0.6, 0.2]
"""


TILE = GROUP_SIZE  # texels a side: a tile is a work group


def assert_header_counts(header, length, row_groups=LIST_ROW_GROUPS, group_entries=LIST_GROUP_SIZE):
    groups = math.ceil(length / group_entries)
    assert header.tolist() == [min(groups, row_groups), math.ceil(groups / row_groups), 1, length]


def written_texels(buffers) -> np.ndarray:
    """The RT texels Project wrote a key into, from the dumped projection buffer."""
    return buffers["hash"] != EMPTY_HASH if "hash" in buffers else buffers["height"] >= 0


def tiles_near(written: np.ndarray, reach: int) -> np.ndarray:
    """The RT's tiles whose texels, widened by `reach`, overlap a tile holding a written texel:
    what the Tiles pass lists from Project's marks (one a tile)."""
    height, width = written.shape
    rows, columns = math.ceil(height / TILE), math.ceil(width / TILE)
    padded = np.zeros((rows * TILE, columns * TILE), bool)
    padded[:height, :width] = written
    marked = padded.reshape(rows, TILE, columns, TILE).any(axis=(1, 3))
    near = np.zeros_like(marked)
    for row in range(rows):
        for column in range(columns):
            first = (max(row * TILE - reach, 0) // TILE, max(column * TILE - reach, 0) // TILE)
            last = (min(row * TILE + TILE - 1 + reach, height - 1) // TILE,
                    min(column * TILE + TILE - 1 + reach, width - 1) // TILE)
            near[row, column] = marked[first[0]:last[0] + 1, first[1]:last[1] + 1].any()
    return near


def texels_of(tiles: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    return np.repeat(np.repeat(tiles, TILE, axis=0), TILE, axis=1)[:shape[0], :shape[1]]


@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize(("size", "rt_scale"), [((160, 120), 1), ((161, 97), 2), ((161, 97), 4)])
def test_project_runs_over_the_sources_off_the_plane(ctx, write_scene, size, rt_scale, encoding):
    path = write_scene(BOX_SCENE.format(extra=WALL + RUG))
    frame = render_dump(ctx, path, size, rt_scale=rt_scale, encoding=encoding)
    buffers = frame.buffers
    world = rt_sources(buffers)["world"]
    images, _ = source_images(buffers, frame.params, frame.view.plane_y, frame.view.camera.forward[1])
    rt_height = buffers["rt_size"][1]
    # The sources lower than SELF_REFLECTION_FOOTPRINTS pixel footprints at their distance are on the plane.
    eye = world - np.asarray(frame.view.camera.position)
    distance = eye @ np.asarray(frame.view.camera.forward)  # the view depth
    footprint = 2.0 / (buffers["proj"][1, 1] * rt_height) * distance
    height = world[..., 1] - frame.view.plane_y
    off_plane = height > SELF_REFLECTION_FOOTPRINTS * footprint
    near_screen = np.all((images >= -MAX_IMAGE_STEP) & (images <= buffers["rt_size"] + MAX_IMAGE_STEP), axis=-1)
    expected = off_plane & near_screen
    # Where float32 could decide either way: heights at the threshold, images at the range's edge.
    undecided = (np.abs(height - SELF_REFLECTION_FOOTPRINTS * footprint) < 1e-4 * distance) | np.any(
        np.abs(np.abs(images - buffers["rt_size"] / 2) - (buffers["rt_size"] / 2 + MAX_IMAGE_STEP)) < 1e-3, axis=-1)
    geometry = ~np.isnan(world[..., 1])
    assert expected.sum() > 50 and (geometry & ~off_plane).sum() > 50  # objects, and the rug under them
    decided = geometry & ~undecided
    listed = buffers["listed_source"]
    assert not (listed & ~geometry).any()
    np.testing.assert_array_equal(listed[decided], expected[decided])
    every, edges = buffers["sources_header"]
    assert_header_counts(every, int(listed.sum()))  # each source once
    # Project's first dispatch lists again the sources at an edge, among them every one beside the
    # background or the RT's border (a cell with a corner there is not one surface).
    edge = buffers["edge_source"]
    assert_header_counts(edges, int(edge.sum()))
    assert not (edge & ~listed).any()
    beside_nothing = ~ndimage.binary_erosion(geometry, np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool),
                                             border_value=0)
    assert (listed & beside_nothing).sum() > 10 and not (listed & beside_nothing & ~edge).any()
    assert (listed & ~edge).sum() > edge.sum()  # most sources are inside a surface


@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize(("size", "rt_scale"), [((160, 120), 1), ((161, 97), 2)])
def test_resolve_runs_over_the_texels_that_show_a_source(ctx, write_scene, size, rt_scale, encoding):
    """With the fades off every texel Resolve writes is fully present, so the texels it ran over
    are those with alpha; each reads its own winner, or a hole the winner of a texel its march
    reaches."""
    frame = render_dump(ctx, write_scene(BOX_SCENE.format(extra=WALL)), size, rt_scale=rt_scale, encoding=encoding)
    buffers = frame.buffers
    shown_source = buffers["shown_source"]
    ran = shown_source[..., 0] >= 0
    np.testing.assert_array_equal(ran, frame.reflection[..., 3] > 0)
    won = buffers["source"][..., 0] >= 0
    assert won.sum() > 50 and (ran & ~won).any()  # the holes Resolve fills are among them
    np.testing.assert_array_equal(shown_source[won], buffers["source"][won])
    near = ndimage.binary_dilation(won, np.ones((2 * HOLE_MARCH + 3,) * 2, bool))
    assert not (ran & ~near).any()
    winners = {tuple(source) for source in buffers["source"][won]}
    assert all(tuple(source) in winners for source in shown_source[ran & ~won])
    assert_header_counts(buffers["shown_header"], int(ran.sum()))


@pytest.mark.parametrize("encoding", ENCODINGS)
@pytest.mark.parametrize(("size", "rt_scale"), [((320, 240), 1), ((321, 197), 2)])
def test_shown_runs_over_the_tiles_near_what_project_wrote(ctx, write_scene, size, rt_scale, encoding):
    """Its tiles are those near a texel Project wrote into, found from the dumped projection, and
    they hold every texel that shows a source (a hole's too): no reflection is lost by the texels
    Shown does not run over."""
    frame = render_dump(ctx, write_scene(BOX_SCENE.format(extra=WALL)), size, rt_scale=rt_scale, encoding=encoding)
    buffers = frame.buffers
    expected = tiles_near(written_texels(buffers), SHOWN_REACH)
    assert expected.any() and not expected.all()
    np.testing.assert_array_equal(buffers["shown_tiles"], expected)
    assert_header_counts(buffers["shown_tiles_header"], int(expected.sum()), group_entries=1)
    shows = frame.reflection[..., 3] > 0
    assert shows.sum() > 50 and not (shows & ~texels_of(expected, shows.shape)).any()
    holes = shows & ~written_texels(buffers)
    assert holes.any()  # filled by the march, within the tiles


def test_nothing_is_listed_where_nothing_stands_above_the_plane(ctx, write_scene):
    frame = render_dump(ctx, write_scene(BOX_SCENE.format(extra="").replace("position = [0.0, 0.5, 0.0]",
                                                                        "position = [0.0, -0.5, 0.0]")), (64, 48))
    buffers = frame.buffers
    assert not buffers["listed_source"].any() and not buffers["edge_source"].any()
    assert (buffers["shown_source"] < 0).all()
    for part in buffers["sources_header"]:
        assert_header_counts(part, 0)
    assert_header_counts(buffers["shown_header"], 0)
    assert not buffers["shown_tiles"].any()
    assert_header_counts(buffers["shown_tiles_header"], 0, group_entries=1)
    assert not frame.reflection.any()


def test_each_frame_starts_its_lists_empty(ctx, write_scene):
    """A frame after one with many sources lists only its own: the lists are emptied every frame."""
    scene = load_scene(write_scene(BOX_SCENE.format(extra=WALL)))
    renderer = Renderer(ctx, scene)
    full = renderer.render((96, 64), scene.params, dump=True).buffers
    aside = dataclasses.replace(scene.camera, target=(2.0, 0.3, 0.0))  # the box near the screen's edge
    again = renderer.render((96, 64), scene.params, aside, dump=True).buffers
    fewer = int(again["listed_source"].sum())
    assert 0 < fewer < int(full["listed_source"].sum())
    assert_header_counts(again["sources_header"][0], fewer)
    assert_header_counts(again["shown_header"], int((again["shown_source"][..., 0] >= 0).sum()))


def test_a_long_list_is_dispatched_in_rows_of_groups(ctx, write_scene, monkeypatch):
    """GL promises 65535 groups along an axis: a list's groups come in rows of LIST_ROW_GROUPS.
    Rows of three groups (192 entries) give the same frame as one row, with the header counting
    the rows."""
    path = write_scene(BOX_SCENE.format(extra=WALL))
    one_row = render_dump(ctx, path, (160, 120))
    monkeypatch.setattr(compute, "LIST_ROW_GROUPS", 3)
    in_rows = render_dump(ctx, path, (160, 120))  # a new renderer compiles its shaders for rows of three
    every = in_rows.buffers["sources_header"][0]
    assert every[1] > 3  # several rows, the last one partly filled
    assert_header_counts(every, int(in_rows.buffers["listed_source"].sum()), row_groups=3)
    assert_header_counts(in_rows.buffers["shown_header"], int((in_rows.buffers["shown_source"][..., 0] >= 0).sum()),
                         row_groups=3)
    tiles = in_rows.buffers["shown_tiles_header"]  # a group a tile
    assert tiles[1] > 1
    assert_header_counts(tiles, int(in_rows.buffers["shown_tiles"].sum()), row_groups=3, group_entries=1)
    np.testing.assert_array_equal(in_rows.reflection, one_row.reflection)
    np.testing.assert_array_equal(in_rows.final, one_row.final)


def test_lists_larger_than_a_storage_block_are_refused_with_one_line():
    """Every RT texel may reflect, so the lists hold room for all: where that passes the GL's
    largest storage block, the size is refused before anything is made."""
    class Limits:
        info = {"GL_MAX_TEXTURE_SIZE": 16384, "GL_MAX_SHADER_STORAGE_BLOCK_SIZE": 1 << 20}
    _check_fits(Limits(), Layout((256, 256), "seed", "image"))  # 2 x 64 Ki sources of 4 bytes fit a MiB
    with pytest.raises(UserError, match=r"512x512 needs lists of up to 2097184 bytes .* allows 1048576"):
        _check_fits(Limits(), Layout((512, 512), "seed", "image"))
