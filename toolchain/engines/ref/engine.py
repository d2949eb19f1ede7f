# Spec: the engine contract in toolchain/engines/base.py (XNA conventions,
# depth LESS cleared to 1.0, no culling, no blending), on top of raster.py
# (Vulkan rasterisation rules) and sampling.py (Vulkan texel filtering).
"""The ``ref`` engine: a float64 NumPy model of a conformant GPU.

It never touches a driver.  ``render(draw)`` is ``render_passes(single_pass(draw))``.
Per pass, every DrawCall runs its own reference model (``DrawCall.reference``,
see ``models.py``) on the float64 vertex streams and its uniforms by HLSL name
and is rasterised on its own (``raster.rasterize``: the per-pixel winner of
that draw and its depth).  The draws are then composited in order against the
pass's depth buffer (cleared to 1.0): a draw takes a pixel only where its depth
is LESS than what the earlier draws left there.  That is exactly the shared
depth buffer of a GPU: a sequential LESS test keeps the first fragment with the
smallest depth, and so does "the first of this draw's minima, if it beats the
earlier draws' minimum".  Each draw's model then shades only the pixels it
finally owns (deferred; the same picture since nothing blends).

``primitive`` numbers the triangles of the pass's draws consecutively (draw k's
triangle t is t plus the triangle count of draws 0..k-1), -1 for background;
``coverage`` is where any draw won.

A pass whose target is a render texture is stored as a GPU stores it: RGBA8
UNORM (``sampling.unorm8``), an (H, W, 4) uint8 image with row 0 = the top of
the picture (clip y = +1), which is v = 0 when a later pass samples it through
a ``Texture`` whose ``render_target`` names it (its ``rgba`` is ignored, its
filter/address states apply).  A pass reads the latest EARLIER image of a name,
so it may re-target a name it samples (ping-pong).  The "frame" pass (the last,
and only it) returns the unclamped float64 colour.  A malformed job (no passes,
a last pass that is not "frame", a second "frame", an unknown or not-yet-made
render target, a bad size) is a ValueError before anything is drawn.

The uniform block, SPIR-V and GLSL of the DrawCall are ignored.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np
import numpy.typing as npt

from toolchain.engines.base import (
    FRAME,
    DrawCall,
    EngineInfo,
    Frame,
    RenderPass,
    Texture,
    check_passes,
    single_pass,
)
from toolchain.engines.ref import raster, sampling
from toolchain.engines.ref.models import ReferenceModel, get_model

FloatArray = npt.NDArray[np.float64]
ByteArray = npt.NDArray[np.uint8]
IntArray = npt.NDArray[np.intp]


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
                "render_targets": RENDER_TARGETS,
                "subpixel_bits": str(self.subpixel_bits),
            },
        )

    def render(self, draw: DrawCall) -> Frame:
        """The one-pass job: ``render_passes(single_pass(draw))``."""
        return self.render_passes(single_pass(draw))

    def render_passes(self, passes: list[RenderPass]) -> Frame:
        """Run a multi-pass job (see the module comment); returns the "frame" pass."""
        check_passes(passes)
        # name -> (stored uint8 image, its UNORM8 decode for the samplers)
        targets: dict[str, tuple[ByteArray, FloatArray]] = {}
        for rp in passes:
            rgba, owner, primitive = self._run_pass(rp, targets)
            if rp.target == FRAME:
                return Frame(rgba=rgba, coverage=owner >= 0, primitive=primitive)
            image = sampling.unorm8(rgba)
            targets[rp.target] = (image, image.astype(np.float64) / 255.0)
        raise AssertionError("unreachable: check_passes() demands a last 'frame' pass")

    def _run_pass(
        self, rp: RenderPass, targets: Mapping[str, tuple[ByteArray, FloatArray]]
    ) -> tuple[FloatArray, npt.NDArray[np.intp], npt.NDArray[np.int32]]:
        """One pass: colour (H, W, 4) float64, owning draw (H, W) (-1 background)
        and primitive (H, W), numbered across the pass's draws."""
        width, height = int(rp.width), int(rp.height)
        # One depth buffer for the pass's draws, tested in order (see raster.py).
        target = raster.Rasterizer(width, height)
        drawn: list[tuple[ReferenceModel, dict[str, Any]]] = []
        for draw in rp.draws:
            model = get_model(draw.reference)
            inputs = {k: np.asarray(v, dtype=np.float64) for k, v in draw.vertices.items()}
            uniforms = dict(draw.uniforms)
            clip, varyings = model.vertex(inputs, uniforms)
            target.draw(clip, varyings, draw.indices, subpixel_bits=self.subpixel_bits)
            drawn.append((model, uniforms))
        owner = target.owner()
        primitive = target.primitive()

        n_pixels = width * height
        rgba = np.empty((height, width, 4), dtype=np.float64)
        rgba[:] = np.asarray(rp.clear_color, dtype=np.float64)
        out = rgba.reshape(-1, 4)
        owner_flat = owner.reshape(-1)
        for d, (model, uniforms) in enumerate(drawn):
            flat: IntArray = np.flatnonzero(owner_flat == d)
            n_kept = int(flat.size)
            if n_kept == 0:
                continue
            _, fragments = target.fragments(d, flat)
            sampler = _Samplers(_textures(model, rp.draws[d], targets), targets)
            color = np.asarray(model.pixel(fragments, uniforms, sampler), dtype=np.float64)
            if color.shape != (n_kept, 4):
                raise ValueError(
                    f"model {rp.draws[d].reference!r} pixel() returned {color.shape}, "
                    f"expected ({n_kept}, 4)"
                )
            if n_kept == n_pixels:  # the draw owns every pixel: flat is 0 .. n - 1
                out[:] = color
            else:
                out[flat] = color
        return rgba, owner, primitive

    def close(self) -> None:
        pass


