"""How large a world may be.

Every coordinate and length a scene, a preset or a flag gives is within ±WORLD_LIMIT units. The
GPU holds positions in float32: far beyond any scene's scale, the limit keeps every product the
passes form (squares of distances included) far from float32's 3.4e38, so no matrix or image
can overflow to infinity.
"""

WORLD_LIMIT = 1e9
