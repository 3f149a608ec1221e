"""The passes of a frame, one module each, and the reflection methods (passes/base.py says what
every one of them keeps to)."""

from .base import ReflectionMethod
from .planar import PlanarReflection
from .sspr import SSPR
from .ssr import ScreenSpaceRayMarch

REFLECTION_METHODS: dict[str, type[ReflectionMethod]] = {
    method.name: method for method in (SSPR, PlanarReflection, ScreenSpaceRayMarch)}
