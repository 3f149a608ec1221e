"""The full-size targets of a frame, made once per size."""

import moderngl


class FrameTargets:
    """Colour (RGBA8) and depth (24-bit, sampled as a plain float texture) at full size.
    The scene pass draws into them, the reflection methods read them, and the floor pass
    then draws the floor into the same framebuffer: the colour becomes the final image."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]):
        self.size = size
        self.color = ctx.texture(size, 4)
        self.color.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.color.repeat_x = self.color.repeat_y = False
        self.depth = ctx.depth_texture(size)
        self.depth.compare_func = ""  # sampled as plain depth values; with compare on, reads are undefined
        self.depth.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.framebuffer = ctx.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)

    def release(self):
        for resource in (self.framebuffer, self.color, self.depth):
            resource.release()
