"""The hard cases (sspr_gl/hardcases.py), each held to a bound against the planar reference or
the mirror geometry, in both encodings where they differ; and the properties that must hold for
any camera and parameters (hypothesis)."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from mirror_math import mirror, project, rt_sources

from sspr_gl.frame import Renderer
from sspr_gl.params import ENCODINGS, SPECS
from sspr_gl.scene import Camera
from sspr_gl.scene.loader import load_scene_text
from sspr_gl.tools import hardcases
from sspr_gl.tools.metrics import world_from_depth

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
# must fill, and where the exact encoding must be as good as on the upright baseline.
REFLECTING = [case.name for case in hardcases.CASES
              if not case.empty and case.name not in ("straight up", "rt_scale past the window", "RT 1x1",
                                                      "RT wider than 4096")]


@pytest.mark.parametrize("name", REFLECTING)
def test_exact_encoding_fills_what_is_available(results, name):
    assert results[name, "exact"]["coverage"] >= 0.98


@pytest.mark.parametrize("name", REFLECTING)
def test_exact_encoding_is_never_worse_than_the_seed(results, name):
    """The rmse may differ only in the rounding of the fade (the seed keeps it in 8 bits)."""
    assert results[name, "exact"]["rmse_available"] <= results[name, "seed"]["rmse_available"] + 0.002


@pytest.mark.parametrize("roll", ["roll 30", "roll 90", "roll 180"])
def test_exact_encoding_survives_camera_roll(results, roll):
    """Rolled, the exact encoding's error stays at the upright view's; the seed's row order picks
    the wall over the box once the roll is large (which is why the exact encoding exists)."""
    baseline = results["upright (baseline)", "exact"]["rmse_available"]
    assert results[roll, "exact"]["rmse_available"] <= 1.1 * baseline
    if roll != "roll 30":
        assert results[roll, "seed"]["rmse_available"] >= 1.5 * baseline


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_a_world_far_from_the_origin_reflects_as_one_at_it(results, encoding):
    near = results["upright (baseline)", encoding]
    far = results["world far from the origin", encoding]
    assert far["reflected_texels"] == near["reflected_texels"]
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
    })


# Points on the plane (the box's and the wall's bottom edges) are neither surely above nor below
# it: the GPU rebuilds their height in float32 (about 1e-6 here, for points a few units away),
# the truth in float64, and the two may land either side of 0 (seen: -1.3e-8 and +1.3e-8). The
# properties hold for every point farther from the plane than this.
PLANE_MARGIN = 1e-5


def stretched_targets(world, clip_from_world, plane_y, forward_y, params) -> np.ndarray:
    """Where each source's mirror image lands, in RT uv, with the LR stretch: float64 numpy."""
    clip = np.concatenate([mirror(world, plane_y), np.ones((len(world), 1))], axis=1) @ clip_from_world.T
    ndc = clip[:, :2] / clip[:, 3:]
    beyond = np.clip(np.abs(ndc[:, 0]) - params.lr_stretch_threshold, 0.0, 1.0)
    ndc[:, 0] *= 1.0 + (world[:, 1] - plane_y) * max(-forward_y, 0.0) * beyond * params.lr_stretch_intensity
    return ndc * 0.5 + 0.5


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
    size = np.array(frame.reflection_size)
    sources = rt_sources(buffers)
    forward_y = camera.forward[1]
    chosen = buffers["source"][written[:, 0], written[:, 1]]
    world = sources["world"][chosen[:, 1], chosen[:, 0]]
    assert np.isfinite(world).all() and (world[:, 1] > frame.view.plane_y - PLANE_MARGIN).all()
    target = stretched_targets(world, sources["clip_from_world"], frame.view.plane_y, forward_y, params) * size
    assert np.abs(target - (written[:, ::-1] + 0.5)).max() <= 2.0  # the footprint reaches one texel

    if params.encoding == "exact":
        # Every source whose footprint surely covers a written texel (its mirror image inside the
        # texel's reach by a margin float32 cannot undo) must be at least as high as the winner.
        heights = buffers["height"]
        candidates = np.argwhere(np.isfinite(sources["world"][..., 1]))
        cand_world = sources["world"][candidates[:, 0], candidates[:, 1]]
        above = cand_world[:, 1] > frame.view.plane_y + PLANE_MARGIN  # surely reflected
        cand_world = cand_world[above]
        _, w = project(sources["clip_from_world"], mirror(cand_world, frame.view.plane_y))
        in_front = w > 0
        cand_world = cand_world[in_front]
        cand_uv = stretched_targets(cand_world, sources["clip_from_world"], frame.view.plane_y, forward_y, params)
        cand_target = cand_uv * size - 0.5
        corner = np.floor(cand_target)
        margin = 1e-3
        safe = (np.all((cand_target - corner > margin) & (cand_target - corner < 1 - margin), axis=1)
                & np.all((cand_uv > margin) & (cand_uv < 1 - margin), axis=1))  # Project keeps on-screen images
        cand_height = cand_world[:, 1] - frame.view.plane_y
        for dx in (0, 1):
            for dy in (0, 1):
                texel = (corner + [dx, dy]).astype(int)
                inside = safe & np.all((texel >= 0) & (texel < size), axis=1)
                winner = heights[texel[inside, 1], texel[inside, 0]]
                assert (winner >= 0).all(), "a texel a source surely reaches is written"
                assert (winner <= cand_height[inside] * (1 + 1e-5) + 1e-6).all()
