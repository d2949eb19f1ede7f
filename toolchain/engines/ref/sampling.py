# Spec: Vulkan 1.3, "Texel Coordinate Systems", "Wrapping Operation" and
# "Texel Filtering" (unnormalized coordinates, NEAREST and LINEAR, no mipmaps).
"""Texture sampling as a conformant Vulkan implementation defines it, in float64.

For a texture ``W`` texels wide and ``H`` high and a coordinate ``(u, v)``:

* LINEAR: ``u' = u*W - 0.5``, ``i0 = floor(u')``, ``i1 = i0 + 1``,
  ``alpha = frac(u')`` (same for ``v``, ``j``, ``beta`` with ``H``); the result is
  ``(1-a)(1-b) T[j0,i0] + a(1-b) T[j0,i1] + (1-a)b T[j1,i0] + ab T[j1,i1]``.
* NEAREST: ``i = floor(u*W)``, ``j = floor(v*H)``.

The addressing mode is applied to the *integer* texel indices, after they are
computed (as the Vulkan spec does, not to ``u`` itself):

* ``wrap`` (REPEAT): ``i mod W``
* ``clamp`` (CLAMP_TO_EDGE): ``clamp(i, 0, W-1)``
* ``mirror`` (MIRRORED_REPEAT): ``(W-1) - mirror((i mod 2W) - W)`` with
  ``mirror(n) = n if n >= 0 else -(1+n)``
* ``border`` (CLAMP_TO_BORDER): texels outside ``[0, W)`` read the border colour.

Texels are UNORM8: ``c/255`` exactly (``unorm8`` is the store the other way,
for render targets).  Row 0 of ``Texture.rgba`` is ``v = 0``.
The weights are exact float64, whereas hardware quantises them
(``subTexelPrecisionBits``, 8 on llvmpipe/lavapipe): expect differences of up
to about 1/512 of the texel contrast there.  Non-finite coordinates have no
defined result on a GPU; they give NaN here so the comparison can see them.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from toolchain.engines.base import Texture

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

ADDRESS_MODES = ("wrap", "clamp", "mirror", "border")
FILTERS = ("point", "linear")

# Keeps floor() of absurd coordinates inside int64; any index this large
# addresses the same texels as a smaller one for every mode.
_INDEX_LIMIT = float(2**52)


def texels(texture: Texture) -> FloatArray:
    """The texture as float64 RGBA in [0, 1] (UNORM8 decode, c/255)."""
    rgba = np.asarray(texture.rgba)
    if rgba.ndim != 3 or rgba.shape[2] != 4 or rgba.dtype != np.uint8:
        raise ValueError(
            f"texture {texture.sampler!r}: rgba must be (H, W, 4) uint8, "
            f"got {rgba.shape} {rgba.dtype}"
        )
    return rgba.astype(np.float64) / 255.0


def unorm8(color: npt.ArrayLike) -> npt.NDArray[np.uint8]:
    """Store float colours in an RGBA8 UNORM image, as a GPU writes a render target.

    ``round(clamp(c, 0, 1) * 255)``; NaN is stored as 0 (D3D10's float -> UNORM
    rule; +-inf clamp to 1 and 0).  ``np.rint`` rounds a tie (``c*255`` exactly
    ``k + 0.5``) half to even where a GPU rounds to nearest (half up, or within
    its 0.6 ULP conversion tolerance): either result is within 0.5 LSB of the
    exact value, so they differ by at most 1 only on exact ties.  The inverse
    is ``texels`` (``c/255``), which round-trips every stored value exactly.
    """
    c = np.nan_to_num(np.asarray(color, dtype=np.float64), nan=0.0)
    return np.rint(np.clip(c, 0.0, 1.0) * 255.0).astype(np.uint8)


def address(index: IntArray, size: int, mode: str) -> tuple[IntArray, BoolArray | None]:
    """Apply an addressing mode to integer texel indices.

    Returns the indices inside ``[0, size)`` and, for ``border`` only, the mask
    of indices that were inside the texture (elsewhere the border colour is read).
    """
    if mode == "wrap":
        return np.mod(index, size), None
    if mode == "clamp":
        return np.clip(index, 0, size - 1), None
    if mode == "mirror":
        m = np.mod(index, 2 * size)  # in [0, 2*size): numpy's mod is floored
        return np.where(m < size, m, 2 * size - 1 - m), None
    if mode == "border":
        inside = (index >= 0) & (index < size)
        return np.clip(index, 0, size - 1), inside
    raise ValueError(f"unknown address mode {mode!r}; known: {', '.join(ADDRESS_MODES)}")


def _fetch(
    tex: FloatArray,
    i: IntArray,
    j: IntArray,
    texture: Texture,
) -> FloatArray:
    """Texel fetch after addressing; ``i`` are columns (u), ``j`` rows (v)."""
    h, w = tex.shape[:2]
    ii, inside_u = address(i, w, texture.address_u)
    jj, inside_v = address(j, h, texture.address_v)
    # One flat gather (np.take) is much cheaper than 2-D fancy indexing.
    values: FloatArray = np.take(tex.reshape(h * w, tex.shape[2]), jj * w + ii, axis=0)
    inside: BoolArray | None = None
    if inside_u is not None:
        inside = inside_u
    if inside_v is not None:
        inside = inside_v if inside is None else inside & inside_v
    if inside is not None:
        border = np.asarray(texture.border_color, dtype=np.float64)
        values = np.where(inside[:, None], values, border[None, :])
    return values


def _floor_index(x: FloatArray) -> IntArray:
    return np.floor(np.clip(x, -_INDEX_LIMIT, _INDEX_LIMIT)).astype(np.int64)


def resolve_filter(texture: Texture) -> str:
    """The filter the draw uses.  Without mipmaps a GPU picks min or mag by the
    LOD; when both are the same the LOD is irrelevant, which is all we model."""
    if texture.mip_filter != "none":
        raise ValueError(
            f"texture {texture.sampler!r}: mip_filter {texture.mip_filter!r} "
            "is not modelled (only 'none')"
        )
    if texture.min_filter != texture.mag_filter:
        raise ValueError(
            f"texture {texture.sampler!r}: min_filter {texture.min_filter!r} != "
            f"mag_filter {texture.mag_filter!r}; choosing needs the LOD, which the "
            "reference does not compute (pass filter= explicitly)"
        )
    if texture.min_filter not in FILTERS:
        raise ValueError(f"unknown filter {texture.min_filter!r}; known: {', '.join(FILTERS)}")
    return texture.min_filter


def sample(
    texture: Texture,
    uv: npt.ArrayLike,
    filter: str | None = None,
    *,
    decoded: FloatArray | None = None,
) -> FloatArray:
    """Sample ``texture`` at ``uv`` (P, 2) normalised coordinates -> (P, 4) float64.

    ``filter`` overrides the texture's (equal) min/mag filter; ``decoded`` is
    ``texels(texture)`` when the caller has it already (saves the decode).
    """
    coords = np.asarray(uv, dtype=np.float64)
    if coords.ndim != 2 or coords.shape[1] != 2:
        raise ValueError(f"uv must be (P, 2), got {coords.shape}")
    mode = resolve_filter(texture) if filter is None else filter
    tex = texels(texture) if decoded is None else decoded
    h, w = tex.shape[:2]

    finite: BoolArray = np.isfinite(coords[:, 0]) & np.isfinite(coords[:, 1])
    all_finite = bool(finite.all())
    if not all_finite:
        coords = np.where(finite[:, None], coords, 0.0)
    u = coords[:, 0] * w
    v = coords[:, 1] * h

    if mode == "point":
        out = _fetch(tex, _floor_index(u), _floor_index(v), texture)
    elif mode == "linear":
        us = u - 0.5
        vs = v - 0.5
        i0 = _floor_index(us)
        j0 = _floor_index(vs)
        a = (us - np.floor(us))[:, None]  # frac(u'), in [0, 1)
        b = (vs - np.floor(vs))[:, None]
        i1 = i0 + 1
        j1 = j0 + 1
        out = (1.0 - a) * (1.0 - b) * _fetch(tex, i0, j0, texture)
        out += a * (1.0 - b) * _fetch(tex, i1, j0, texture)
        out += (1.0 - a) * b * _fetch(tex, i0, j1, texture)
        out += a * b * _fetch(tex, i1, j1, texture)
    else:
        raise ValueError(f"unknown filter {mode!r}; known: {', '.join(FILTERS)}")

    if not all_finite:
        out[~finite] = np.nan
    return out
