"""Framebuffers made and released so that a released one is never the bound one.

Why: moderngl re-binds the framebuffer last used after it makes a framebuffer (and after other
calls). If that one has been released since, GL refuses the deleted name with
GL_INVALID_OPERATION, and the error surfaces in whatever GL call comes next. So a framebuffer
is made with the context's default framebuffer (name 0, always valid) bound, and a bound one is
released only after binding the default. The default's moderngl object is made once per
context and kept: one made per call would be collected, and released, at random later times.
"""

import weakref

import moderngl

_DEFAULTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def default_framebuffer(ctx: moderngl.Context) -> moderngl.Framebuffer:
    if ctx not in _DEFAULTS:
        _DEFAULTS[ctx] = ctx.detect_framebuffer(0)
    return _DEFAULTS[ctx]


def framebuffer(ctx: moderngl.Context, color_attachments, depth_attachment=None) -> moderngl.Framebuffer:
    """A framebuffer of the attachments, bound on return."""
    default_framebuffer(ctx).use()
    made = ctx.framebuffer(color_attachments=color_attachments, depth_attachment=depth_attachment)
    made.use()
    return made


def release_framebuffer(ctx: moderngl.Context, target: moderngl.Framebuffer) -> None:
    if ctx.fbo is target:
        default_framebuffer(ctx).use()
    target.release()
