"""Targets made after the bound framebuffer was released leave no GL error (moderngl re-binds
the framebuffer last used after making one; see gl/framebuffers.py)."""

import gc

from sspr_gl.passes.targets import FrameTargets


def test_targets_made_after_the_bound_ones_are_released_raise_no_gl_error(ctx):
    first = FrameTargets(ctx, (8, 8))  # bound on return
    first.release()
    second = FrameTargets(ctx, (8, 8))
    assert ctx.error == "GL_NO_ERROR"
    second.release()


def test_releasing_the_bound_targets_leaves_moderngl_nothing_released_to_rebind(ctx):
    """moderngl re-binds the framebuffer last used after making one: released bound targets must
    leave the default bound, or the next framebuffer anyone makes raises GL_INVALID_OPERATION."""
    for _ in range(3):
        FrameTargets(ctx, (8, 8)).release()  # bound when made, bound when released
        other = ctx.framebuffer([ctx.texture((4, 4), 4)])  # moderngl's own call, not the helper
        assert ctx.error == "GL_NO_ERROR"
        other.release()


def test_targets_stay_complete_while_collections_release_other_objects(ctx, monkeypatch):
    """With gc_mode "auto" a collection may release moderngl objects between any two Python calls,
    also between a binding and the raw GL call that depends on it (gl/raw.py no_collection)."""
    monkeypatch.setattr(ctx, "gc_mode", "auto")

    class Garbage:  # a reference cycle: only a collection frees it, at a time nobody chooses
        def __init__(self):
            self.cycle = self
            self.framebuffer = ctx.framebuffer([ctx.texture((4, 4), 4)])

    thresholds = gc.get_threshold()
    gc.set_threshold(1, 1, 1)
    try:
        for index in range(50):
            Garbage()
            FrameTargets(ctx, (16 + index % 3, 16)).release()
            assert ctx.error == "GL_NO_ERROR"
    finally:
        gc.set_threshold(*thresholds)
        gc.collect()
