"""Targets made after the bound framebuffer was released leave no GL error (moderngl re-binds
the framebuffer last used after making one; see gl/framebuffers.py)."""

from sspr_gl.passes.targets import FrameTargets


def test_targets_made_after_the_bound_ones_are_released_raise_no_gl_error(ctx):
    first = FrameTargets(ctx, (8, 8))  # bound on return
    first.release()
    second = FrameTargets(ctx, (8, 8))
    assert ctx.error == "GL_NO_ERROR"
    second.release()
