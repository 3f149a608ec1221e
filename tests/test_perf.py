"""The bench's performance instruments: the bandwidth baseline pass reads what the SSPR reads and
writes one uint per texel, the memory listing matches what each method's layout must hold, the
CPU-side counter sees a GPU object made in a frame, and the crossover is where the two series
cross."""

import math

import numpy as np
import pytest

from sspr_gl.gl.readback import read_depth, read_uint
from sspr_gl.passes.sspr.targets import sample_stride
from sspr_gl.timing import cpu_side_per_frame
from sspr_gl.tools.bandwidth_baseline import BandwidthBaseline
from sspr_gl.tools.bench import crossovers, memory_of

SIZE = (50, 31)  # odd, so every RT scale rounds up


# An odd size, which no RT scale divides, and an even one, which each does (the shaders'
# division-free rule, glsl/screen.glsl).
@pytest.mark.parametrize(("size", "rt_size", "stride"), [
    (SIZE, (50, 31), 1), (SIZE, (25, 16), 0), (SIZE, (13, 8), 0),
    ((48, 32), (48, 32), 1), ((48, 32), (24, 16), 2), ((48, 32), (12, 8), 4)])
def test_bandwidth_baseline_writes_the_depth_under_each_rt_texel(ctx, renderers, size, rt_size, stride):
    assert sample_stride(rt_size, size) == stride
    renderer = renderers("default")
    renderer.draw(size)
    baseline = BandwidthBaseline(ctx)
    baseline.run(renderer.targets, rt_size)
    depth = read_depth(renderer.targets.depth)
    # The texel under each RT texel's centre, the rule of screen.glsl in integers.
    rows = ((2 * np.arange(rt_size[1]) + 1) * size[1]) // (2 * rt_size[1])
    columns = ((2 * np.arange(rt_size[0]) + 1) * size[0]) // (2 * rt_size[0])
    expected = depth[np.ix_(rows, columns)].view(np.uint32)
    np.testing.assert_array_equal(read_uint(baseline.output), expected)
    assert (expected != 0).any() and (expected == 0).any()  # both geometry and background under it
    baseline.release()


def _bytes(rows):
    return {row["name"]: row["bytes"] for row in rows}


@pytest.mark.parametrize(("settings", "projection_bytes", "walk_reach"), [
    ({"rt_scale": 2}, 25 * 16 * 4, False),
    ({"rt_scale": 2, "encoding": "exact"}, 25 * 16 * 4 * 2, True),
    ({"rt_scale": 2, "encoding": "exact", "silhouette_search": 0}, 25 * 16 * 4 * 2, False),
    ({"rt_scale": 2, "projection_buffer": "ssbo"}, 25 * 16 * 4, False),
    ({"rt_scale": 4, "encoding": "exact"}, 13 * 8 * 4 * 2, True),
])
def test_sspr_memory_is_its_projection_layers_and_reflection_at_rt_size(renderers, settings, projection_bytes,
                                                                        walk_reach):
    """And the lists Project and Resolve run over (a 16-byte header a part, then room for every RT
    texel: one uint a source, twice, as one at an edge is listed again; two a texel and its
    source), a byte per tile of 8x8 texels for those Project wrote into and the list of tiles
    Shown runs over (a uint each), and, where Pick would walk the silhouettes again, the walk's
    reach Project keeps for it (two half floats per RT texel)."""
    renderer = renderers("default")
    params = renderer.scene.params.replace(method="sspr", **settings)
    renderer.draw(SIZE, params)
    memory = memory_of(renderer, "sspr")
    rt_size = [math.ceil(side / settings["rt_scale"]) for side in SIZE]
    rt_texels = math.prod(rt_size)
    tiles = math.prod(math.ceil(side / 8) for side in rt_size)
    assert _bytes(memory["method"]) == {"targets.projection": projection_bytes, "targets.reflection": rt_texels * 4,
                                        "targets.sources": 32 + rt_texels * 8, "targets.shown": 16 + rt_texels * 8,
                                        "targets.written_tiles": tiles, "targets.shown_tiles": 16 + tiles * 4,
                                        **({"targets.walk_reach": rt_texels * 4} if walk_reach else {})}
    assert _bytes(memory["frame"]) == {"color": 50 * 31 * 4, "depth": 50 * 31 * 4}  # RGBA8, 32-bit float


def test_planar_holds_a_full_size_colour_and_depth_and_ssr_only_its_reflection(renderers):
    renderer = renderers("default")
    renderer.draw(SIZE, renderer.scene.params.replace(method="planar"))
    assert _bytes(memory_of(renderer, "planar")["method"]) == {"targets.color": 50 * 31 * 4,
                                                                "targets.depth": 50 * 31 * 4}
    renderer.draw(SIZE, renderer.scene.params.replace(method="ssr", rt_scale=2))
    assert _bytes(memory_of(renderer, "ssr")["method"]) == {"reflection": 25 * 16 * 4}


def test_a_warm_frame_makes_no_gpu_object_and_the_counter_would_see_one(ctx, renderers):
    renderer = renderers("default")
    params = renderer.scene.params.replace(method="sspr", encoding="exact")
    renderer.draw(SIZE, params)
    warm = cpu_side_per_frame(lambda: renderer.draw(SIZE, params), 3)
    assert warm["gl_objects_made"] == 0 and warm["shaders_compiled"] == 0
    assert warm["python_ms"] > 0 and warm["gl_calls_ms"] > 0
    renderer.draw((4 * SIZE[0], 4 * SIZE[1]), params)
    larger = cpu_side_per_frame(lambda: renderer.draw((4 * SIZE[0], 4 * SIZE[1]), params), 3)
    assert larger["calls_per_frame"] == warm["calls_per_frame"]  # no Python work grows with pixels
    leaky = cpu_side_per_frame(lambda: ctx.texture((2, 2), 4).release(), 3)
    assert leaky["gl_objects_made"] == 3 and leaky["shaders_compiled"] == 0


def _series(sspr_ms, planar_ms, triangles=(10_000, 1_000_000)):
    return [{"triangles": count, "size": [64, 32], "label": label, "reflection_ms": ms}
            for label, times in (("sspr", sspr_ms), ("planar", planar_ms))
            for count, ms in zip(triangles, times, strict=True)]


def test_crossover_is_interpolated_in_log_space_and_says_when_there_is_none():
    [crossing] = crossovers(_series((2.0, 2.0), (1.0, 4.0)))
    # log(planar / sspr) goes from -log 2 to +log 2: zero half-way in log triangles.
    assert crossing["sspr_cheaper"] == "from crossover"
    assert crossing["crossover_triangles"] == pytest.approx(100_000)
    assert crossing["sspr_growth"] == 1.0 and crossing["planar_growth"] == 4.0
    assert crossovers(_series((2.0, 2.0), (1.0, 1.5)))[0]["sspr_cheaper"] == "never"
    assert crossovers(_series((1.0, 1.0), (2.0, 3.0)))[0]["sspr_cheaper"] == "from the start"
