# Spec: periodic (tileable) Perlin gradient noise, K. Perlin "Improving Noise"
# (2002) quintic fade, summed as fractional Brownian motion; PNG (ISO/IEC
# 15948) written without tIME/tEXt chunks so the bytes are reproducible.
"""The lantern's paper texture: Paint.NET "Clouds" + "Pencil sketch", in NumPy.

Everything comes from one ``numpy.random.Generator(PCG64(seed))``, so the same
``(size, seed)`` gives the same bytes (on one platform: libm's exp/sin may
differ by an ulp elsewhere, which can flip a rare rounding).  The picture tiles
seamlessly: the noise lattice is periodic over the image and the strokes wrap
around, because the lantern's UVs repeat the texture (address mode wrap).
Strokes lean towards one direction, which keeps the image asymmetric so that a
flipped or transposed upload is visible in a render.
"""

from __future__ import annotations

import os

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
U8Array = npt.NDArray[np.uint8]

# Warm off-white paper and a slightly cool graphite, linear 0..1 sRGB values.
_PAPER = np.array([0.965, 0.935, 0.870])
_GRAPHITE = np.array([0.58, 0.56, 0.55])


def _fade(t: FloatArray) -> FloatArray:
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


def gradient_noise(rng: np.random.Generator, size: int, cells: int) -> FloatArray:
    """One octave of Perlin noise on a ``cells`` x ``cells`` lattice spanning the
    image; the lattice index wraps, so the result tiles.  Roughly in [-0.7, 0.7]."""
    angle = rng.uniform(0.0, 2.0 * np.pi, size=(cells, cells))
    gx, gy = np.cos(angle), np.sin(angle)
    coord = (np.arange(size) + 0.5) * (cells / size)
    i0 = np.floor(coord).astype(np.int64)
    f = coord - i0
    i0 %= cells
    i1 = (i0 + 1) % cells
    fx, fy = f[None, :], f[:, None]  # columns are x, rows are y

    def corner(
        iy: npt.NDArray[np.int64], ix: npt.NDArray[np.int64], dy: float, dx: float
    ) -> FloatArray:
        g_x = gx[iy[:, None], ix[None, :]]
        g_y = gy[iy[:, None], ix[None, :]]
        result: FloatArray = g_x * (fx - dx) + g_y * (fy - dy)
        return result

    sx, sy = _fade(fx), _fade(fy)
    top = corner(i0, i0, 0.0, 0.0) * (1 - sx) + corner(i0, i1, 0.0, 1.0) * sx
    bottom = corner(i1, i0, 1.0, 0.0) * (1 - sx) + corner(i1, i1, 1.0, 1.0) * sx
    result: FloatArray = top * (1 - sy) + bottom * sy
    return result


def clouds(
    rng: np.random.Generator, size: int, base_cells: int = 4, persistence: float = 0.5
) -> FloatArray:
    """Fractal sum of periodic octaves (like Paint.NET Clouds), scaled to [0, 1]."""
    total = np.zeros((size, size))
    amplitude = 1.0
    cells = base_cells
    while cells <= min(size, 128):
        total += amplitude * gradient_noise(rng, size, cells)
        amplitude *= persistence
        cells *= 2
    lo, hi = float(total.min()), float(total.max())
    result: FloatArray = (total - lo) / (hi - lo) if hi > lo else np.zeros_like(total)
    return result


def pencil_strokes(rng: np.random.Generator, size: int, density: float = 1.0) -> FloatArray:
    """Accumulated darkness (size, size) of short thin strokes, wrapped around
    the edges.  Most strokes follow one hand direction, the rest are random."""
    scale = size / 256.0
    count = int(round(700 * density * scale * scale))
    lean = rng.uniform(0.0, np.pi)  # the sketching hand's direction
    random_dir = rng.random(count) < 0.3
    angle = np.where(
        random_dir, rng.uniform(0.0, np.pi, count), lean + rng.normal(0.0, 0.25, count)
    )
    length = rng.uniform(5.0, 26.0, count) * scale
    half_width = rng.uniform(0.3, 0.8, count) * max(scale, 1.0) ** 0.5
    strength = rng.uniform(0.08, 0.45, count)
    cx = rng.uniform(0.0, size, count)
    cy = rng.uniform(0.0, size, count)

    radius = int(np.ceil(26.0 * scale / 2 + 2))
    offs = np.arange(-radius, radius + 1)
    grid_x, grid_y = np.meshgrid(offs, offs)  # the window each stroke is drawn in
    ox, oy = grid_x.ravel(), grid_y.ravel()
    darkness = np.zeros(size * size)
    chunk = max(1, 4_000_000 // ox.size)  # bounds the temporaries at large sizes
    for start in range(0, count, chunk):
        s = slice(start, start + chunk)
        px = np.floor(cx[s])[:, None] + ox[None, :]
        py = np.floor(cy[s])[:, None] + oy[None, :]
        dx = px + 0.5 - cx[s][:, None]
        dy = py + 0.5 - cy[s][:, None]
        ux, uy = np.cos(angle[s])[:, None], np.sin(angle[s])[:, None]
        along = dx * ux + dy * uy
        across = np.abs(-dx * uy + dy * ux)
        half_len = length[s][:, None] / 2
        t = np.clip(along / half_len, -1.0, 1.0)
        # Distance to the segment, anti-aliased over one pixel.
        dist = np.hypot(across, np.maximum(np.abs(along) - half_len, 0.0))
        ink = np.clip(half_width[s][:, None] + 0.5 - dist, 0.0, 1.0)
        # Pencil pressure tapers towards both ends.
        ink *= np.sqrt(1.0 - t * t) * strength[s][:, None]
        flat = (np.mod(py, size) * size + np.mod(px, size)).astype(np.int64)
        darkness += np.bincount(flat.ravel(), weights=ink.ravel(), minlength=size * size)
    result: FloatArray = darkness.reshape(size, size)
    return result


def paper_texture(size: int = 256, seed: int = 7) -> U8Array:
    """Tileable, deterministic, asymmetric paper: (size, size, 4) uint8 RGBA, alpha 255."""
    if size < 8:
        raise ValueError(f"size must be at least 8, got {size}")
    rng = np.random.default_rng(seed)
    cloud = clouds(rng, size)
    strokes = 1.0 - np.exp(-pencil_strokes(rng, size))  # saturating graphite
    grain = rng.normal(0.0, 0.012, (size, size))  # per-pixel tooth of the paper
    tone = (0.90 + 0.10 * cloud + grain)[:, :, None] * _PAPER
    rgb = tone * (1.0 - strokes[:, :, None]) + _GRAPHITE * tone * strokes[:, :, None]
    out = np.empty((size, size, 4), dtype=np.uint8)
    out[:, :, :3] = np.clip(np.rint(rgb * 255.0), 0, 255).astype(np.uint8)
    out[:, :, 3] = 255
    return out


def write_png(path: str | os.PathLike[str], rgba: npt.ArrayLike) -> None:
    """Write (H, W, 4) uint8 RGBA as a PNG with no metadata (reproducible bytes)."""
    from PIL import Image

    data = np.ascontiguousarray(rgba)
    if data.ndim != 3 or data.shape[2] != 4 or data.dtype != np.uint8:
        raise ValueError(f"rgba must be (H, W, 4) uint8, got {data.shape} {data.dtype}")
    # Pillow adds no tIME/tEXt chunk unless asked; zlib at a fixed level is
    # deterministic, so equal pixels give equal bytes.
    Image.fromarray(data).save(path, format="PNG", compress_level=9)
