"""Texture sampling of the reference engine against hand-computed values."""

from __future__ import annotations

import numpy as np
import pytest

from toolchain.engines.base import Texture
from toolchain.engines.ref.sampling import address, sample

# A 4x2 texture whose red channel is 10*row + col (x 1/255) and green 255 - that.
_VALUES = np.array([[0, 1, 2, 3], [10, 11, 12, 13]], dtype=np.uint8) * 5


def _texture(**kw: object) -> Texture:
    rgba = np.zeros((2, 4, 4), dtype=np.uint8)
    rgba[..., 0] = _VALUES
    rgba[..., 1] = 255 - _VALUES
    rgba[..., 3] = 255
    return Texture(sampler="smp0", binding=1, rgba=rgba, **kw)  # type: ignore[arg-type]


def _t(row: int, col: int) -> float:
    return float(_VALUES[row, col]) / 255.0


def _red(tex: Texture, u: float, v: float) -> float:
    return float(sample(tex, np.array([[u, v]]))[0, 0])


def test_texel_centres_are_exact() -> None:
    tex = _texture()
    uv = np.array([[(c + 0.5) / 4, (r + 0.5) / 2] for r in range(2) for c in range(4)])
    out = sample(tex, uv)
    assert out.shape == (8, 4) and out.dtype == np.float64
    np.testing.assert_array_equal(out[:, 0], _VALUES.reshape(-1) / 255.0)
    np.testing.assert_array_equal(out[:, 1], (255 - _VALUES.reshape(-1)) / 255.0)
    np.testing.assert_array_equal(out[:, 3], 1.0)


def test_row_zero_is_v_zero() -> None:
    tex = _texture()
    assert _red(tex, 0.125, 0.25) == _t(0, 0)
    assert _red(tex, 0.125, 0.75) == _t(1, 0)


def test_midpoints_average_neighbours() -> None:
    tex = _texture()
    # Between texel columns 1 and 2 on row 0 (u = 2/4), and between the rows.
    assert _red(tex, 0.5, 0.25) == pytest.approx((_t(0, 1) + _t(0, 2)) / 2, abs=1e-15)
    assert _red(tex, 0.125, 0.5) == pytest.approx((_t(0, 0) + _t(1, 0)) / 2, abs=1e-15)
    four = (_t(0, 1) + _t(0, 2) + _t(1, 1) + _t(1, 2)) / 4
    assert _red(tex, 0.5, 0.5) == pytest.approx(four, abs=1e-15)
    # A quarter of the way from texel 0 to texel 1: weights 3/4, 1/4.
    u = (0.5 + 0.25) / 4
    assert _red(tex, u, 0.25) == pytest.approx(0.75 * _t(0, 0) + 0.25 * _t(0, 1), abs=1e-15)


def test_wrap() -> None:
    tex = _texture(address_u="wrap", address_v="wrap")
    # u = 1.25: u' = 4.5 -> texels 4, 5 wrap to 0, 1, alpha 0.5; same as u = 0.25.
    assert _red(tex, 1.25, 0.25) == pytest.approx((_t(0, 0) + _t(0, 1)) / 2, abs=1e-15)
    assert _red(tex, 1.25, 0.25) == _red(tex, 0.25, 0.25)
    # u = 0: u' = -0.5 -> texels -1 (-> 3) and 0, alpha 0.5: the edge blends across.
    assert _red(tex, 0.0, 0.25) == pytest.approx((_t(0, 3) + _t(0, 0)) / 2, abs=1e-15)
    assert _red(tex, -0.875, 0.25) == _t(0, 0)
    assert _red(tex, 0.125, 1.75) == _t(1, 0)


def test_clamp() -> None:
    tex = _texture(address_u="clamp", address_v="clamp")
    assert _red(tex, 1.25, 0.25) == _t(0, 3)
    assert _red(tex, -0.5, 0.25) == _t(0, 0)
    assert _red(tex, 0.0, 0.25) == _t(0, 0)  # u' = -0.5: both taps clamp to texel 0
    assert _red(tex, 0.125, 5.0) == _t(1, 0)
    assert _red(tex, 0.125, -3.0) == _t(0, 0)


