"""The hard cases (sspr_gl/hardcases.py), each held to a bound against the planar reference or
the mirror geometry, in both encodings where they differ; and the properties that must hold for
any camera and parameters (hypothesis)."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from mirror_math import footprint_reach, image_steps, rt_sources, source_images

from sspr_gl.frame import Renderer
from sspr_gl.params import COLOR_READS, ENCODINGS, SPECS
from sspr_gl.passes.sspr.shown import HOLE_MARCH
from sspr_gl.scene import Camera
from sspr_gl.scene.loader import load_scene_text
from sspr_gl.tools import hardcases
from sspr_gl.tools.metrics import NOTHING_HIDDEN, world_from_depth

CASES = {case.name: case for case in hardcases.CASES}


@pytest.fixture(scope="module")
def results(ctx):
    """Every case in both encodings, rendered once for this module."""
    table = {}
    for case in hardcases.CASES:
        renderer = hardcases.renderer_for(ctx, case)
        for encoding in ENCODINGS:
            table[case.name, encoding] = hardcases.run_case(renderer, case, encoding)
    return table


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("encoding", ENCODINGS)
def test_no_case_gives_nan_or_garbage(results, name, encoding):
    result = results[name, encoding]
    if "refused" in result:
        assert encoding == "seed" and name == "RT wider than 4096"
        return
    assert result["finite"]
    if CASES[name].empty:
        assert result["reflected_texels"] == 0 and result["reference_texels"] == 0
    assert result["rt_size"] == [-(-s // CASES[name].params.get("rt_scale", SPECS["rt_scale"].default))
                                 for s in CASES[name].size]


def test_the_seed_hash_refuses_a_target_it_cannot_address_and_exact_renders_it(results):
    assert "use encoding=exact" in results["RT wider than 4096", "seed"]["refused"]
    exact = results["RT wider than 4096", "exact"]
    assert exact["rt_size"] == [8200, 24] and exact["finite"] and exact["reflected_texels"] > 0


# The cases with floor in view that a screen-space method can get right: what either encoding
# must fill, and where the exact encoding must be as good as on the upright baseline. (The planar
# reference keeps faces lying in its clip plane, so in the ground case its ground shows in itself:
# that case has a test of its own below. The strongest LR stretch moves images off what they
# cover on purpose: the holes it opens are its own, shown in its row of the table.)
REFLECTING = [case.name for case in hardcases.CASES
              if not case.empty and case.name not in ("straight up", "rt_scale past the window", "RT 1x1",
                                                      "RT wider than 4096", "ground mesh in the plane, grazing",
                                                      "LR stretch strongest")]


@pytest.mark.parametrize("name", REFLECTING)
def test_exact_encoding_fills_what_is_available(results, name):
    assert results[name, "exact"]["coverage"] >= 0.98


@pytest.mark.parametrize("name", REFLECTING)
def test_exact_encoding_is_never_worse_than_the_seed(results, name):
    """The rmse may differ only in the rounding of the fade (the seed keeps it in 8 bits)."""
    assert results[name, "exact"]["rmse_available"] <= results[name, "seed"]["rmse_available"] + 0.002


@pytest.mark.parametrize("roll", ["roll 30", "roll 90", "roll 180"])
def test_exact_encoding_survives_camera_roll(results, roll):
    """Rolled, the exact encoding stays as close to the ceiling as on the upright view (a rolled
    view shows other content, so its error is not the upright one's); the seed's row order picks
    the wall over the box once the roll is large (which is why the exact encoding exists)."""
    upright = max(results["upright (baseline)", "exact"]["gap_db"], 0.0)
    assert results[roll, "exact"]["gap_db"] <= upright + 1.0
    if roll != "roll 30":
        assert results[roll, "seed"]["gap_db"] >= upright + 10.0


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_a_slanted_silhouette_is_placed_between_its_samples(ctx, results, encoding):
    """Columns leaning before a wall: following their sides' staircases puts the edge where the
    ceiling has it, to within a dB; putting it half way between samples everywhere leaves streaks
    of the wall shown as column (and the reverse) that cost more at the edges."""
    case = CASES["slanted columns before a wall"]
    followed = results[case.name, encoding]
    assert followed["gap_db"] <= 1.0
    renderer = hardcases.renderer_for(ctx, case)
    half_way = hardcases.run_case(renderer, replace(case, params={**case.params, "silhouette_search": 0}), encoding)
    assert followed["classes"]["edges"]["rmse"] <= 0.9 * half_way["classes"]["edges"]["rmse"]
    assert followed["gap_db"] <= half_way["gap_db"] - 0.5


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_a_folded_texel_keeps_the_part_that_faces_the_mirror(results, encoding):
    """Balls seen from above: where the mirror's own silhouette of a ball runs through a source
    texel, the part of its quadrilateral that faces the mirror, with its margin, still covers what
    the main view saw up to that silhouette. (Culling such a quadrilateral whole left those texels
    empty: 5.9 dB under the ceiling, against 2.6 with the facing part kept and 1.4 over it with
    the margin, on llvmpipe.)"""
    assert results["balls: the mirror's own silhouettes", encoding]["gap_db"] <= 0.0


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_an_edge_on_side_covers_no_more_than_its_sample_says(results, encoding):
    """A box's side seen edge-on, one sample wide beside its front: reaching half a step to the
    other side, its mirrored quadrilateral covered a column of what lies beside it in the mirror
    (4.9 dB under the ceiling on llvmpipe); at SLIVER_REACH, 1.9."""
    assert results["a box's side seen edge-on", encoding]["gap_db"] <= 3.0


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_a_strip_between_columns_takes_its_edge_from_the_walk(results, encoding):
    """A far column one sample wide between a farther column and a nearer one: its side toward the
    farther one reached only a sliver's width, so its mirrored edge fell short of texels the main
    view saw (5.0 dB under the ceiling on llvmpipe); placed by the silhouette walk's steps, 3.1; with
    the columns' straight edges over the sky as margins, which the column seen behind them in the
    mirror takes, 2.2."""
    assert results["a column's strip between a farther and a nearer one", encoding]["gap_db"] <= 2.7


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_a_world_far_from_the_origin_reflects_as_one_at_it(results, encoding):
    """At y = 10^5 float32 keeps vertex positions to 2^-7 units, so the scene itself is not the same
    to the last bit there: the planar reference's own texels change by a few. The SSPR may change
    by no more than that, relative, and a texel."""
    near = results["upright (baseline)", encoding]
    far = results["world far from the origin", encoding]
    reference_change = abs(far["reference_texels"] - near["reference_texels"]) / near["reference_texels"]
    assert reference_change < 1e-3, "the two scenes must be the same scene for the test to mean anything"
    allowed = 2 * reference_change * near["reflected_texels"] + 1
    assert abs(far["reflected_texels"] - near["reflected_texels"]) <= allowed
    assert abs(far["rmse_available"] - near["rmse_available"]) <= 0.002


def test_far_geometry_is_placed_to_a_fraction_of_a_unit(ctx):
    """The tower's front face is the plane z = -9750, 10^4 units away with the near plane at 0.01:
    rebuilt from the depth buffer, its points must lie on it (24-bit depth misses by hundreds)."""
    case = CASES["far geometry, near 0.01"]
    renderer = hardcases.renderer_for(ctx, case)
    frame = renderer.render((160, 90), dump=True)
    world = world_from_depth(frame.buffers["depth"], frame.view.clip_from_world)
    on_face = (frame.buffers["depth"] > 0) & (np.abs(world[..., 2] + 9750.0) < 50.0)
    assert on_face.sum() >= 100
    assert np.abs(world[on_face][:, 2] + 9750.0).max() < 0.05


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_what_crosses_the_plane_reflects_only_its_part_above(ctx, encoding):
    case = CASES["objects crossing the plane"]
    renderer = hardcases.renderer_for(ctx, case)
    frame = renderer.render(case.size, case.params_for(renderer.scene.params, encoding), dump=True)
    sources = rt_sources(frame.buffers)
    chosen = frame.buffers["source"][frame.buffers["source"][..., 0] >= 0]
    assert len(chosen) > 100
    assert (sources["world"][chosen[:, 1], chosen[:, 0], 1] > frame.view.plane_y).all()


# Grazing views of ground lying in the plane: wide and thin at RT scale 2, low at RT scale 4, and
# the view where a slab's far corner came out 4e-6 of its distance above the plane.
GRAZING_VIEWS = [
    ((4500, 200), 2, Camera(position=(0.0, 0.05, 14.0), target=(0.0, 0.04, 0.0), fov_y=40.0, near=0.05, far=600.0)),
    ((4500, 200), 2, Camera(position=(3.0, 1.5, 14.0), target=(0.0, 0.5, 0.0), fov_y=60.0, near=0.05, far=600.0)),
    ((1920, 300), 4, Camera(position=(5.0, 0.25, 13.0), target=(-3.0, 0.2, -20.0), near=0.05, far=600.0)),
    ((1280, 360), 4, Camera(position=(13.0, 0.8, 2.0), target=(-20.0, 0.4, -3.0), near=0.05, far=600.0)),
    ((640, 360), 1, Camera(position=(-11.709, 1.445, -7.675), target=(0.0, 0.888, 0.0), fov_y=79.2, near=0.05,
                           far=600.0)),
]


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_ground_lying_in_the_plane_never_reflects_itself(ctx, encoding):
    renderer = Renderer(ctx, load_scene_text(hardcases.GROUND_IN_THE_PLANE, "ground in the plane"))
    for size, rt_scale, camera in GRAZING_VIEWS:
        params = renderer.scene.params.replace(rt_scale=rt_scale, encoding=encoding, **NOTHING_HIDDEN)
        frame = renderer.render(size, params, camera, dump=True)
        chosen = frame.buffers["source"][frame.buffers["source"][..., 0] >= 0]
        assert len(chosen) > 100  # the boxes are reflected
        heights = rt_sources(frame.buffers)["world"][chosen[:, 1], chosen[:, 0], 1] - frame.view.plane_y
        assert heights.min() > hardcases.GROUND_CLEARANCE / 2, f"the ground reflects itself at {size}, rt {rt_scale}"


# Properties over random views and parameters, on the box-and-wall scene.
@pytest.fixture(scope="module")
def box_and_wall(ctx):
    return Renderer(ctx, load_scene_text(hardcases.box_and_wall(), "box and wall"))


def camera_around(distance, height, azimuth, pitch_target, roll) -> Camera:
    position = (distance * math.sin(azimuth), height, distance * math.cos(azimuth))
    return hardcases.rolled(roll, position=position, target=(0.0, pitch_target, 0.0))


def cameras():
    return st.builds(camera_around, st.floats(2.0, 8.0), st.floats(0.05, 6.0), st.floats(-math.pi, math.pi),
                     st.floats(-0.5, 2.0), st.floats(-180.0, 180.0))


def parameters():
    return st.fixed_dictionaries({
        "encoding": st.sampled_from(ENCODINGS),
        "rt_scale": st.sampled_from(SPECS["rt_scale"].choices),
        "fade_vertical": st.floats(0.0, 1.0), "fade_horizontal": st.floats(0.0, 1.0),
        "lr_stretch_threshold": st.floats(0.0, 1.0), "lr_stretch_intensity": st.floats(0.0, 8.0),
        "color_read": st.sampled_from(COLOR_READS), "silhouette_search": st.integers(0, 64),
    })


# Points on the plane (the box's and the wall's bottom edges) are neither surely above nor below
# it: the GPU rebuilds their height in float32 (about 1e-6 here, for points a few units away),
# the truth in float64, and the two may land either side of 0 (seen: -1.3e-8 and +1.3e-8). The
# properties hold for every point farther from the plane than this.
PLANE_MARGIN = 1e-5


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(camera=cameras(), changes=parameters())
# Views where sources lie on the plane itself (the PLANE_MARGIN cases hypothesis once found).
@example(camera=camera_around(2.5, 1.0, 2.25, 0.0, 2.0),
         changes={"encoding": "seed", "rt_scale": 1, "fade_vertical": 0.0, "fade_horizontal": 0.0,
                  "lr_stretch_threshold": 0.0, "lr_stretch_intensity": 0.0})
@example(camera=camera_around(2.5, 1.0, 2.25, 0.0, 0.0),
         changes={"encoding": "exact", "rt_scale": 2, "fade_vertical": 0.0, "fade_horizontal": 0.0,
                  "lr_stretch_threshold": 0.0, "lr_stretch_intensity": 0.0})
def test_any_view_mirrors_back_and_the_exact_pick_is_the_lowest(box_and_wall, camera, changes):
    params = box_and_wall.scene.params.replace(**changes)
    frame = box_and_wall.render((96, 64), params, camera, dump=True)
    assert np.isfinite(frame.final).all() and np.isfinite(frame.reflection).all()
    buffers = frame.buffers
    written = np.argwhere(buffers["source"][..., 0] >= 0)  # (row, column)
    if not len(written):
        return
    plane_y = frame.view.plane_y
    images, world = source_images(buffers, params, plane_y, camera.forward[1])
    chosen = buffers["source"][written[:, 0], written[:, 1]]
    assert np.isfinite(world[chosen[:, 1], chosen[:, 0]]).all()
    assert (world[chosen[:, 1], chosen[:, 0], 1] > plane_y - PLANE_MARGIN).all()
    # Each written texel lies within its source's reach (see test_sspr_geometry).
    _, shortest = image_steps(images)
    reach = footprint_reach(images)
    distance = np.linalg.norm(images[chosen[:, 1], chosen[:, 0]] - (written[:, ::-1] + 0.5), axis=-1)
    assert (distance <= reach[chosen[:, 1], chosen[:, 0]] + HOLE_MARCH + 1e-3).all()

    if params.encoding == "exact":
        # A source facing the mirror whose image lands within a tenth of a texel of a texel's
        # centre, on a surface its neighbours on every side continue, mapped nearly affinely, with
        # a quadrilateral at least half a texel wide (so that it surely holds that centre), surely
        # covers the texel: the winner there is no higher than it.
        heights = buffers["height"]
        size = np.array(frame.reflection_size)
        height = world[..., 1] - plane_y
        # Facing the mirror (positive width below): the mirror reverses orientation, so the image
        # steps along source x and y turn clockwise (a surface turned away is behind what it shows).
        padded = np.pad(images, ((1, 1), (1, 1), (0, 0)), constant_values=np.nan)
        step_x = (padded[1:-1, 2:] - padded[1:-1, :-2]) / 2
        step_y = (padded[2:, 1:-1] - padded[:-2, 1:-1]) / 2
        with np.errstate(invalid="ignore"):
            cross = step_x[..., 0] * step_y[..., 1] - step_x[..., 1] * step_y[..., 0]
            # How wide the quadrilateral is across its longer side: a thin sliver (a surface the
            # mirror sees edge-on) holds little around its source's image.
            width = -cross / np.fmax(np.linalg.norm(step_x, axis=-1), np.linalg.norm(step_y, axis=-1))
            # Where the mapping is nearly affine over the 3x3, the quadrilateral is nearly the
            # parallelogram of the steps, centred on the source's image; where it bends (the LR
            # stretch near the screen's sides, strong curvature) its corners need not surround it.
            bend = np.fmax(np.linalg.norm(padded[1:-1, 2:] + padded[1:-1, :-2] - 2 * images, axis=-1),
                           np.linalg.norm(padded[2:, 1:-1] + padded[:-2, 1:-1] - 2 * images, axis=-1))
            twist = np.linalg.norm(padded[2:, 2:] - padded[2:, :-2] - padded[:-2, 2:] + padded[:-2, :-2], axis=-1) / 4
            offset = images - np.floor(images) - 0.5
            sure = (np.isfinite(images).all(axis=-1) & (np.abs(offset).max(axis=-1) < 0.1) & (width >= 0.5)
                    & (np.fmax(bend, twist) < 0.05) & (np.nan_to_num(shortest, nan=0.0).min(axis=-1) >= 0.5)
                    & (height > PLANE_MARGIN))
        candidates = np.argwhere(sure)
        texel = np.floor(images[sure]).astype(int)
        inside = np.all((texel >= 0) & (texel < size), axis=1)
        winner = heights[texel[inside, 1], texel[inside, 0]]
        assert (winner >= 0).all(), "a texel a source surely covers is written"
        assert (winner <= height[candidates[inside, 0], candidates[inside, 1]] * (1 + 1e-5) + 1e-6).all()
