# Spec: see the modules: raster.py (Vulkan/D3D10 rasterisation rules),
# sampling.py (Vulkan texel filtering), models.py (HLSL SM2.0 ports).
"""The reference engine: float64 NumPy ground truth for the GL and Vulkan renders."""

from toolchain.engines.ref.engine import RefEngine
from toolchain.engines.ref.models import get_model, known_models, register
from toolchain.engines.ref.raster import Raster, rasterize
from toolchain.engines.ref.sampling import sample

__all__ = ["Raster", "RefEngine", "get_model", "known_models", "rasterize", "register", "sample"]