def test_mirror() -> None:
    tex = _texture(address_u="mirror", address_v="clamp")
    # u = 1.25: u' = 4.5 -> 4, 5 mirror to 3, 2.
    assert _red(tex, 1.25, 0.25) == pytest.approx((_t(0, 3) + _t(0, 2)) / 2, abs=1e-15)
    # Texel centres of the mirrored copies: index -1 -> 0, -2 -> 1, 4 -> 3, 7 -> 0, 8 -> 0.
    for index, expect in [(-1, 0), (-2, 1), (4, 3), (5, 2), (7, 0), (8, 0), (9, 1)]:
        assert _red(tex, (index + 0.5) / 4, 0.25) == _t(0, expect), index
    np.testing.assert_array_equal(
        address(np.arange(-4, 12), 4, "mirror")[0],
        [3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3],
    )


def test_border() -> None:
    border = (0.25, 0.5, 0.75, 1.0)
    tex = _texture(address_u="border", address_v="border", border_color=border)
    out = sample(tex, np.array([[-0.125, 0.25], [0.0, 0.25], [0.125, 1.25]]))
    np.testing.assert_array_equal(out[0], border)  # u' = -1: weight 1 on texel -1
    assert out[1, 0] == pytest.approx((0.25 + _t(0, 0)) / 2, abs=1e-15)
    np.testing.assert_array_equal(out[2], border)


def test_point_filter() -> None:
    tex = _texture(min_filter="point", mag_filter="point")
    # floor(u*W): u = 0.49 -> texel 1, u = 0.5 -> texel 2, no blending.
    assert _red(tex, 0.49, 0.25) == _t(0, 1)
    assert _red(tex, 0.5, 0.25) == _t(0, 2)
    assert _red(tex, 0.999, 0.999) == _t(1, 3)
    assert _red(tex, 1.0, 0.25) == _t(0, 0)  # wraps
    clamped = _texture(min_filter="point", mag_filter="point", address_u="clamp")
    assert _red(clamped, 1.0, 0.25) == _t(0, 3)


def test_errors_and_nan() -> None:
    with pytest.raises(ValueError, match="min_filter"):
        sample(_texture(min_filter="point"), np.zeros((1, 2)))
    with pytest.raises(ValueError, match="address mode"):
        sample(_texture(address_u="bogus"), np.zeros((1, 2)))
    out = sample(_texture(), np.array([[np.nan, 0.0], [0.125, 0.25]]))
    assert np.isnan(out[0]).all() and out[1, 0] == _t(0, 0)


# --- the vectorised sampler against the formulas, element by element --------------


def _naive_address(i: int, size: int, mode: str) -> tuple[int, bool]:
    if mode == "wrap":
        return i % size, True
    if mode == "clamp":
        return min(max(i, 0), size - 1), True
    if mode == "mirror":
        m = i % (2 * size)
        return (m if m < size else 2 * size - 1 - m), True
    return min(max(i, 0), size - 1), 0 <= i < size  # border


def _naive_sample(tex: Texture, u: float, v: float) -> list[float]:
    """The module docstring's formulas for one coordinate, in plain Python floats."""
    import math

    rgba = tex.rgba
    h, w = rgba.shape[:2]
    if not (math.isfinite(u) and math.isfinite(v)):
        return [math.nan] * 4
    limit = float(2**52)

    def texel(i: int, j: int) -> list[float]:
        ii, in_u = _naive_address(i, w, tex.address_u)
        jj, in_v = _naive_address(j, h, tex.address_v)
        if not (in_u and in_v):
            return [float(c) for c in tex.border_color]
        return [float(c) / 255.0 for c in rgba[jj, ii]]

    def floor_index(x: float) -> int:
        return int(math.floor(min(max(x, -limit), limit)))

    if tex.min_filter == "point":
        return texel(floor_index(u * w), floor_index(v * h))
    us, vs = u * w - 0.5, v * h - 0.5
    i0, j0 = floor_index(us), floor_index(vs)
    a, b = us - math.floor(us), vs - math.floor(vs)
    t00, t10, t01, t11 = texel(i0, j0), texel(i0 + 1, j0), texel(i0, j0 + 1), texel(i0 + 1, j0 + 1)
    return [
        (1.0 - a) * (1.0 - b) * t00[c]
        + a * (1.0 - b) * t10[c]
        + (1.0 - a) * b * t01[c]
        + a * b * t11[c]
        for c in range(4)
    ]


