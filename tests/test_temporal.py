"""The SSPR's temporal history: a single frame is untouched by it, a still camera converges, a cut,
a resize and a parameter change drop it, a moved object's ghost goes within a few frames, the
flicker metric reads what it claims, and no valid parameters give NaN."""

import math
import textwrap

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mirror_math import mirror, project, rt_sources
from support import BOX_SCENE, glsl_constant, record_gpu_objects

from sspr_gl.frame import Renderer
from sspr_gl.gl.memory import held_memory
from sspr_gl.params import COLOR_READS, SPECS
from sspr_gl.passes import sspr
from sspr_gl.passes.compute import ShaderVariants
from sspr_gl.passes.sspr import temporal
from sspr_gl.passes.sspr.resolve import CENTRES, ResolvePass, Sampling
from sspr_gl.passes.sspr.targets import MOTION_OFF_SCREEN
from sspr_gl.passes.sspr.temporal import CUT_DEGREES, History, sample_offset
from sspr_gl.scene.loader import load_scene_text
from sspr_gl.tools import metrics, motion

SIZE = (160, 90)


@pytest.fixture
def renderer(ctx):
    """A renderer of its own per test: the history lives in its SSPR method."""
    return Renderer(ctx, load_scene_text(textwrap.dedent(BOX_SCENE.format(extra="")), "box"))


def with_history(renderer, weight=0.9, **changes):
    return renderer.scene.params.replace(temporal_history=weight, **changes)


@pytest.mark.parametrize("rt_scale", [1, 4])
def test_a_single_frame_is_the_frame_without_history(renderer, rt_scale):
    without = renderer.render(SIZE, renderer.scene.params.replace(rt_scale=rt_scale))
    renderer.method("sspr").release_targets()
    first = renderer.render(SIZE, with_history(renderer, rt_scale=rt_scale, temporal_jitter="on"))
    np.testing.assert_array_equal(first.final, without.final)
    np.testing.assert_array_equal(first.reflection, without.reflection)


@pytest.mark.parametrize("rt_scale", [1, 4])
def test_a_still_camera_converges_to_its_own_frame(renderer, rt_scale):
    params = with_history(renderer, rt_scale=rt_scale)
    frames = [renderer.render(SIZE, params).reflection for _ in range(8)]
    changes = [np.abs(b - a).max() for a, b in zip(frames, frames[1:], strict=False)]
    assert changes[-1] == 0.0  # it stopped changing ...
    np.testing.assert_allclose(frames[-1], frames[0], atol=1e-3)  # ... at the frame itself (half floats)


def test_a_cut_a_resize_and_a_parameter_change_drop_the_history(renderer):
    params = with_history(renderer)
    camera = renderer.scene.camera
    for _ in range(3):
        renderer.render(SIZE, params)
    sspr = renderer.method("sspr")
    assert sspr.history.frames == 3
    turned = motion.pan(camera, 2)[1]
    far_turn = motion.orbit(camera, 2, degrees=CUT_DEGREES * 2)[1]  # turns the view past a cut
    for change in (lambda: renderer.render(SIZE, params, far_turn),
                   lambda: renderer.render((SIZE[0] + 8, SIZE[1]), params),
                   lambda: renderer.render(SIZE, params.replace(fade_vertical=0.2)),
                   lambda: renderer.render(SIZE, params.replace(rt_scale=2))):
        renderer.render(SIZE, params)
        renderer.render(SIZE, params, turned)  # a pan is no cut
        assert sspr.history.frames >= 2
        change()
        assert sspr.history.frames == 1  # the frame after a drop is the history's first
    # The floor's own parameters and the weight change nothing the history holds.
    renderer.render(SIZE, params)
    renderer.render(SIZE, params.replace(noise_intensity=0.02, sspr_intensity=0.5, temporal_history=0.5))
    assert sspr.history.frames == 2


HISTORY_TARGETS = {"targets.history", "targets.blended", "targets.history_samples", "targets.blended_samples",
                   "targets.motion"}


