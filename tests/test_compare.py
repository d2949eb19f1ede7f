"""The comparison's own rules, on hand-made images."""

from __future__ import annotations

import numpy as np

from toolchain.compare.judge import edge_band, judge


def _quad_ids(h: int = 6, w: int = 6) -> np.ndarray:
    """Two triangles split along the diagonal, background around them."""
    ids = np.full((h, w), -1, dtype=np.int32)
    for y in range(1, h - 1):
        for x in range(1, w - 1):
            ids[y, x] = 0 if x >= y else 1
    return ids


def test_edge_band_skips_borders_inside_one_connected_mesh() -> None:
    ids = _quad_ids()
    connected = np.array([[0, 1, 2], [0, 2, 3]])  # share the diagonal's vertices
    separate = np.array([[0, 1, 2], [3, 4, 5]])  # same shape, duplicated vertices (a seam)
    plain = edge_band(ids)
    inner = (ids[1:-1, 1:-1] >= 0).all()
    assert inner
    # The silhouette is a band either way; the diagonal only when the triangles are not connected.
    assert edge_band(ids, separate).sum() == plain.sum()
    band = edge_band(ids, connected)
    assert band.sum() < plain.sum()
    assert not band[2, 3] and plain[2, 3]  # a pixel next to the diagonal, away from the silhouette
    assert band[0, 0] and band[1, 1]  # the silhouette stays


def test_judge_fails_a_seam_mistake_outside_the_band() -> None:
    ids = _quad_ids()
    ref = np.zeros((6, 6, 4))
    ref[ids >= 0] = 0.5
    out = np.round(np.clip(ref, 0, 1) * 255).astype(np.uint8)
    assert judge(ref, ids, (0.0, 0.0, 0.0, 0.0), out, out.copy()).status == "pass"
    bad = out.copy()
    bad[2, 2] = 200  # a pixel on the diagonal of a continuous surface
    j = judge(
        ref, ids, (0.0, 0.0, 0.0, 0.0), bad, bad.copy(), triangles=np.array([[0, 1, 2], [0, 2, 3]])
    )
    assert j.status == "fail"


def _neighbourhood_by_stack(a: np.ndarray, reduce: str) -> np.ndarray:
    """The 3×3 max/min written the plain way: reduce nine shifted copies."""
    p = np.pad(a, [(1, 1), (1, 1)] + [(0, 0)] * (a.ndim - 2), mode="edge")
    h, w = a.shape[:2]
    stack = [p[dy : dy + h, dx : dx + w] for dy in range(3) for dx in range(3)]
    return np.max(stack, axis=0) if reduce == "max" else np.min(stack, axis=0)


def test_separable_neighbourhood_equals_the_plain_one() -> None:
    from toolchain.compare.judge import _neighbourhood

    rng = np.random.default_rng(3)
    for shape in [(1, 1), (1, 7), (5, 1), (9, 13), (12, 10, 4)]:
        a = rng.random(shape) * 255
        a.flat[rng.integers(a.size)] = np.nan  # NaN spreads the same way in both
        for reduce in ("max", "min"):
            got, want = _neighbourhood(a, reduce), _neighbourhood_by_stack(a, reduce)
            assert np.array_equal(got, want, equal_nan=True), (shape, reduce)
    ids = rng.integers(-1, 40, (17, 23))
    assert np.array_equal(_neighbourhood(ids, "max"), _neighbourhood_by_stack(ids, "max"))


def _soft_disc(shift: int = 0) -> np.ndarray:
    """A disc of fading alpha blended over black, as a float reference picture."""
    y, x = np.mgrid[0:32, 0:32]
    a = np.clip(1.0 - np.hypot(x - 16 - shift, y - 16) / 9.0, 0.0, 1.0)
    return np.stack([a, a * 0.5, a * 0.25, np.ones_like(a)], axis=-1)


def test_registration_reads_the_pictures_not_the_quads_coverage() -> None:
    ref = _soft_disc()
    quad = np.zeros((32, 32), dtype=np.int32)  # the sprite's two triangles cover everything
    quad[np.tri(32, dtype=bool)] = 1
    out = np.round(ref * 255).astype(np.uint8)
    same = judge(ref, quad, (0, 0, 0, 1), out, out)
    assert same.status == "pass" and same.metrics["coverage_iou"] == 1.0
    moved = np.round(_soft_disc(shift=1) * 255).astype(np.uint8)
    shifted = judge(ref, quad, (0, 0, 0, 1), moved, moved)
    assert shifted.status == "fail"
    assert any("register" in r for r in shifted.reasons), shifted.reasons


def test_an_unstable_band_pixel_may_show_the_stability_runs_value() -> None:
    """A point-sampled texel border on a primitive edge: under a 1/256 px shift the
    pixel flips to the next texel (an unstable pixel). In the edge band it may show
    what the stability run's reference shows around it, as it may outside."""
    ids = _quad_ids(8, 8)
    ref = np.zeros((8, 8, 4))
    ref[..., 3] = 1.0
    ref[ids >= 0, 0] = 0.2
    alt = ref.copy()
    alt[3, 3, 0] = 0.7  # the stability run's value at a band pixel on the diagonal
    out = np.round(ref * 255).astype(np.uint8)
    out[3, 3, 0] = round(0.7 * 255)
    band = edge_band(ids)
    assert band[3, 3]
    alone = judge(ref, ids, (0, 0, 0, 1), out, out)
    assert alone.metrics["band_pixels_inadmissible"] == 1  # without the stability run: wrong
    stable = judge(ref, ids, (0, 0, 0, 1), out, out, alternatives=[alt])
    assert stable.metrics["band_pixels_inadmissible"] == 0
    other = out.copy()
    other[3, 3, 0] = 255  # beyond every value either reference shows around it
    assert (
        judge(ref, ids, (0, 0, 0, 1), other, other, alternatives=[alt]).metrics[
            "band_pixels_inadmissible"
        ]
        == 1
    )
