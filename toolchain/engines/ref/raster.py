# Spec: Vulkan 1.3 "Polygon Rasterization" (edge functions, top-left rule of
# D3D10 / GL / Vulkan "Rasterization" coverage), "Primitive Clipping" (near and
# far planes), "Controlling the Viewport" and "Interpolation" (perspective
# barycentrics for attributes, screen-space barycentrics for depth).
"""Triangle rasterisation in float64, the way a conformant GPU does it.

Coordinate chain (D3D/XNA conventions, see ``toolchain.engines.base``)::

    clip (x, y, z, w)  ->  NDC (x/w, y/w, z/w), z_ndc in [0, 1] (D3D depth)
    window: x_w = (x_ndc + 1)/2 * W,  y_w = (1 - y_ndc)/2 * H

Window space is y-down: row 0 is the top of the picture (clip y = +1).  Pixel
centres are at ``(col + 0.5, row + 0.5)``.  Window positions are snapped to
``subpixel_bits`` fractional bits (8, as D3D10 requires and llvmpipe/lavapipe
use) before coverage and interpolation, so ties on edges are exact ties.

Coverage.  Per edge ``a -> b`` the edge function is
``E(p) = (x_b - x_a)(p_y - y_a) - (y_b - y_a)(p_x - x_a)``; each is multiplied by
the sign of the triangle's area so that the interior is ``E > 0`` for either
winding (no culling: both windings are drawn).  Written ``E = A (p_x - x_a) +
B (p_y - y_a)``, ``(A, B)`` is the edge's inward normal, and in y-down window
space:

* a *left* edge has the interior to its right: ``A > 0``;
* a *top* edge is exactly horizontal with the interior below it (larger y):
  ``A == 0 and B > 0``.

A pixel centre is covered when every edge has ``E > 0``, or ``E == 0`` on a top
or left edge.  Two triangles sharing an edge have opposite inward normals, so
exactly one of them owns the centres on it: no gaps, no double coverage.

Clipping.  Triangles are clipped against the near (``z >= 0``) and far
(``z <= w``) planes in clip space (Sutherland-Hodgman, then a fan), as GPUs do;
that also guarantees ``w > 0`` after clipping.  The side planes are not clipped:
the viewport scissor gives the same pixels (a guard band; like hardware, a
vertex absurdly far outside loses precision).  A clipped vertex whose ``w`` is
still not positive (only a degenerate projection does that) raises ValueError.

Depth is ``z_ndc`` interpolated linearly in screen space, clamped to [0, 1]
(the viewport depth range) and tested LESS against a buffer cleared to 1.0;
triangles are drawn in order, so on equal depth the first drawn stays.
Varyings are interpolated perspective-correctly (screen barycentrics divided by
each vertex's w, renormalised).  Only the winning fragment of each pixel is
kept (deferred: the pixel function runs once per covered pixel afterwards,
which is the same picture as shading every fragment since nothing blends).

Each triangle is evaluated vectorised over its clipped bounding box only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]

SUBPIXEL_BITS = 8


@dataclass(frozen=True)
class Raster:
    """What the rasteriser leaves for the pixel stage.

    The per-fragment arrays (``rows``, ``cols``, ``barycentric``, ``varyings``,
    ``fragment_depth``) are in row-major pixel order (``np.nonzero(coverage)``).
    """

    width: int
    height: int
    coverage: BoolArray  # (H, W)
    primitive: npt.NDArray[np.int32]  # (H, W), index of the winning triangle, -1 background
    depth: FloatArray  # (H, W), 1.0 where nothing was drawn
    rows: IntArray  # (P,)
    cols: IntArray  # (P,)
    # Perspective-correct weights of the primitive's three vertices (P, 3).
    barycentric: FloatArray
    varyings: dict[str, FloatArray]  # name -> (P, k)

    @property
    def fragment_depth(self) -> FloatArray:
        return self.depth[self.rows, self.cols]


def to_window(clip: npt.ArrayLike, width: int, height: int) -> FloatArray:
    """Clip (N, 4) -> window (N, 3): x_w, y_w (y down, pixels) and z_ndc."""
    c = np.asarray(clip, dtype=np.float64)
    w = c[:, 3]
    x_ndc = c[:, 0] / w
    y_ndc = c[:, 1] / w
    z_ndc = c[:, 2] / w
    return np.stack(
        [(x_ndc + 1.0) * 0.5 * width, (1.0 - y_ndc) * 0.5 * height, z_ndc],
        axis=1,
    )


def snap(x: FloatArray, subpixel_bits: int | None) -> FloatArray:
    """Round window coordinates to the rasteriser's fixed-point grid."""
    if subpixel_bits is None:
        return x
    scale = float(1 << subpixel_bits)
    return np.rint(x * scale) / scale


