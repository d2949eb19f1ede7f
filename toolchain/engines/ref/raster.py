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

Implementation (``Rasterizer``; ``rasterize`` is one draw into a fresh one).
Every step that decides a pixel is written so that it gives exactly the bits of
the plain per-triangle formulation above, only faster:

* The set-up (clip tests, window transform, snapping, areas, bounding boxes,
  edge coefficients) is vectorised over all triangles of a draw; the same
  float64 operations per element as one triangle at a time.
* Each triangle is evaluated on 2-D slices of its pixel-centre bounding box:
  edge functions as ``A (p_x - x_a)`` per column plus ``B (p_y - y_a)`` per
  row.  A large box is cut into strips of rows, each narrowed to the columns
  the triangle can reach in it (computed with a one-pixel margin; the edge
  functions still decide every pixel).
* Depth is ``lam @ z_ndc`` with ``lam = E / |area|`` in an (n, 3) array: that
  matmul (a BLAS gemv) is what decides depth ties, so it is kept exactly,
  including NumPy's different path for a triangle that covers one pixel only.
* The depth test runs per triangle on its slice of the pass's depth buffer; a
  pixel keeps only the winning triangle's id, depth and its ``lam``.  A strip
  whose nearest possible depth cannot beat anything in the buffer there is
  skipped (a bound with a 1e-12 margin, used only where edge functions are
  exact).  The draws of a pass share the buffer: a sequential LESS test keeps
  the first fragment of the smallest depth, whichever draw it is in.
* Perspective-correct weights and varyings are computed once per pixel at the
  end, from the kept ``lam``, only for the pixels a draw finally owns.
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

# Target size of one strip of a large triangle's bounding box (pixels): a
# strip's scratch arrays then stay in the CPU caches.
_STRIP_PIXELS = 16384
# Below this window-coordinate magnitude (pixels) snapped edge functions and
# areas are exact in float64 (8 fractional bits: products need < 53 bits), so
# the column ranges of strips and the depth bound are safe.
_EXACT_LIMIT = float(2**16)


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


def _is_top_left(a: FloatArray, b: FloatArray) -> BoolArray:
    # (a, b) is the inward normal in y-down window space; see module docstring.
    result: BoolArray = (a > 0.0) | ((a == 0.0) & (b > 0.0))
    return result


@dataclass(frozen=True)
class _Edges:
    """The triangles of a draw that can cover a pixel, ready for scanning.

    Row ``i`` is triangle ``keep[i]`` of the arrays given to ``_edges``.  Edge
    ``k`` is opposite vertex ``k``, from vertex ``k+1`` to vertex ``k+2``, so its
    function is vertex ``k``'s (unnormalised) barycentric coordinate.
    """

    keep: IntArray  # (S,) rows of the input that survive (area != 0, box not empty)
    x: FloatArray  # (S, 3) snapped window x of the vertices
    y: FloatArray  # (S, 3)
    xa: FloatArray  # (S, 3) start of edge k: vertex k+1
    ya: FloatArray  # (S, 3)
    a: FloatArray  # (S, 3) inward normal of edge k (times the area's sign)
    b: FloatArray  # (S, 3)
    top_left: BoolArray  # (S, 3) whether edge k owns the centres on it
    abs_area: FloatArray  # (S,) |twice the signed area|
    box: npt.NDArray[np.int64]  # (S, 4) pixel-centre bounding box c0, c1, r0, r1 (inclusive)
    exact: BoolArray  # (S,) every coordinate below _EXACT_LIMIT


