# Spec: the engine contract in toolchain/engines/base.py (XNA conventions,
# depth LESS cleared to 1.0, no culling, no blending), on top of raster.py
# (Vulkan rasterisation rules) and sampling.py (Vulkan texel filtering).
"""The ``ref`` engine: a float64 NumPy model of a conformant GPU.

It never touches a driver.  ``render`` runs the draw's reference model
(``DrawCall.reference``, see ``models.py``) on the float64 vertex streams and
the uniforms by HLSL name, rasterises, shades every covered pixel once and
returns the unclamped float64 colour with the coverage and primitive masks.
The uniform block, SPIR-V and GLSL of the DrawCall are ignored.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np
import numpy.typing as npt

from toolchain.engines.base import DrawCall, EngineInfo, Frame, Texture
from toolchain.engines.ref import raster, sampling
from toolchain.engines.ref.models import get_model

FloatArray = npt.NDArray[np.float64]

FILL_RULE = (
    "edge functions on window positions snapped to 1/256 px, pixel centres at +0.5; "
    "top-left rule in y-down window space for either winding: an edge owns the centres "
    "on it when its inward normal points +x (left edge) or is exactly +y (top edge); "
    "no culling"
)
SAMPLING = (
    "Vulkan unnormalized coordinates: linear u'=u*W-0.5, i0=floor(u'), alpha=frac(u'); "
    "point i=floor(u*W); address mode on integer indices (wrap/clamp/mirror/border); "
    "UNORM8 texels c/255; no mipmaps; exact float64 weights"
)


class RefEngine:
    name = "ref"

    def __init__(self, options: Mapping[str, Any] | None = None) -> None:
        opts = dict(options or {})
        bits = opts.get("subpixel_bits", raster.SUBPIXEL_BITS)
        self.subpixel_bits: int | None = None if bits is None else int(bits)

    def open(self) -> EngineInfo:
        return EngineInfo(
            engine="ref",
            renderer="numpy float64 rasteriser",
            version=np.__version__,
            details={
                "fill_rule": FILL_RULE,
                "sampling": SAMPLING,
                "depth": "z_ndc = z/w in [0,1], screen-linear, LESS, cleared to 1.0",
                "clipping": "near z>=0 and far z<=w in clip space; sides by viewport scissor",
                "interpolation": "perspective-correct (barycentrics / w, renormalised)",
                "subpixel_bits": str(self.subpixel_bits),
            },
        )

    def render(self, draw: DrawCall) -> Frame:
        model = get_model(draw.reference)
        inputs = {k: np.asarray(v, dtype=np.float64) for k, v in draw.vertices.items()}
        uniforms = dict(draw.uniforms)
        clip, varyings = model.vertex(inputs, uniforms)
        result = raster.rasterize(
            clip,
            varyings,
            draw.indices,
            draw.width,
            draw.height,
            subpixel_bits=self.subpixel_bits,
        )

        rgba = np.empty((draw.height, draw.width, 4), dtype=np.float64)
        rgba[:] = np.asarray(draw.clear_color, dtype=np.float64)
        if result.rows.size:
            # The model's own sampler states (its port of the effect's
            # sampler_state) win over the draw's, which come from the manifest:
            # a mistranslated filter or address mode must not reach the reference.
            own: Mapping[str, Mapping[str, str]] = getattr(model, "samplers", {})
            textures = [replace(t, **own[t.sampler]) if t.sampler in own else t for t in draw.textures]
            sampler = _Samplers(textures)
            color = np.asarray(model.pixel(result.varyings, uniforms, sampler), dtype=np.float64)
            if color.shape != (result.rows.size, 4):
                raise ValueError(
                    f"model {draw.reference!r} pixel() returned {color.shape}, "
                    f"expected ({result.rows.size}, 4)"
                )
            rgba.reshape(-1, 4)[result.rows * draw.width + result.cols] = color
        return Frame(rgba=rgba, coverage=result.coverage, primitive=result.primitive)

    def close(self) -> None:
        pass


class _Samplers:
    """``tex2D`` for the models: sampler name -> the draw's texture, decoded once."""

    def __init__(self, textures: list[Texture]) -> None:
        self._textures = {t.sampler: t for t in textures}
        self._decoded: dict[str, FloatArray] = {}

    def __call__(self, name: str, uv: FloatArray) -> FloatArray:
        try:
            texture = self._textures[name]
        except KeyError:
            known = ", ".join(sorted(self._textures)) or "(none)"
            raise KeyError(f"no texture for sampler {name!r}; draw has: {known}") from None
        if name not in self._decoded:
            self._decoded[name] = sampling.texels(texture)
        return sampling.sample(texture, uv, decoded=self._decoded[name])