@dataclass(frozen=True)
class _Covered:
    flat: IntArray  # covered pixels as row * width + col, row-major
    lam: FloatArray  # (n, 3) screen-space barycentrics of the triangle's vertices


def _is_top_left(a: float, b: float) -> bool:
    # (a, b) is the inward normal in y-down window space; see module docstring.
    return a > 0.0 or (a == 0.0 and b > 0.0)


def _cover(xs: FloatArray, ys: FloatArray, width: int, height: int) -> _Covered | None:
    """Pixel centres covered by one triangle (window coords already snapped)."""
    x0, x1, x2 = float(xs[0]), float(xs[1]), float(xs[2])
    y0, y1, y2 = float(ys[0]), float(ys[1]), float(ys[2])
    area2 = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0)
    if area2 == 0.0 or not math.isfinite(area2):
        return None  # degenerate: covers nothing (GPUs agree)
    # Pixel-centre bounding box, clipped to the viewport.
    c0 = max(math.ceil(min(x0, x1, x2) - 0.5), 0)
    c1 = min(math.floor(max(x0, x1, x2) - 0.5), width - 1)
    r0 = max(math.ceil(min(y0, y1, y2) - 0.5), 0)
    r1 = min(math.floor(max(y0, y1, y2) - 0.5), height - 1)
    if c0 > c1 or r0 > r1:
        return None
    px = np.arange(c0, c1 + 1, dtype=np.float64) + 0.5
    py = np.arange(r0, r1 + 1, dtype=np.float64) + 0.5
    s = 1.0 if area2 > 0.0 else -1.0
    verts = ((x0, y0), (x1, y1), (x2, y2))
    edges = []
    mask: BoolArray | None = None
    for k in range(3):
        # Edge k is opposite vertex k, from vertex k+1 to vertex k+2, so its
        # function is vertex k's (unnormalised) barycentric coordinate.
        xa, ya = verts[(k + 1) % 3]
        xb, yb = verts[(k + 2) % 3]
        a = -s * (yb - ya)
        b = s * (xb - xa)
        # Exact in float64: snapped coordinates have few significant bits.
        e = (a * (px - xa))[None, :] + (b * (py - ya))[:, None]
        inside = e >= 0.0 if _is_top_left(a, b) else e > 0.0
        mask = inside if mask is None else mask & inside
        edges.append(e)
    assert mask is not None
    local = np.flatnonzero(mask)
    if local.size == 0:
        return None
    lam = np.empty((local.size, 3))
    for k, e in enumerate(edges):
        lam[:, k] = e.ravel()[local]
    lam /= abs(area2)
    # Flat indices into the whole (H, W) image: cheaper than 2-D fancy indexing.
    box_w = c1 - c0 + 1
    flat = (local // box_w + r0) * width + (local % box_w + c0)
    return _Covered(flat=flat, lam=lam)


def coverage(
    window_xy: npt.ArrayLike,
    width: int,
    height: int,
    subpixel_bits: int | None = SUBPIXEL_BITS,
) -> BoolArray:
    """Coverage (H, W) of one triangle given its window positions (3, 2).

    No depth test; for tests and debugging of the fill rule.
    """
    xy = snap(np.asarray(window_xy, dtype=np.float64).reshape(3, 2), subpixel_bits)
    out = np.zeros((height, width), dtype=bool)
    cov = _cover(xy[:, 0], xy[:, 1], width, height)
    if cov is not None:
        out.ravel()[cov.flat] = True
    return out


def _near_distance(p: FloatArray) -> float:
    return float(p[2])  # D3D near plane: z >= 0


def _far_distance(p: FloatArray) -> float:
    return float(p[3] - p[2])  # far plane: z <= w


def clip_triangle(clip: FloatArray) -> list[tuple[FloatArray, FloatArray]]:
    """Clip one triangle (3, 4) against 0 <= z <= w.

    Returns a fan of sub-triangles as ``(positions (3, 4), weights (3, 3))``:
    row k of ``weights`` expresses sub-vertex k as a combination of the
    original three vertices (clip space is where attributes are linear).
    """
    d_near = clip[:, 2]
    d_far = clip[:, 3] - clip[:, 2]
    if (d_near >= 0.0).all() and (d_far >= 0.0).all():
        return [(clip, np.eye(3))]
    poly = [(clip[k], np.eye(3)[k]) for k in range(3)]
    for plane in (_near_distance, _far_distance):
        out: list[tuple[FloatArray, FloatArray]] = []
        n = len(poly)
        for k in range(n):
            pa, wa = poly[k]
            pb, wb = poly[(k + 1) % n]
            da, db = plane(pa), plane(pb)
            if da >= 0.0:
                out.append((pa, wa))
            if (da >= 0.0) != (db >= 0.0):
                t = da / (da - db)
                out.append((pa + t * (pb - pa), wa + t * (wb - wa)))
        poly = out
        if len(poly) < 3:
            return []
    return [
        (
            np.stack([poly[0][0], poly[k][0], poly[k + 1][0]]),
            np.stack([poly[0][1], poly[k][1], poly[k + 1][1]]),
        )
        for k in range(1, len(poly) - 1)
    ]


def rasterize(
    clip: npt.ArrayLike,
    varyings: dict[str, Any],
    indices: npt.ArrayLike,
    width: int,
    height: int,
    *,
    subpixel_bits: int | None = SUBPIXEL_BITS,
) -> Raster:
    """Rasterise indexed triangles and interpolate ``varyings`` for the winners.

    ``clip`` is (N, 4) clip-space positions, ``varyings`` name -> (N, k) per
    vertex, ``indices`` (T, 3) vertex indices; triangles draw in order.
    """
    pos = np.asarray(clip, dtype=np.float64)
    if pos.ndim != 2 or pos.shape[1] != 4:
        raise ValueError(f"clip positions must be (N, 4), got {pos.shape}")
    if not np.isfinite(pos).all():
        raise ValueError("clip positions contain NaN or infinity")
    n_vertices = pos.shape[0]
    tris = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    if tris.size and (tris.min() < 0 or tris.max() >= n_vertices):
        raise ValueError(f"indices out of range for {n_vertices} vertices")
    per_vertex = {name: np.asarray(v, dtype=np.float64) for name, v in varyings.items()}
    for name, v in per_vertex.items():
        if v.ndim == 1:
            per_vertex[name] = v = v[:, None]
        if v.shape[0] != n_vertices:
            raise ValueError(f"varying {name!r} has {v.shape[0]} rows, expected {n_vertices}")

    n_pixels = width * height
    depth = np.ones(n_pixels, dtype=np.float64)
    primitive = np.full(n_pixels, -1, dtype=np.int32)
    bary = np.zeros((n_pixels, 3), dtype=np.float64)

    for t in range(tris.shape[0]):
        for sub_clip, weights in clip_triangle(pos[tris[t]]):
            w = sub_clip[:, 3]
            if (w <= 0.0).any():
                raise ValueError(
                    f"triangle {t}: w <= 0 after near/far clipping (degenerate projection)"
                )
            win = to_window(sub_clip, width, height)
            xy = snap(win[:, :2], subpixel_bits)
            cov = _cover(xy[:, 0], xy[:, 1], width, height)
            if cov is None:
                continue
            # Depth: screen-space linear, clamped to the [0, 1] depth range.
            z = np.clip(cov.lam @ win[:, 2], 0.0, 1.0)
            passed = z < depth[cov.flat]
            if not passed.any():
                continue
            flat = cov.flat[passed]
            # Perspective-correct: divide by w, renormalise, then express the
            # weights on the original vertices (clip-space linear maps).
            pw = cov.lam[passed] / w[None, :]
            pw /= pw.sum(axis=1, keepdims=True)
            depth[flat] = z[passed]
            primitive[flat] = t
            bary[flat] = pw @ weights

    covered_flat = np.flatnonzero(primitive >= 0)
    prim = primitive[covered_flat]
    weights_p = bary[covered_flat]
    corner = tris[prim]
    # All varyings side by side: one gather per corner instead of one per varying.
    out: dict[str, FloatArray] = {}
    if per_vertex:
        table = np.concatenate(list(per_vertex.values()), axis=1)
        acc = weights_p[:, 0:1] * table[corner[:, 0]]
        acc += weights_p[:, 1:2] * table[corner[:, 1]]
        acc += weights_p[:, 2:3] * table[corner[:, 2]]
        start = 0
        for name, v in per_vertex.items():
            out[name] = acc[:, start : start + v.shape[1]]
            start += v.shape[1]
    rows, cols = np.divmod(covered_flat, width)
    return Raster(
        width=width,
        height=height,
        coverage=(primitive >= 0).reshape(height, width),
        primitive=primitive.reshape(height, width),
        depth=depth.reshape(height, width),
        rows=rows,
        cols=cols,
        barycentric=weights_p,
        varyings=out,
    )