def _edges(x: FloatArray, y: FloatArray, width: int, height: int) -> _Edges:
    """Vectorised triangle set-up on snapped window coordinates (S, 3) each."""
    x0, x1, x2 = x[:, 0], x[:, 1], x[:, 2]
    y0, y1, y2 = y[:, 0], y[:, 1], y[:, 2]
    with np.errstate(all="ignore"):  # inf/NaN areas are rejected just below
        area2 = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0)
        ok = (area2 != 0.0) & np.isfinite(area2)  # degenerate: covers nothing
        # Pixel-centre bounding box, clipped to the viewport.
        c0 = np.maximum(np.ceil(np.minimum(np.minimum(x0, x1), x2) - 0.5), 0.0)
        c1 = np.minimum(np.floor(np.maximum(np.maximum(x0, x1), x2) - 0.5), width - 1.0)
        r0 = np.maximum(np.ceil(np.minimum(np.minimum(y0, y1), y2) - 0.5), 0.0)
        r1 = np.minimum(np.floor(np.maximum(np.maximum(y0, y1), y2) - 0.5), height - 1.0)
        ok &= (c0 <= c1) & (r0 <= r1)
    keep = np.flatnonzero(ok)
    x, y, area2 = x[keep], y[keep], area2[keep]
    box = np.stack([c0[keep], c1[keep], r0[keep], r1[keep]], axis=1).astype(np.int64)
    s = np.where(area2 > 0.0, 1.0, -1.0)[:, None]
    nxt, after = [1, 2, 0], [2, 0, 1]
    xa, ya = x[:, nxt], y[:, nxt]
    a = -s * (y[:, after] - ya)
    b = s * (x[:, after] - xa)
    exact = (np.abs(x).max(axis=1, initial=0.0) < _EXACT_LIMIT) & (
        np.abs(y).max(axis=1, initial=0.0) < _EXACT_LIMIT
    )
    return _Edges(
        keep=keep,
        x=x,
        y=y,
        xa=xa,
        ya=ya,
        a=a,
        b=b,
        top_left=_is_top_left(a, b),
        abs_area=np.abs(area2),
        box=box,
        exact=exact,
    )