@pytest.mark.parametrize("size", [(4, 2), (3, 5), (8, 8)])
@pytest.mark.parametrize("filt", ["point", "linear"])
@pytest.mark.parametrize("mode", ["wrap", "clamp", "mirror", "border"])
def test_sample_matches_the_formulas_bit_for_bit(
    size: tuple[int, int], filt: str, mode: str
) -> None:
    from toolchain.engines.ref.sampling import texels

    w, h = size
    rng = np.random.default_rng(w * 100 + h)
    rgba = rng.integers(0, 256, size=(h, w, 4), dtype=np.uint8)
    tex = Texture(
        "smp0",
        1,
        rgba,
        min_filter=filt,
        mag_filter=filt,
        address_u=mode,
        address_v="clamp" if mode == "wrap" else mode,
        border_color=(0.25, 0.5, 0.75, 1.0),
    )
    uv = np.concatenate(
        [
            rng.uniform(-2.5, 3.5, size=(300, 2)),  # every texel, every copy
            (rng.integers(-9, 12, size=(60, 2)) + 0.5) / np.array([w, h]),  # centres
            rng.integers(-9, 12, size=(60, 2)) / np.array([w, h]),  # texel edges
            [[1e300, 0.5], [-1e300, 0.5], [np.nan, 0.5], [0.5, np.inf], [-np.inf, 0.0]],
        ]
    )
    want = np.array([_naive_sample(tex, float(u), float(v)) for u, v in uv])
    for coords in (uv, np.asfortranarray(uv)):
        got = sample(tex, coords)
        np.testing.assert_array_equal(got, want)
        assert got.flags.c_contiguous
        np.testing.assert_array_equal(sample(tex, coords, decoded=texels(tex)), want)
    # The memo: a column equal to the previous call's reuses its taps, same values.
    memo: dict[object, object] = {}
    finite = uv[:-5]
    for offset in ((0.0, 0.0), (0.125, 0.0), (-0.375, 0.0), (0.0, 0.25), (0.0, -1.5)):
        shifted = finite + np.array(offset)
        expect = np.array([_naive_sample(tex, float(u), float(v)) for u, v in shifted])
        np.testing.assert_array_equal(sample(tex, shifted, memo=memo), expect)
    assert set(memo) == {"u", "v"}


@pytest.mark.parametrize("size", [1, 3, 4, 7, 16])
def test_address_modes_match_integer_arithmetic(size: int) -> None:
    index = np.concatenate([np.arange(-5 * size, 5 * size), [-(2**52), 2**52, -(2**52) + 3]])
    for mode in ("wrap", "clamp", "mirror", "border"):
        got, inside = address(index.astype(np.int64), size, mode)
        want = [_naive_address(int(i), size, mode) for i in index]
        np.testing.assert_array_equal(got, [g for g, _ in want])
        if mode == "border":
            assert inside is not None
            np.testing.assert_array_equal(inside, [k for _, k in want])


def test_unorm8_matches_clamp_round() -> None:
    from toolchain.engines.ref.sampling import unorm8

    rng = np.random.default_rng(5)
    c = np.concatenate(
        [
            rng.normal(0.5, 0.7, 100_000),
            np.arange(256) / 255.0,
            (np.arange(256) + 0.5) / 255.0,
            [np.nan, np.inf, -np.inf, -0.0, 1e308, -1e308],
        ]
    )
    want = np.rint(np.clip(np.nan_to_num(c, nan=0.0), 0.0, 1.0) * 255.0).astype(np.uint8)
    np.testing.assert_array_equal(unorm8(c), want)