@pytest.mark.parametrize("upsampling, history_size", [("off", (40, 23)), ("on", SIZE)])
def test_the_history_holds_memory_only_while_it_is_on_at_its_own_size(renderer, upsampling, history_size):
    renderer.render(SIZE, renderer.scene.params)
    names = {row["name"] for row in held_memory(renderer.method("sspr"))}
    assert names == {"targets.projection", "targets.reflection", "targets.sources", "targets.shown",
                     "targets.written_tiles", "targets.shown_tiles"}
    renderer.render(SIZE, with_history(renderer, rt_scale=4, temporal_upsampling=upsampling))
    rows = {row["name"]: row for row in held_memory(renderer.method("sspr"))}
    assert set(rows) >= HISTORY_TARGETS
    pixels = history_size[0] * history_size[1]
    assert rows["targets.history"]["bytes"] == pixels * 8  # half-float RGBA
    assert rows["targets.history_samples"]["bytes"] == pixels * 2  # one half float
    assert rows["targets.motion"]["bytes"] == 40 * 23 * 8  # at the RT's size: two floats
    # A screen-size history lists its own tiles of 8x8 pixels; one at the RT's size runs over Shown's.
    tiles = math.ceil(history_size[0] / 8) * math.ceil(history_size[1] / 8)
    assert rows.get("targets.screen_tiles", {}).get("bytes") == (16 + tiles * 4 if upsampling == "on" else None)
    renderer.render(SIZE, renderer.scene.params)
    assert {row["name"] for row in held_memory(renderer.method("sspr"))} == names


@pytest.mark.parametrize("color_read", COLOR_READS)
def test_resolve_writes_where_each_texels_point_was_in_the_last_frame(renderer, color_read):
    """The temporal pass reprojects by Resolve's motion: for a texel that holds its own winner it is
    the mirror math's, in numpy (tests/mirror_math.py), on the winner's point: its mirror image's
    place on the last frame's screen less its place on this one's. Where nothing shows, a motion
    off every uv. Both reads compile it."""
    params = with_history(renderer, rt_scale=1, color_read=color_read, **metrics.NOTHING_HIDDEN)
    first_camera, camera = motion.orbit(renderer.scene.camera, 2, degrees=5.0)  # under a cut
    first = renderer.render(SIZE, params, first_camera, dump=True)
    frame = renderer.render(SIZE, params, camera, dump=True)
    width, height = SIZE
    moved = np.frombuffer(renderer.method("sspr").targets.motion.read(), np.float32).reshape(height, width, 2)
    source = frame.buffers["source"]
    own = source[..., 0] >= 0
    sources = rt_sources(frame.buffers)
    images = mirror(sources["world"][source[own][:, 1], source[own][:, 0]], float(frame.buffers["plane_y"]))
    now, now_w = project(sources["clip_from_world"], images)
    before, before_w = project(rt_sources(first.buffers)["clip_from_world"], images)
    assert (now_w > 0).all() and (before_w > 0).all()
    expected = before - now
    assert own.sum() > 300 and np.abs(expected).max() * width > 1, "the camera must move what it reflects a pixel"
    np.testing.assert_allclose(moved[own], expected, atol=1e-5)
    nothing = frame.buffers["reflection"][..., 3] == 0
    assert nothing.sum() > 500
    assert (nothing & (first.buffers["reflection"][..., 3] > 0)).any()  # Clear, not a fresh texture, empties them
    assert (moved[nothing] == MOTION_OFF_SCREEN).all()


def test_clear_fills_the_motion_with_the_shaders_off_screen_value():
    assert glsl_constant("sspr_motion.glsl", "MOTION_OFF_SCREEN") == MOTION_OFF_SCREEN


def test_an_upsampling_history_of_a_still_camera_converges_to_the_frame_upsampled(renderer):
    """At the screen's size the blend of a still camera's frames is its one frame read bilinearly
    at each pixel: what the floor reads of the RT itself (without the floor's distortion, which
    reads between the pixels)."""
    params = with_history(renderer, rt_scale=4, temporal_upsampling="on", noise_intensity=0.0)
    finals = [renderer.render(SIZE, params).final for _ in range(8)]
    changes = [np.abs(b - a).max() for a, b in zip(finals, finals[1:], strict=False)]
    assert changes[-1] == 0.0
    # Half floats, then 8 bits: a value on a rounding edge may land one level of the final away.
    np.testing.assert_allclose(finals[-1], finals[0], atol=1.001 / 255)


