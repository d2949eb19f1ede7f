"""Report pictures: frames, amplified difference heatmaps and error masks, as PNG."""

from __future__ import annotations

import io

import numpy as np
import numpy.typing as npt


def png_bytes(rgba: npt.NDArray[np.uint8]) -> bytes:
    """PNG without metadata chunks, so a rerun writes the same bytes."""
    from PIL import Image

    # Opaque on the page: alpha is judged in the numbers, not the picture.
    img = np.array(rgba, dtype=np.uint8, copy=True)
    if img.shape[-1] == 4:
        img[..., 3] = 255
    buf = io.BytesIO()
    Image.fromarray(img, "RGBA").save(buf, format="PNG", optimize=False, compress_level=1)
    return buf.getvalue()


def heatmap(diff: npt.NDArray[np.float64], full_scale: float) -> npt.NDArray[np.uint8]:
    """|error| in LSB → black (0) … red … yellow … white (≥ full_scale)."""
    t = np.clip(diff / full_scale, 0.0, 1.0)
    r = np.clip(t * 3.0, 0, 1)
    g = np.clip(t * 3.0 - 1.0, 0, 1)
    b = np.clip(t * 3.0 - 2.0, 0, 1)
    out = np.stack([r, g, b, np.ones_like(t)], axis=-1)
    return np.asarray(np.round(out * 255), dtype=np.uint8)


def error_mask(
    over: npt.NDArray[np.bool_], band: npt.NDArray[np.bool_], covered: npt.NDArray[np.bool_]
) -> npt.NDArray[np.uint8]:
    """Dark: background; grey: covered and within tolerance; blue: edge band; red: failing pixels."""
    out = np.zeros((*over.shape, 4), dtype=np.uint8)
    out[..., 3] = 255
    out[covered] = (90, 90, 90, 255)
    out[band] = (40, 90, 200, 255)
    out[over] = (255, 40, 40, 255)
    return out
