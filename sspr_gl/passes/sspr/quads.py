"""SSPR quadrilaterals, for the dump only (glsl/sspr_quads.comp).

Reads: what Pick reads of Project's inputs and outputs (the full-size scene depth, the silhouette
       walk's reach where Project kept it; the view and parameters as Project's uniforms).
Writes: a storage buffer made for one read-back and released: per source, whether its mirrored
        quadrilateral covers anything, its height above the plane, the quadrilateral's corners in
        target texels, and its margin's kind and the corners without it, exactly as Project placed
        them.
"""

import moderngl
import numpy as np

from ...gl.bindings import StorageBinding
from ..targets import FrameTargets
from .project import Dispatch, ProjectPass
from .targets import EVERY_SOURCE, SSPRTargets

VALUES_PER_SOURCE = 19  # covers, height, four corners, the margin's kind, four inner corners (glsl/sspr_quads.comp)


class QuadsPass(ProjectPass):
    """Runs over the same sources with the same inputs as Project (as Pick does); only its shader
    and what it writes differ."""
    shader_file = "sspr_quads.comp"
    keeps_walk = False  # it reads the walk's reach Project kept, as Pick does
    reads_height = True
    dispatches = (Dispatch(EVERY_SOURCE, defer_edges=False),)  # each source once, edges and all

    def read(self, frame: FrameTargets, targets: SSPRTargets, defines: dict, uniforms: dict) -> dict[str, np.ndarray]:
        """The dump's arrays of every source's quadrilateral, with Project's defines and uniforms."""
        ctx, (width, height) = self.shaders.ctx, targets.size
        buffer = ctx.buffer(bytes(width * height * VALUES_PER_SOURCE * 4))  # a source not listed writes nothing
        try:
            buffer.bind_to_storage_buffer(StorageBinding.QUADS)
            self.run(frame, targets, {**defines, "VALUES_PER_SOURCE": VALUES_PER_SOURCE}, uniforms)
            ctx.memory_barrier(moderngl.BUFFER_UPDATE_BARRIER_BIT)
            values = np.frombuffer(buffer.read(), np.float32).reshape(height, width, VALUES_PER_SOURCE)
        finally:
            buffer.release()
        return {"quad_covers": values[..., 0] > 0.5, "source_height": values[..., 1].copy(),
                "quads": values[..., 2:10].reshape(height, width, 4, 2).copy(),
                "quad_margin": np.rint(values[..., 10]).astype(np.uint8),
                "inner_quads": values[..., 11:].reshape(height, width, 4, 2).copy()}