def test_upsampling_flickers_less_than_a_history_at_the_rt_size(renderers):
    """Along a dolly of the shipped default scene at RT scale 4, a history at the screen's size
    keeps what a history at the RT's size blurs away each frame: a tenth less flicker, and no more
    error. It needs both the outline's history kept where the texel nearest a pixel between the
    samples shows nothing, and this frame doubted only as much as a sample lies near (without
    them, 7 % less). (On a scene whose reflection barely flickers, the box of the other tests,
    the two are within 2 %.)"""
    renderer = renderers("default")
    size, frames = (320, 180), 10
    truth = motion.PathTruth.of(renderer, size, renderer.scene.params.replace(method="planar"), "dolly", frames)
    at = {upsampling: motion.measure(renderer, size, with_history(renderer, 0.8, rt_scale=4,
                                                                  temporal_upsampling=upsampling),
                                     "dolly", frames, truth=truth) for upsampling in ("off", "on")}
    assert at["on"]["flicker"] < 0.90 * at["off"]["flicker"]
    assert at["on"]["rmse_floor"] <= at["off"]["rmse_floor"]


def test_against_an_antialiased_reference_a_history_at_rt_scale_1_flickers_less(renderers):
    """The aliased reference's edges snap from pixel to pixel as the camera moves, as the SSPR's do
    at RT scale 1, so a history that smooths them is counted as flicker against it. Against the
    reference supersampled 2x2 (motion.PathTruth's antialiased), the edges a history smooths are
    what the truth shows: along a dolly of the shipped hall (long column edges) it flickers less
    than no history (15 % less on llvmpipe). The reference itself, steady against its own frames,
    is not against the antialiased ones: that is the aliasing."""
    renderer = renderers("hall")
    size, frames = (320, 180), 10
    truth = motion.PathTruth.of(renderer, size, renderer.scene.params.replace(method="planar"), "dolly", frames,
                                antialiased=True)
    without, with_it = (motion.measure(renderer, size, renderer.scene.params.replace(rt_scale=1, temporal_history=w),
                                       "dolly", frames, truth=truth) for w in (0.0, 0.8))
    assert with_it["flicker_antialiased"] < 0.95 * without["flicker_antialiased"]
    assert with_it["rmse_floor_antialiased"] <= without["rmse_floor_antialiased"]
    reference = motion.measure(renderer, size, renderer.scene.params.replace(method="planar"), "dolly", frames,
                               truth=truth)
    assert reference["flicker"] == 0.0 and reference["flicker_antialiased"] > 0.0


def moved_box(renderer, ctx) -> Renderer:
    """Move the test scene's box in `renderer`'s scene; a renderer of the moved scene of its own,
    with no history."""
    moved = renderer.scene.with_object_moved("box", (0.6, 0.0, 0.0))
    renderer.use_scene(moved)
    without = Renderer(ctx, renderer.scene)  # moved the same way, so stored from the same origin
    without.use_scene(moved)
    return without


def test_a_moved_object_leaves_no_ghost_after_a_few_frames(renderer, ctx):
    params = with_history(renderer, 0.9)
    for _ in range(6):
        before = renderer.render(SIZE, params).reflection
    fresh = moved_box(renderer, ctx).render(SIZE, params.replace(temporal_history=0.0)).reflection
    assert (np.abs(before - fresh).max(axis=-1) > 0.1).mean() > 0.01  # the move shows
    errors = [np.abs(renderer.render(SIZE, params).reflection - fresh).max(axis=-1) for _ in range(4)]
    assert (errors[-1] > 0.1).mean() < 0.001  # within four frames the old place is gone


def test_an_upsampling_history_drops_a_moved_objects_ghost_by_the_second_frame(renderer, ctx):
    """Far from this frame's samples the history is doubted less (an interpolated frame differs
    from the detail gathered between its samples), but not so little that a moved object lingers:
    by the second frame after the move, where it was and where it is show what a history that
    never saw it elsewhere converges to, the frame itself upsampled."""
    params = with_history(renderer, 0.9, rt_scale=4, temporal_upsampling="on", noise_intensity=0.0)
    for _ in range(8):
        before = renderer.render(SIZE, params).final
    fresh = moved_box(renderer, ctx).render(SIZE, params.replace(temporal_history=0.0)).final.astype(float)
    changed = np.abs(before - fresh).max(axis=-1) > 0.1  # the object's old place and its new one
    assert changed.mean() > 0.05  # the move shows
    renderer.render(SIZE, params)
    after = renderer.render(SIZE, params).final
    assert (np.abs(after - fresh).max(axis=-1)[changed] > 0.1).mean() < 0.01


