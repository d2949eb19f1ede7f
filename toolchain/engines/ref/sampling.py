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

Implementation: per axis the texel indices are computed and addressed once
(both taps of LINEAR), the four corners are four flat gathers of whole texels,
and the weighted sum keeps the formula's order of operations, so the result is
the formula's, bit for bit (tests/test_ref_sampling.py checks it per element).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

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


def _rgba(texture: Texture) -> npt.NDArray[np.uint8]:
    rgba = np.asarray(texture.rgba)
    if rgba.ndim != 3 or rgba.shape[2] != 4 or rgba.dtype != np.uint8:
        raise ValueError(
            f"texture {texture.sampler!r}: rgba must be (H, W, 4) uint8, "
            f"got {rgba.shape} {rgba.dtype}"
        )
    return rgba


def texels(texture: Texture) -> FloatArray:
    """The texture as float64 RGBA in [0, 1] (UNORM8 decode, c/255)."""
    return decode(_rgba(texture))


def unorm8(color: npt.ArrayLike) -> npt.NDArray[np.uint8]:
    """Store float colours in an RGBA8 UNORM image, as a GPU writes a render target.

    ``round(clamp(c, 0, 1) * 255)``; NaN is stored as 0 (D3D10's float -> UNORM
    rule; +-inf clamp to 1 and 0).  ``np.rint`` rounds a tie (``c*255`` exactly
    ``k + 0.5``) half to even where a GPU rounds to nearest (half up, or within
    its 0.6 ULP conversion tolerance): either result is within 0.5 LSB of the
    exact value, so they differ by at most 1 only on exact ties.  The inverse
    is ``texels`` (``c/255``), which round-trips every stored value exactly.
    """
    # fmax/fmin ignore NaN: fmax(NaN, 0) = 0, and they clamp +-inf like any
    # other value; for everything else they are the clamp.
    c = np.fmax(np.asarray(color, dtype=np.float64), 0.0)
    np.fmin(c, 1.0, out=c)
    c *= 255.0
    np.rint(c, out=c)
    return c.astype(np.uint8)


# c/255 for every UNORM8 code: decoding by lookup is the same division, done once.
_DECODE = np.arange(256, dtype=np.float64) / 255.0


def decode(image: npt.NDArray[np.uint8]) -> FloatArray:
    """A UNORM8 image as float64, ``c/255`` (one table lookup per value)."""
    result: FloatArray = np.take(_DECODE, image)
    return result


def _mod(index: IntArray, size: int) -> IntArray:
    """Floored ``index mod size`` (in [0, size)); a mask for a power of two
    (two's complement: the same result, without the division)."""
    if size & (size - 1) == 0:
        return np.bitwise_and(index, size - 1)
    return np.mod(index, size)


def address(index: IntArray, size: int, mode: str) -> tuple[IntArray, BoolArray | None]:
    """Apply an addressing mode to integer texel indices.

    Returns the indices inside ``[0, size)`` and, for ``border`` only, the mask
    of indices that were inside the texture (elsewhere the border colour is read).
    """
    if mode == "wrap":
        return _mod(index, size), None
    if mode == "clamp":
        return np.clip(index, 0, size - 1), None
    if mode == "mirror":
        m = _mod(index, 2 * size)  # in [0, 2*size)
        return np.where(m < size, m, 2 * size - 1 - m), None
    if mode == "border":
        inside = (index >= 0) & (index < size)
        return np.clip(index, 0, size - 1), inside
    raise ValueError(f"unknown address mode {mode!r}; known: {', '.join(ADDRESS_MODES)}")


def _axis(
    index: IntArray, size: int, mode: str, lo: int, hi: int
) -> tuple[IntArray, BoolArray | None]:
    """``address`` for one axis whose indices lie in ``[lo, hi]``, with a
    shortcut where they are all inside (then every mode is the identity and
    nothing reads the border)."""
    if lo >= 0 and hi < size:
        if mode not in ADDRESS_MODES:
            raise ValueError(f"unknown address mode {mode!r}; known: {', '.join(ADDRESS_MODES)}")
        return index, None
    return address(index, size, mode)


