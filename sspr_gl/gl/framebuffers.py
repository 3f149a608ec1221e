"""Framebuffers made so that a released one is never bound.

Why: after moderngl makes a framebuffer it re-binds the one last used. If that one has been
released since (its owner resized, or gc_mode collected it), GL refuses the deleted name with
GL_INVALID_OPERATION, and the error surfaces in whatever GL call comes next. Binding the
context's default framebuffer (name 0, always valid) first makes the re-bind harmless.
"""

import moderngl


def framebuffer(ctx: moderngl.Context, color_attachments, depth_attachment=None) -> moderngl.Framebuffer:
    """A framebuffer of the attachments, bound on return."""
    ctx.detect_framebuffer(0).use()
    made = ctx.framebuffer(color_attachments=color_attachments, depth_attachment=depth_attachment)
    made.use()
    return made