@pytest.mark.parametrize("rt_scale", [1, 4])
def test_a_history_on_its_samples_blends_as_the_general_pass_does(ctx, rt_scale, monkeypatch):
    """With every pixel on its texel's sample (a history at the RT's size, its grid unmoved) the
    pass compiles to read each texel once and directly (ON_SAMPLES): frames the same, bit for
    bit, as the general pass's (with its uniforms) along a dolly."""
    compiled = []
    general = ShaderVariants.__call__

    def frames():
        renderer = Renderer(ctx, load_scene_text(textwrap.dedent(BOX_SCENE.format(extra="")), "box"))
        params = with_history(renderer, 0.8, rt_scale=rt_scale)
        return [renderer.render(SIZE, params, camera).final for camera in motion.dolly(renderer.scene.camera, 4)]

    def recorded(self, defines):
        compiled.append(defines.get("ON_SAMPLES"))
        return general(self, defines)
    monkeypatch.setattr(ShaderVariants, "__call__", recorded)
    on_samples = frames()
    assert 1 in compiled
    compiled.clear()
    monkeypatch.setattr(temporal, "every_pixel_on_its_sample", lambda targets, shift: False)
    everywhere = frames()
    assert 1 not in compiled
    assert all(np.array_equal(a, b) for a, b in zip(on_samples, everywhere, strict=True))


@pytest.mark.parametrize("changes", [{"rt_scale": 2, "temporal_jitter": "on"},
                                     {"rt_scale": 4, "temporal_upsampling": "on", "temporal_jitter": "on"}])
def test_the_temporal_pass_runs_near_the_reflection_and_blends_as_over_every_tile(ctx, changes, monkeypatch):
    """Far from every texel that shows something the blend is 0, so the pass runs over the
    history's tiles near what Project wrote: along a pan its frames are, bit for bit, those of a
    pass over every tile (a reach that takes them all). A pan, as it moves the reflection far
    enough in a frame for the blend beside it to hold some of the last frame's (with no reach past
    the texels under a tile, it fails)."""
    def frames():
        renderer = Renderer(ctx, load_scene_text(textwrap.dedent(BOX_SCENE.format(extra="")), "box"))
        params = with_history(renderer, 0.8, **changes)
        return [renderer.render((320, 180), params, camera, dump=True)
                for camera in motion.pan(renderer.scene.camera, 4)]
    near = frames()
    monkeypatch.setattr(sspr, "TEMPORAL_REACH", 10 ** 6)  # a screen-size history's own tiles
    monkeypatch.setattr(sspr, "SHARED_REACH", 10 ** 6)  # the RT's, for a history at its size
    everywhere = frames()
    assert everywhere[-1].buffers["history_tiles"].all()
    tiles = near[-1].buffers["history_tiles"]
    assert tiles.any() and not tiles.all()
    for ran_near, ran_everywhere in zip(near, everywhere, strict=True):
        np.testing.assert_array_equal(ran_near.reflection, ran_everywhere.reflection)
        np.testing.assert_array_equal(ran_near.final, ran_everywhere.final)


def test_jitter_walks_every_texel_of_the_block_and_starts_at_the_centre():
    assert sample_offset(5, 1) == (0, 0)
    for rt_scale in (2, 4, 8):
        offsets = [sample_offset(frame, rt_scale) for frame in range(rt_scale ** 2)]
        assert offsets[0] == (0, 0)
        half = rt_scale // 2
        assert sorted(offsets) == [(x, y) for x in range(-half, rt_scale - half) for y in range(-half, rt_scale - half)]


def test_a_jittered_history_reads_one_texel_a_frame_the_centre_among_them(renderer, monkeypatch):
    seen = []
    resolve = ResolvePass.run

    def recording(self, frame, targets, params, view, mirror, sampling=CENTRES, *rest):
        seen.append(sampling)
        resolve(self, frame, targets, params, view, mirror, sampling, *rest)
    monkeypatch.setattr(ResolvePass, "run", recording)
    for _ in range(5):
        renderer.render(SIZE, with_history(renderer, rt_scale=2, temporal_jitter="on"))
    assert seen[0] == CENTRES  # the first frame is a frame without a history
    assert all(sampling.jittered for sampling in seen[1:])  # the block's centre read alone too, not averaged
    assert sorted(sampling.offset for sampling in seen[1:]) == [(-1, -1), (-1, 0), (0, -1), (0, 0)]