def _strips(
    x: list[float], y: list[float], box: list[int], exact: bool
) -> list[tuple[int, int, int, int]]:
    """The bounding box (c0, c1, r0, r1) as strips of rows ``(r0, r1, c0, c1)``,
    each narrowed to the columns the triangle reaches in it (plus one pixel)."""
    c0, c1, r0, r1 = box
    n_cols = c1 - c0 + 1
    rows = max(1, _STRIP_PIXELS // n_cols)
    if r1 - r0 + 1 <= rows:
        return [(r0, r1, c0, c1)]
    if not exact:
        return [(ra, min(ra + rows - 1, r1), c0, c1) for ra in range(r0, r1 + 1, rows)]
    edges = [(x[k], y[k], x[(k + 1) % 3], y[(k + 1) % 3]) for k in range(3)]
    out = []
    for ra in range(r0, r1 + 1, rows):
        rb = min(ra + rows - 1, r1)
        y_lo, y_hi = ra + 0.5, rb + 0.5
        x_lo, x_hi = math.inf, -math.inf
        # The band's part of the (convex) triangle has its x extremes at the
        # ends of the edges' parts inside the band.
        for xa, ya, xb, yb in edges:
            lo, hi = max(y_lo, min(ya, yb)), min(y_hi, max(ya, yb))
            if lo > hi:
                continue
            if ya == yb:
                x_lo, x_hi = min(x_lo, xa, xb), max(x_hi, xa, xb)
                continue
            slope = (xb - xa) / (yb - ya)
            for yy in (lo, hi):
                xx = xa + (yy - ya) * slope
                x_lo, x_hi = min(x_lo, xx), max(x_hi, xx)
        if x_lo > x_hi:
            continue
        ca = max(c0, math.ceil(x_lo - 0.5) - 1)
        cb = min(c1, math.floor(x_hi - 0.5) + 1)
        if ca <= cb:
            out.append((ra, rb, ca, cb))
    return out


class _Scratch:
    """Reusable buffers for one strip (fresh large arrays would page-fault)."""

    def __init__(self, size: int) -> None:
        self.size = size
        self.e = np.empty((3, size))
        self.lam = np.empty((size, 3))
        self.z = np.empty(size)
        self.mask = np.empty(size, dtype=bool)
        self.test = np.empty(size, dtype=bool)


def _inside(
    e: list[FloatArray],
    top_left: list[bool],
    mask: BoolArray,
    tmp: BoolArray,
) -> BoolArray:
    """Coverage from the three edge functions: ``E > 0``, or ``>= 0`` on a top-left edge."""
    for k in range(3):
        op = np.greater_equal if top_left[k] else np.greater
        op(e[k], 0.0, out=mask if k == 0 else tmp)
        if k:
            mask &= tmp
    return mask


def _edge_functions(
    px: FloatArray,
    py: FloatArray,
    a: list[float],
    b: list[float],
    xa: list[float],
    ya: list[float],
    out: FloatArray,
) -> list[FloatArray]:
    """E_k = a_k (p_x - x_a) + b_k (p_y - y_a) on the grid py x px (rows x cols).

    Exact in float64 for snapped coordinates of moderate size (few significant
    bits); in any case the same operations as the per-pixel formula.
    """
    shape = (py.size, px.size)
    n = py.size * px.size
    e = []
    for k in range(3):
        ek = out[k, :n].reshape(shape)
        np.add((a[k] * (px - xa[k]))[None, :], (b[k] * (py - ya[k]))[:, None], out=ek)
        e.append(ek)
    return e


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
    ed = _edges(xy[None, :, 0], xy[None, :, 1], width, height)
    if ed.keep.size == 0:
        return out
    px = np.arange(width, dtype=np.float64) + 0.5
    py = np.arange(height, dtype=np.float64) + 0.5
    scratch = _Scratch(max(_STRIP_PIXELS, width))
    x, y, box = ed.x[0].tolist(), ed.y[0].tolist(), ed.box[0].tolist()
    for ra, rb, ca, cb in _strips(x, y, box, bool(ed.exact[0])):
        n = (rb - ra + 1) * (cb - ca + 1)
        e = _edge_functions(
            px[ca : cb + 1],
            py[ra : rb + 1],
            ed.a[0].tolist(),
            ed.b[0].tolist(),
            ed.xa[0].tolist(),
            ed.ya[0].tolist(),
            scratch.e,
        )
        shape = (rb - ra + 1, cb - ca + 1)
        mask = _inside(
            e,
            ed.top_left[0].tolist(),
            scratch.mask[:n].reshape(shape),
            scratch.test[:n].reshape(shape),
        )
        out[ra : rb + 1, ca : cb + 1] = mask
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


def _check_inputs(
    clip: npt.ArrayLike, varyings: dict[str, Any], indices: npt.ArrayLike
) -> tuple[FloatArray, npt.NDArray[np.int64], dict[str, FloatArray]]:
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
    return pos, tris, per_vertex


def _clip_all(
    corners: FloatArray,
) -> tuple[FloatArray, IntArray, dict[int, FloatArray]]:
    """Near/far clipping of (T, 3, 4) triangles, in drawing order.

    Returns the sub-triangles' positions (S, 3, 4), each one's triangle (S,),
    and the weights of the sub-triangles that were clipped (by row; the others
    are the identity)."""
    n = corners.shape[0]
    z, w = corners[:, :, 2], corners[:, :, 3]
    inside = (z >= 0.0).all(axis=1) & ((w - z) >= 0.0).all(axis=1)
    if inside.all():
        return corners, np.arange(n), {}
    parts: list[FloatArray] = []
    owners: list[IntArray] = []
    weights: dict[int, FloatArray] = {}
    count = start = 0
    for t in [*np.flatnonzero(~inside).tolist(), n]:
        if t > start:  # a run of triangles that need no clipping
            parts.append(corners[start:t])
            owners.append(np.arange(start, t))
            count += t - start
        if t == n:
            break
        for sub, wts in clip_triangle(corners[t]):
            parts.append(sub[None])
            owners.append(np.array([t]))
            weights[count] = wts
            count += 1
        start = t + 1
    if not parts:
        return np.empty((0, 3, 4)), np.empty(0, dtype=np.intp), {}
    return np.concatenate(parts), np.concatenate(owners).astype(np.intp), weights


@dataclass
class _Draw:
    """One draw rasterised into a ``Rasterizer``: its sub-triangles are the ids
    ``base .. base + count - 1`` of the pass."""

    base: int
    count: int
    n_triangles: int
    triangle: IntArray  # (S,) the draw's triangle of each sub-triangle
    w: FloatArray  # (S, 3) clip w of the sub-triangle's vertices
    clipped: dict[int, FloatArray]  # sub-triangle -> weights on the triangle's vertices
    corners: list[FloatArray]  # per corner k: (T, K) varyings of vertex k of each triangle
    names: list[tuple[str, int]]  # varying name and width, in order


class Rasterizer:
    """The depth buffer of one pass and, per pixel, the winning fragment.

    ``draw`` rasterises one draw's triangles in order (LESS against what the
    earlier draws and triangles left); afterwards ``owner``, ``primitive`` and
    ``fragments`` report the winners.
    """

    def __init__(self, width: int, height: int) -> None:
        self.width = width
        self.height = height
        self.depth = np.ones((height, width), dtype=np.float64)
        # Winning sub-triangle (pass-wide id), -1 where nothing was drawn.
        self._winner = np.full((height, width), -1, dtype=np.int32)
        # Screen-space barycentrics E/|area| of the winning fragment, per vertex.
        self._lam = np.empty((3, height, width), dtype=np.float64)
        self._px = np.arange(width, dtype=np.float64) + 0.5
        self._py = np.arange(height, dtype=np.float64) + 0.5
        self._scratch = _Scratch(max(_STRIP_PIXELS, width))
        self._draws: list[_Draw] = []
        self._n_sub = 0

    def draw(
        self,
        clip: npt.ArrayLike,
        varyings: dict[str, Any],
        indices: npt.ArrayLike,
        *,
        subpixel_bits: int | None = SUBPIXEL_BITS,
    ) -> None:
        """Rasterise indexed triangles: ``clip`` (N, 4) clip-space positions,
        ``varyings`` name -> (N, k) per vertex, ``indices`` (T, 3)."""
        pos, tris, per_vertex = _check_inputs(clip, varyings, indices)
        sub_clip, sub_tri, weights = _clip_all(pos[tris])
        sw = sub_clip[:, :, 3]
        bad = (sw <= 0.0).any(axis=1)
        if bad.any():
            t = int(sub_tri[int(np.argmax(bad))])
            raise ValueError(
                f"triangle {t}: w <= 0 after near/far clipping (degenerate projection)"
            )
        win = to_window(sub_clip.reshape(-1, 4), self.width, self.height).reshape(-1, 3, 3)
        xy = snap(win[:, :, :2], subpixel_bits)
        ed = _edges(xy[:, :, 0], xy[:, :, 1], self.width, self.height)
        keep = ed.keep
        # Per-vertex varyings of each triangle corner, side by side.
        names = [(name, v.shape[1]) for name, v in per_vertex.items()]
        if per_vertex:
            table = np.concatenate(list(per_vertex.values()), axis=1)
            corners = [table[tris[:, k]] for k in range(3)]
        else:
            corners = [np.empty((tris.shape[0], 0)) for _ in range(3)]
        position = {int(old): new for new, old in enumerate(keep.tolist())}
        record = _Draw(
            base=self._n_sub,
            count=int(keep.size),
            n_triangles=int(tris.shape[0]),
            triangle=sub_tri[keep],
            w=np.ascontiguousarray(sw[keep]),
            clipped={position[i]: wts for i, wts in weights.items() if i in position},
            corners=corners,
            names=names,
        )
        self._scan(ed, np.ascontiguousarray(win[keep, :, 2]), record.base)
        self._draws.append(record)
        self._n_sub += record.count

    def _scan(self, ed: _Edges, z_ndc: FloatArray, base: int) -> None:
        """Depth-test every sub-triangle, in order, on its slices of the buffers."""
        sc = self._scratch
        depth, winner, lam_buf = self.depth, self._winner, self._lam
        px_all, py_all = self._px, self._py
        boxes = ed.box.tolist()
        xs, ys = ed.x.tolist(), ed.y.tolist()
        a_l, b_l, xa_l, ya_l = ed.a.tolist(), ed.b.tolist(), ed.xa.tolist(), ed.ya.tolist()
        tl_l, exact_l = ed.top_left.tolist(), ed.exact.tolist()
        abs_area = ed.abs_area.tolist()
        # Lowest depth any fragment can get (rounding bound, see the docstring).
        z_floor = (
            np.maximum(z_ndc.min(axis=1), 0.0) - 1e-12 * (1.0 + np.abs(z_ndc).max(axis=1))
        ).tolist()
        for i in range(len(boxes)):
            zv = z_ndc[i]
            gid = base + i
            a, b, xa, ya, tl = a_l[i], b_l[i], xa_l[i], ya_l[i], tl_l[i]
            area = abs_area[i]
            exact = exact_l[i]
            total = 0
            skipped: list[tuple[int, int, int, int]] = []
            single: tuple[int, int, float, int, FloatArray, FloatArray] | None = None
            for ra, rb, ca, cb in _strips(xs[i], ys[i], boxes[i], exact):
                d = depth[ra : rb + 1, ca : cb + 1]
                if exact and z_floor[i] >= d.max():
                    skipped.append((ra, rb, ca, cb))  # nothing here can pass
                    continue
                n_rows, n_cols = rb - ra + 1, cb - ca + 1
                n = n_rows * n_cols
                e = _edge_functions(px_all[ca : cb + 1], py_all[ra : rb + 1], a, b, xa, ya, sc.e)
                shape = (n_rows, n_cols)
                mask = _inside(e, tl, sc.mask[:n].reshape(shape), sc.test[:n].reshape(shape))
                count = int(np.count_nonzero(mask))
                if count == 0:
                    continue
                lam = sc.lam[:n]
                for k in range(3):
                    np.divide(e[k], area, out=e[k])
                np.stack(e, axis=-1, out=lam.reshape(n_rows, n_cols, 3))
                z = np.matmul(lam, zv, out=sc.z[:n])
                np.clip(z, 0.0, 1.0, out=z)
                z2 = z.reshape(n_rows, n_cols)
                test = np.less(z2, d, out=sc.test[:n].reshape(shape))
                test &= mask
                if count == 1 and total == 0:
                    # Remember the pixel: if it stays the triangle's only one,
                    # its depth is redone the way a one-row matmul computes it.
                    at = int(np.flatnonzero(mask)[0])
                    r, c = ra + at // n_cols, ca + at % n_cols
                    single = (
                        r,
                        c,
                        float(depth[r, c]),
                        int(winner[r, c]),
                        lam_buf[:, r, c].copy(),
                        lam[at].copy(),
                    )
                total += count
                np.copyto(d, z2, where=test)
                np.copyto(winner[ra : rb + 1, ca : cb + 1], gid, where=test)
                for k in range(3):
                    np.copyto(lam_buf[k, ra : rb + 1, ca : cb + 1], e[k], where=test)
            if total == 1 and skipped:
                total += self._count(skipped, px_all, py_all, a, b, xa, ya, tl)
            if total == 1 and single is not None:
                r, c, d_old, w_old, lam_old, lam_row = single
                depth[r, c], winner[r, c], lam_buf[:, r, c] = d_old, w_old, lam_old
                z1 = float(np.clip(lam_row[None, :] @ zv, 0.0, 1.0)[0])
                if z1 < d_old:
                    depth[r, c], winner[r, c], lam_buf[:, r, c] = z1, gid, lam_row

    def _count(
        self,
        strips: list[tuple[int, int, int, int]],
        px_all: FloatArray,
        py_all: FloatArray,
        a: list[float],
        b: list[float],
        xa: list[float],
        ya: list[float],
        tl: list[bool],
    ) -> int:
        """Covered pixels in strips that the depth bound skipped."""
        sc = self._scratch
        total = 0
        for ra, rb, ca, cb in strips:
            shape = (rb - ra + 1, cb - ca + 1)
            n = shape[0] * shape[1]
            e = _edge_functions(px_all[ca : cb + 1], py_all[ra : rb + 1], a, b, xa, ya, sc.e)
            mask = _inside(e, tl, sc.mask[:n].reshape(shape), sc.test[:n].reshape(shape))
            total += int(np.count_nonzero(mask))
        return total

    @property
    def draw_count(self) -> int:
        return len(self._draws)

    def _table(self, values: list[npt.NDArray[Any]], dtype: type) -> npt.NDArray[Any]:
        # Pass-wide sub-triangle id -> value, with -1 (background) at the end so
        # that indexing with winner == -1 reads it.
        parts = [np.asarray(v, dtype=dtype) for v in values]
        return np.concatenate([*parts, np.array([-1], dtype=dtype)])

    def owner(self) -> IntArray:
        """(H, W) index of the draw that owns each pixel, -1 for background."""
        table = self._table([np.full(r.count, d) for d, r in enumerate(self._draws)], np.intp)
        result: IntArray = table[self._winner]
        return result

    def primitive(self) -> npt.NDArray[np.int32]:
        """(H, W) winning triangle, numbered across the draws in order, -1 background."""
        first, values = 0, []
        for r in self._draws:
            values.append(r.triangle + first)
            first += r.n_triangles
        result: npt.NDArray[np.int32] = self._table(values, np.int32)[self._winner]
        return result

    def fragments(self, draw: int, flat: IntArray) -> tuple[FloatArray, dict[str, FloatArray]]:
        """Perspective-correct weights (P, 3) on the triangle's vertices and the
        interpolated varyings of draw ``draw`` at pixels ``flat`` (row * width +
        col), which that draw must own."""
        rec = self._draws[draw]
        n_pixels = self.width * self.height
        everything = flat.size == n_pixels  # then flat is every pixel in order
        winner = self._winner.reshape(-1)
        lam_all = self._lam.reshape(3, n_pixels)
        sub = (winner if everything else winner[flat]) - rec.base
        lam = np.empty((flat.size, 3))
        for k in range(3):
            lam[:, k] = lam_all[k] if everything else lam_all[k][flat]
        # Perspective-correct: divide by w, renormalise, then express the
        # weights on the original vertices (clip space is linear).
        pw = lam / rec.w[sub]
        pw /= pw.sum(axis=1, keepdims=True)
        if rec.clipped:
            is_clipped = np.zeros(rec.count + 1, dtype=bool)
            is_clipped[list(rec.clipped)] = True
            at = np.flatnonzero(is_clipped[sub])
            if at.size:
                order = at[np.argsort(sub[at], kind="stable")]
                subs = sub[order]
                cuts = np.flatnonzero(np.diff(subs)) + 1
                for group in np.split(order, cuts):
                    pw[group] = pw[group] @ rec.clipped[int(sub[group[0]])]
        tri = rec.triangle[sub]
        out: dict[str, FloatArray] = {}
        if rec.names:
            c0, c1, c2 = rec.corners
            acc = pw[:, 0:1] * c0[tri]
            acc += pw[:, 1:2] * c1[tri]
            acc += pw[:, 2:3] * c2[tri]
            start = 0
            for name, k in rec.names:
                out[name] = acc[:, start : start + k]
                start += k
        return pw, out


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
    r = Rasterizer(width, height)
    r.draw(clip, varyings, indices, subpixel_bits=subpixel_bits)
    primitive = r.primitive()
    covered = primitive >= 0
    flat = np.flatnonzero(covered)
    bary, out = r.fragments(0, flat)
    rows, cols = np.divmod(flat, width)
    return Raster(
        width=width,
        height=height,
        coverage=covered,
        primitive=primitive,
        depth=r.depth,
        rows=rows,
        cols=cols,
        barycentric=bary,
        varyings=out,
    )
