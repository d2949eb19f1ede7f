"""The procedural paper texture: deterministic, tileable, asymmetric, visible."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from toolchain.scenes.paper import paper_texture, write_png


@pytest.fixture(scope="module")
def paper() -> np.ndarray:
    return paper_texture()


def _lum(img: np.ndarray) -> np.ndarray:
    lum: np.ndarray = img[..., :3].astype(np.float64).mean(axis=-1)
    return lum


def test_shape_dtype_alpha(paper: np.ndarray) -> None:
    assert paper.shape == (256, 256, 4) and paper.dtype == np.uint8
    assert (paper[..., 3] == 255).all()
    assert paper_texture(64).shape == (64, 64, 4)


def test_deterministic_bytes(paper: np.ndarray, tmp_path: Path) -> None:
    again = paper_texture(256, 7)
    assert paper.tobytes() == again.tobytes()
    assert paper_texture(256, 8).tobytes() != paper.tobytes()
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    write_png(a, paper)
    write_png(b, again)
    data = a.read_bytes()
    assert data == b.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"tIME" not in data and b"tEXt" not in data
    from PIL import Image

    with Image.open(a) as im:
        np.testing.assert_array_equal(np.asarray(im), paper)


def _seam_and_interior(lum: np.ndarray, axis: int) -> tuple[float, np.ndarray]:
    """Mean |difference| across the wrap-around seam, and for every interior pair."""
    a = lum if axis == 0 else lum.T
    return float(np.abs(a[0] - a[-1]).mean()), np.abs(np.diff(a, axis=0)).mean(axis=1)


@pytest.mark.parametrize("seed", [7, 1, 2])
def test_tiles_seamlessly(seed: int) -> None:
    lum = _lum(paper_texture(128 if seed != 7 else 256, seed))
    for axis in (0, 1):
        # The seam must look like just another pair of neighbouring rows/columns.
        seam, interior = _seam_and_interior(lum, axis)
        assert seam <= interior.max(), axis
        assert seam < 1.5 * np.median(interior), axis
    # The low-frequency clouds continue across the edge too (blocks of 8 rows).
    n = lum.shape[0] // 8
    blocks = lum.reshape(n, 8, -1).mean(axis=1)
    assert np.abs(blocks[0] - blocks[-1]).mean() < 1.5 * np.abs(np.diff(blocks, axis=0)).mean()


def test_seam_check_detects_a_seam() -> None:
    # Control: a crop of a larger texture does not tile, and the check sees it.
    lum = _lum(paper_texture(300, 7))[:256, :256]
    seams = [_seam_and_interior(lum, axis) for axis in (0, 1)]
    assert any(seam > interior.max() for seam, interior in seams)


def test_asymmetric(paper: np.ndarray) -> None:
    lum = _lum(paper)
    for name, other in [
        ("flipud", lum[::-1]),
        ("fliplr", lum[:, ::-1]),
        ("transpose", lum.T),
        ("rot180", lum[::-1, ::-1]),
    ]:
        # Uncorrelated with its mirror images, unlike a symmetric pattern.
        corr = np.corrcoef(lum.ravel(), other.ravel())[0, 1]
        assert corr < 0.5, name


def test_warm_and_contrasty(paper: np.ndarray) -> None:
    rgb = paper[..., :3].astype(np.float64)
    r, g, b = rgb[..., 0].mean(), rgb[..., 1].mean(), rgb[..., 2].mean()
    assert r > g > b  # warm
    lum = _lum(paper)
    assert 190 < lum.mean() < 240  # off-white
    assert 4 < lum.std() < 30  # visible texture, still paper
    assert np.percentile(lum, 99) - np.percentile(lum, 1) > 25
