"""The timers: the clock follows the device, every pass of every frame is kept, and the query
ring is made once and reused."""

from sspr_gl.timing import QueryTimer, WallTimer, timer_for


def test_software_renderer_gets_the_wall_clock(ctx):
    assert isinstance(timer_for(ctx), WallTimer)  # the suite runs on llvmpipe


def test_wall_timer_keeps_every_frame(ctx, renderers):
    timer = WallTimer(ctx)
    renderer = renderers("default")
    for _ in range(3):
        renderer.draw((48, 32), timer=timer)
    assert {name: len(values) for name, values in timer.samples_ms.items()} == {
        "scene": 3, "sspr_clear": 3, "sspr_sources": 3, "sspr_project": 3, "sspr_tiles": 3, "sspr_shown": 3,
        "sspr_resolve": 3, "floor": 3}
    assert all(value >= 0 for value in timer.medians().values())


def test_query_ring_reads_results_frames_later_and_reuses_its_queries(ctx, renderers):
    timer = QueryTimer(ctx)
    renderer = renderers("default")
    frames = QueryTimer.RING + 3
    for frame in range(frames):
        renderer.draw((48, 32), renderer.scene.params.replace(method="planar"), timer=timer)
        if frame == 0:
            queries = {name: list(ring) for name, ring in timer.queries.items()}
        # Each pass's results are read once their query comes round again: never more than a
        # ring's worth are waiting.
        assert len(timer.pending) <= (QueryTimer.RING - 1) * len(timer.queries)
    assert timer.queries == queries
    medians = timer.medians()
    assert set(medians) == {"scene", "planar", "floor"}
    assert all(len(values) == frames for values in timer.samples_ms.values())
    assert all(value >= 0 for value in medians.values())