def _floors(x: FloatArray, lo: float, hi: float) -> tuple[FloatArray, IntArray, int, int]:
    """``floor(x)`` as floats and as int64 indices (clipped to +-_INDEX_LIMIT,
    which floor and the int64 conversion commute with), and the indices' range
    from ``x``'s range ``[lo, hi]`` (floor and clip are monotone)."""
    f = np.floor(x)
    if lo >= -_INDEX_LIMIT and hi <= _INDEX_LIMIT:
        index = f.astype(np.int64)  # nothing to clip
    else:
        index = np.clip(f, -_INDEX_LIMIT, _INDEX_LIMIT).astype(np.int64)
    clip = min(max(lo, -_INDEX_LIMIT), _INDEX_LIMIT), min(max(hi, -_INDEX_LIMIT), _INDEX_LIMIT)
    return f, index, math.floor(clip[0]), math.floor(clip[1])


def _range(x: FloatArray) -> tuple[float, float]:
    if x.size == 0:
        return 0.0, 0.0
    return float(x.min()), float(x.max())


def _gather(
    flat_texels: FloatArray,
    flat: IntArray,
    inside_v: BoolArray | None,
    inside_u: BoolArray | None,
    texture: Texture,
) -> FloatArray:
    """Texels (P, C) at addressed flat indices (row * W + col) of the (H*W, C)
    texels; the border colour where an index was outside (``border`` only)."""
    values: FloatArray = np.take(flat_texels, flat, axis=0)
    inside = inside_u
    if inside_v is not None:
        inside = inside_v if inside is None else inside & inside_v
    if inside is not None:
        border = np.asarray(texture.border_color, dtype=np.float64)
        values = np.where(inside[:, None], values, border[None, :])
    return values


def _weigh(texel: FloatArray, weight: FloatArray) -> FloatArray:
    """``texel * weight[:, None]`` in place, as one flat product (a 4-wide
    broadcast would run a 4-element inner loop per pixel)."""
    flat = texel.reshape(-1)
    flat *= np.repeat(weight, texel.shape[1])
    return texel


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


@dataclass(frozen=True)
class _Taps:
    """One axis of a sample: per coordinate the addressed texel index (times
    ``stride``: the texture's width for v) and, for LINEAR, the next texel's
    and the weights ``frac`` (alpha) and ``rest`` (1 - alpha)."""

    first: IntArray
    first_inside: BoolArray | None  # ``border`` only: where ``first`` is in the texture
    second: IntArray | None = None
    second_inside: BoolArray | None = None
    frac: FloatArray | None = None
    rest: FloatArray | None = None


def _taps(
    x: FloatArray, size: int, stride: int, address_mode: str, filter: str, strict: bool = True
) -> _Taps | None:
    """The axis of normalised coordinates ``x``; None if ``strict`` and
    ``x * size`` is not all finite (otherwise an overflow to +-inf is indexed
    like any huge value, with NaN weights)."""
    s = x * size
    lo, hi = _range(s)
    # min/max propagate NaN and keep +-inf: a finite range means finite values.
    if strict and not (math.isfinite(lo) and math.isfinite(hi)):
        return None
    if filter == "point":
        _, i, i_lo, i_hi = _floors(s, lo, hi)
        first, inside = _axis(i, size, address_mode, i_lo, i_hi)
        return _Taps(first * stride if stride != 1 else first, inside)
    t = s - 0.5
    # (x - 0.5 rounds monotonically: the range shifts the same way.)
    f, i0, i_lo, i_hi = _floors(t, lo - 0.5, hi - 0.5)
    a = t - f  # frac(u'), in [0, 1)
    c0, in0 = _axis(i0, size, address_mode, i_lo, i_hi)
    c1, in1 = _axis(i0 + 1, size, address_mode, i_lo + 1, i_hi + 1)
    if stride != 1:
        c0 = c0 * stride
        c1 = c1 * stride
    return _Taps(c0, in0, c1, in1, a, 1.0 - a)