RENDER_TARGETS = (
    "RGBA8 UNORM, round(clamp(c,0,1)*255) with numpy round-half-even, NaN -> 0; "
    "row 0 = top = v 0; one depth buffer per pass shared by its draws (LESS)"
)


def _textures(
    model: ReferenceModel,
    draw: DrawCall,
    targets: Mapping[str, tuple[ByteArray, FloatArray]],
) -> list[Texture]:
    """The draw's textures as sampled: render targets bound to their stored
    image, and the model's own sampler states (its port of the effect's
    sampler_state) over the draw's, which come from the manifest: a
    mistranslated filter or address mode must not reach the reference."""
    own: Mapping[str, Mapping[str, Any]] = getattr(model, "samplers", {})
    out = []
    for t in draw.textures:
        if t.render_target is not None:
            t = replace(t, rgba=targets[t.render_target][0])
        if t.sampler in own:
            t = replace(t, **own[t.sampler])
        out.append(t)
    return out


class _Samplers:
    """``tex2D`` for the models: sampler name -> the draw's texture, decoded once
    (render targets were decoded once per job, when stored)."""

    def __init__(
        self,
        textures: list[Texture],
        targets: Mapping[str, tuple[ByteArray, FloatArray]] | None = None,
    ) -> None:
        self._textures = {t.sampler: t for t in textures}
        self._decoded: dict[str, FloatArray] = {}
        for t in textures:
            if t.render_target is not None and targets and t.render_target in targets:
                self._decoded[t.sampler] = targets[t.render_target][1]

    def __call__(self, name: str, uv: FloatArray) -> FloatArray:
        try:
            texture = self._textures[name]
        except KeyError:
            known = ", ".join(sorted(self._textures)) or "(none)"
            raise KeyError(f"no texture for sampler {name!r}; draw has: {known}") from None
        if name not in self._decoded:
            self._decoded[name] = sampling.texels(texture)
        return sampling.sample(texture, uv, decoded=self._decoded[name])