@pytest.mark.parametrize("offset", [(1, 0), (-1, -1)])
def test_a_jittered_frame_shows_the_mirror_at_its_moved_texel_centres(renderers, monkeypatch, offset):
    """A jittered frame moves the RT's texel grid with its samples: each texel then matches the
    planar reference at its centre moved by the offset better than at the unmoved centre (on the
    shipped default scene, whose shading varies across the reflection both ways)."""
    renderer = renderers("default")
    size, rt_scale = (480, 272), 2
    params = renderer.scene.params.replace(noise_intensity=0.0, fade_vertical=0.0, fade_horizontal=0.0)
    truth = renderer.render(size, params.replace(method="planar")).reflection
    monkeypatch.setattr(History, "start_frame", lambda self, view, params: Sampling(offset, jittered=True))
    reflection = renderer.render(size, params.replace(rt_scale=rt_scale)).reflection

    def error_at(shift):
        # Texel centres lie on pixel corners at an even scale: the truth there is its 2x2 mean.
        xs, ys = (np.arange(n) * rt_scale + rt_scale // 2 + d for n, d in zip(reflection.shape[1::-1], shift,
                                                                               strict=True))
        inside_x, inside_y = (xs >= 1) & (xs < size[0]), (ys >= 1) & (ys < size[1])
        xs, ys = xs[inside_x], ys[inside_y]
        there = sum(truth[ys - dy][:, xs - dx] for dx in (0, 1) for dy in (0, 1)) / 4.0
        shown = reflection[inside_y][:, inside_x]
        both = (there[..., 3] > 0.99) & (shown[..., 3] > 0.99)
        return np.abs(there - shown)[both][:, :3].mean()

    assert error_at(offset) < 0.9 * error_at((0, 0))


def test_flicker_is_zero_for_the_truth_itself_and_grows_with_a_shimmer(renderer):
    # The reference against itself along a moving path: what moves with the camera cancels.
    truth = motion.measure(renderer, SIZE, renderer.scene.params.replace(method="planar"), "pan", 4)
    assert truth["flicker"] == 0.0 and max(truth["rmse_per_frame"]) == 0.0
    moving = motion.measure(renderer, SIZE, renderer.scene.params.replace(rt_scale=4), "pan", 6)
    assert moving["flicker"] > 0.0 and len(moving["rmse_per_frame"]) == 6


def test_a_path_with_a_cut_drops_the_history_at_the_cut(renderer):
    frames = 8
    cut = motion.cut_frames("cut", frames).pop()
    with_it = motion.measure(renderer, SIZE, with_history(renderer, rt_scale=4), "cut", frames)["rmse_per_frame"]
    without = motion.measure(renderer, SIZE, renderer.scene.params.replace(rt_scale=4), "cut", frames)["rmse_per_frame"]
    assert with_it[cut - 1] != without[cut - 1]  # the history was in use before the cut ...
    assert with_it[cut] == without[cut]          # ... and the cut's frame is a first frame


def test_frames_with_a_history_make_no_gpu_objects(renderer, ctx, monkeypatch):
    params = with_history(renderer, rt_scale=2, temporal_jitter="on")
    for camera in motion.dolly(renderer.scene.camera, 2):
        renderer.draw(SIZE, params, camera)  # the targets and every shader variant made
    made = []
    record_gpu_objects(ctx, monkeypatch, lambda name, _: made.append(name))
    for camera in motion.dolly(renderer.scene.camera, 6)[2:]:
        renderer.draw(SIZE, params, camera)
    assert made == []


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(weight=st.floats(0.0, SPECS["temporal_history"].high), rt_scale=st.sampled_from(SPECS["rt_scale"].choices),
       jitter=st.sampled_from(SPECS["temporal_jitter"].choices),
       upsampling=st.sampled_from(SPECS["temporal_upsampling"].choices),
       encoding=st.sampled_from(SPECS["encoding"].choices), frames=st.integers(1, 5))
def test_no_valid_history_setting_gives_nan(renderer, weight, rt_scale, jitter, upsampling, encoding, frames):
    params = with_history(renderer, weight, rt_scale=rt_scale, temporal_jitter=jitter,
                          temporal_upsampling=upsampling, encoding=encoding)
    for camera in motion.dolly(renderer.scene.camera, frames):
        # A size that is no multiple of the RT scale: the blocks at the edge are cut.
        frame = renderer.render((49, 31), params, camera)
        # From the second frame on, with a weight, the reflection is the half-float history.
        assert np.isfinite(frame.reflection).all()