def _axis_taps(
    x: FloatArray,
    size: int,
    stride: int,
    address_mode: str,
    filter: str,
    memo: dict[Any, Any] | None,
    key: str,
) -> _Taps | None:
    """``_taps``, reusing the previous call's when ``x`` is bit-identical to its
    coordinates (then every value derived from them is identical too)."""
    if memo is None:
        return _taps(x, size, stride, address_mode, filter)
    bits = x.view(np.int64)
    setting = (size, stride, address_mode, filter)
    last = memo.get(key)
    if last is not None and last[0] == setting and np.array_equal(last[1], bits):
        taps: _Taps = last[2]
        return taps
    found = _taps(x, size, stride, address_mode, filter)
    if found is not None:
        memo[key] = (setting, bits.copy(), found)
    return found


def sample(
    texture: Texture,
    uv: npt.ArrayLike,
    filter: str | None = None,
    *,
    decoded: FloatArray | None = None,
    memo: dict[Any, Any] | None = None,
) -> FloatArray:
    """Sample ``texture`` at ``uv`` (P, 2) normalised coordinates -> (P, 4) float64.

    ``filter`` overrides the texture's (equal) min/mag filter; ``decoded`` is
    ``texels(texture)`` when the caller has it already (saves the decode).
    ``memo`` is a dict the caller keeps for this texture across calls: a
    coordinate column bit-identical to the previous call's (a blur's taps along
    the other axis) reuses its texel indices and weights.
    """
    coords = np.asarray(uv, dtype=np.float64)
    if coords.ndim != 2 or coords.shape[1] != 2:
        raise ValueError(f"uv must be (P, 2), got {coords.shape}")
    mode = resolve_filter(texture) if filter is None else filter
    if mode not in FILTERS:
        raise ValueError(f"unknown filter {mode!r}; known: {', '.join(FILTERS)}")
    tex = texels(texture) if decoded is None else decoded
    h, w = tex.shape[:2]
    # One flat gather per corner from the (H*W, C) texels (np.take is much
    # cheaper than 2-D fancy indexing), a whole texel per index.
    flat_texels = tex.reshape(h * w, tex.shape[2])

    au, av = texture.address_u, texture.address_v
    tu = _axis_taps(coords[:, 0], w, 1, au, mode, memo, "u")
    tv = _axis_taps(coords[:, 1], h, w, av, mode, memo, "v") if tu is not None else None
    finite: BoolArray | None = None
    if tu is None or tv is None:
        # Non-finite coordinates: sample (0, 0) there, then report NaN.
        finite = np.isfinite(coords[:, 0]) & np.isfinite(coords[:, 1])
        coords = np.where(finite[:, None], coords, 0.0)
        tu = _taps(coords[:, 0], w, 1, au, mode, strict=False)
        tv = _taps(coords[:, 1], h, w, av, mode, strict=False)
        assert tu is not None and tv is not None

    if mode == "point":
        out = _gather(flat_texels, tv.first + tu.first, tv.first_inside, tu.first_inside, texture)
    else:
        assert tu.second is not None and tv.second is not None
        assert tu.frac is not None and tu.rest is not None
        assert tv.frac is not None and tv.rest is not None
        # (1-a)(1-b) T00 + a(1-b) T10 + (1-a)b T01 + ab T11, summed in that order.
        out = _gather(flat_texels, tv.first + tu.first, tv.first_inside, tu.first_inside, texture)
        _weigh(out, tu.rest * tv.rest)
        corners = (
            (tv.first, tu.second, tv.first_inside, tu.second_inside, tu.frac * tv.rest),
            (tv.second, tu.first, tv.second_inside, tu.first_inside, tu.rest * tv.frac),
            (tv.second, tu.second, tv.second_inside, tu.second_inside, tu.frac * tv.frac),
        )
        for row, col, in_v, in_u, weight in corners:
            out += _weigh(_gather(flat_texels, row + col, in_v, in_u, texture), weight)

    if finite is not None:
        out[~finite] = np.nan
    return out
