"""Verdicts: PASS / WARN / FAIL for one backend's frame against the reference.

All checking lives here; engines only draw (see ``toolchain.engines.base``).
Metrics reported per case: max and mean absolute error (LSB, all pixels and
outside the edge band), RMSE, PSNR, FLIP mean (NVIDIA's ꟻLIP through
``flip-evaluator``), the number of pixels over T, coverage IoU and centroid
shift, and whether two renders were bit-identical.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from toolchain.compare.tolerance import Tolerance

F64 = npt.NDArray[np.float64]
DEFAULT = Tolerance()


@dataclass
class Judgement:
    status: str  # "pass" | "warn" | "fail"
    reasons: list[str]
    metrics: dict[str, Any]
    diff: F64  # (H, W) max abs error per pixel, LSB
    over: npt.NDArray[np.bool_]  # pixels over T (outside band) or inadmissible in band
    band: npt.NDArray[np.bool_]
    tolerance: F64 = field(repr=False, default_factory=lambda: np.zeros((0, 0)))


def _neighbourhood(a: npt.NDArray[Any], reduce: str) -> npt.NDArray[Any]:
    """3×3 max or min with edge replication, per channel if 3-D.  Separable: a
    pass along each row, then one down each column (exact, and a fraction of the
    time of reducing a stack of nine shifted copies)."""
    op = np.maximum if reduce == "max" else np.minimum
    pad = [(1, 1), (1, 1)] + [(0, 0)] * (a.ndim - 2)
    p = np.pad(a, pad, mode="edge")
    h, w = a.shape[:2]
    rows = op(op(p[:, :w], p[:, 1 : w + 1]), p[:, 2 : w + 2])
    out: npt.NDArray[Any] = op(op(rows[:h], rows[1 : h + 1]), rows[2 : h + 2])
    return out


def reference_u8_float(ref: F64) -> F64:
    """The reference on the UNORM8 scale; NaN is 0, as a GPU stores NaN to UNORM
    (Vulkan "Conversion from Floating-Point to Normalized Fixed-Point")."""
    return np.clip(np.nan_to_num(ref, nan=0.0), 0.0, 1.0) * 255.0


def edge_band(
    primitive: npt.NDArray[Any], triangles: npt.NDArray[Any] | None = None
) -> npt.NDArray[np.bool_]:
    """Pixels next to a discontinuity: a neighbour (3×3) shows another primitive.

    With ``triangles`` (the vertex indices of every primitive id, (T, 3)), two
    primitives that share a vertex are one continuous surface (the attributes
    agree along the shared edge), so their border is not a discontinuity: only
    silhouettes, occlusions and seams where the mesh duplicates vertices (a
    cube's faces, a UV seam) are.  Without it, every primitive border counts."""
    if triangles is None:
        hi = _neighbourhood(primitive, "max")
        lo = _neighbourhood(primitive, "min")
        return np.asarray(hi != lo)
    h, w = primitive.shape
    pad = np.pad(primitive, 1, mode="edge")
    tris = np.asarray(triangles)
    band = np.zeros((h, w), dtype=bool)
    for dy in range(3):
        for dx in range(3):
            if dy == 1 and dx == 1:
                continue
            q = pad[dy : dy + h, dx : dx + w]
            differ = q != primitive
            ys, xs = np.nonzero(differ)
            a, b = primitive[ys, xs], q[ys, xs]
            both = (a >= 0) & (b >= 0)
            shared = np.zeros(a.shape, dtype=bool)
            if both.any():
                ta, tb = tris[a[both]], tris[b[both]]
                shared[both] = (ta[:, :, None] == tb[:, None, :]).any(axis=(1, 2))
            hit = ~shared
            band[ys[hit], xs[hit]] = True
    return band


def tolerance_map(
    ref8: F64,
    tol: Tolerance,
    sub_texel_bits: int | None = None,
    chain_gain: float = 0.0,
    around: tuple[F64, F64] | None = None,
) -> F64:
    """T per pixel and channel; ``around`` is ref8's 3×3 (max, min) when the caller has it."""
    bits = sub_texel_bits if sub_texel_bits is not None else tol.sub_texel_bits
    hi, lo = (
        around if around is not None else (_neighbourhood(ref8, "max"), _neighbourhood(ref8, "min"))
    )
    contrast = hi - lo
    extra = tol.pass_lsb * chain_gain
    t = tol.base_lsb + extra + contrast * (2.0**-bits) * tol.texel_gain
    return np.asarray(np.minimum(tol.cap_lsb + extra, t))


def coverage_of(frame: npt.NDArray[Any], clear: tuple[float, ...]) -> npt.NDArray[np.bool_]:
    """Pixels of a picture (UNORM8 values, integer or the reference's float) that
    differ from the clear colour by more than half a step."""
    clear8 = np.round(np.clip(np.asarray(clear), 0, 1) * 255.0)
    return np.asarray(np.any(np.abs(frame.astype(np.float64) - clear8) > 0.5, axis=-1))


def registration(a: npt.NDArray[np.bool_], b: npt.NDArray[np.bool_]) -> tuple[float, float]:
    """Coverage IoU and centroid distance (pixels) between two masks."""
    union = np.logical_or(a, b).sum()
    iou = float(np.logical_and(a, b).sum() / union) if union else 1.0
    if not a.any() or not b.any():
        return iou, 0.0 if a.any() == b.any() else math.inf
    ya, xa = np.nonzero(a)
    yb, xb = np.nonzero(b)
    return iou, float(math.hypot(ya.mean() - yb.mean(), xa.mean() - xb.mean()))


def flip_mean(ref8: F64, out: npt.NDArray[np.uint8]) -> float | None:
    try:
        import flip_evaluator
    except ImportError:
        return None
    r = np.ascontiguousarray(ref8[..., :3] / 255.0, dtype=np.float32)
    t = np.ascontiguousarray(out[..., :3].astype(np.float32) / 255.0)
    _, mean, _ = flip_evaluator.evaluate(r, t, "LDR", applyMagma=False)
    return float(mean)


def judge(
    ref: F64,
    primitive: npt.NDArray[Any],
    clear: tuple[float, ...],
    out: npt.NDArray[np.uint8],
    again: npt.NDArray[np.uint8] | None,
    tol: Tolerance = DEFAULT,
    sub_texel_bits: int | None = None,
    check_registration: bool = True,
    chain_gain: float = 0.0,
    triangles: npt.NDArray[Any] | None = None,
    alternatives: list[F64] | None = None,
    bands: list[F64] | None = None,
) -> Judgement:
    """Judge ``out`` (and its repeat ``again``) against the float64 reference.

    ``primitive`` is the reference's per-pixel primitive map (−1 background)
    that defines coverage and the edge band.  ``check_registration`` is off
    for post-processed frames, where every pixel is drawn and glow covers the
    background, so coverage cannot be read back from the picture; the pixel
    test still sees a flip or shift there through the textured faces.
    ``chain_gain`` is the gain of the render-texture chain behind the frame
    (0 for a single pass; see ``tolerance``).  ``triangles`` lets the edge
    band skip borders inside one continuous mesh (see ``edge_band``).
    ``alternatives`` are the stability run's references (see ``tolerance``):
    where one differs from ``ref`` by more than ``tol.unstable_lsb`` the pixel
    is unstable and is judged against the nearest of them.  ``bands`` are the
    LOD band's references (the LOD moved by -delta and +delta): where they
    differ from ``ref`` by more than ``tol.unstable_lsb`` any value between the
    lowest and highest of the three (per channel) is admissible."""
    ref8 = reference_u8_float(ref)
    o = out.astype(np.float64)
    err = np.abs(o - ref8)
    ref_hi, ref_lo = _neighbourhood(ref8, "max"), _neighbourhood(ref8, "min")
    t_map = tolerance_map(ref8, tol, sub_texel_bits, chain_gain, (ref_hi, ref_lo))
    unstable = np.zeros(ref8.shape[:2], dtype=bool)
    alts8 = []
    for alt in alternatives or []:
        alt8 = reference_u8_float(alt)
        moved = np.any(np.abs(alt8 - ref8) > tol.unstable_lsb, axis=-1)
        unstable |= moved
        err = np.where(moved[..., None], np.minimum(err, np.abs(o - alt8)), err)
        alts8.append((alt8, moved))
    lod_band = np.zeros(ref8.shape[:2], dtype=bool)
    if bands:
        lo, hi = ref8, ref8
        for alt in bands:
            alt8 = reference_u8_float(alt)
            lod_band |= np.any(np.abs(alt8 - ref8) > tol.unstable_lsb, axis=-1)
            lo, hi = np.minimum(lo, alt8), np.maximum(hi, alt8)
        outside = np.maximum(np.maximum(lo - o, o - hi), 0.0)
        err = np.where(lod_band[..., None], np.minimum(err, outside), err)
    band = edge_band(primitive, triangles)
    interior = ~band
    over_interior = np.any(err > t_map, axis=-1) & interior
    # In the band: admissible if within T of any reference value around it.
    t_hi = _neighbourhood(t_map, "max")
    lo = ref_lo - t_hi
    hi = ref_hi + t_hi
    clear8 = np.clip(np.asarray(clear), 0, 1) * 255.0
    inside = np.all((o >= lo) & (o <= hi), axis=-1)
    # An unstable pixel in the band may show what a stability run's reference shows
    # around it, as it may outside the band (err above).
    for alt8, moved in alts8:
        near = _neighbourhood(moved, "max")
        if near.any():
            alt_in = np.all(
                (o >= _neighbourhood(alt8, "min") - t_hi)
                & (o <= _neighbourhood(alt8, "max") + t_hi),
                axis=-1,
            )
            inside |= near & alt_in
    is_clear = np.all(np.abs(o - clear8) <= t_map, axis=-1)
    bad_band = band & ~(inside | is_clear)
    diff = err.max(axis=-1)
    covered = primitive >= 0
    n_cov = int(covered.sum())
    # what the reference picture shows against what the backend's does (tolerance.py)
    iou, shift = registration(coverage_of(ref8, clear), coverage_of(out, clear))
    mse = float((err**2).mean())
    n_over = int(over_interior.sum())
    n_band_bad = int(bad_band.sum())
    metrics: dict[str, Any] = {
        "max_abs_error": round(float(err.max()), 3),
        "max_abs_error_interior": round(float(err[interior].max()) if interior.any() else 0.0, 3),
        "mean_abs_error": round(float(err.mean()), 4),
        "rmse": round(math.sqrt(mse), 4),
        "psnr": round(10 * math.log10(255.0**2 / mse), 2) if mse > 0 else None,
        "flip_mean": None,
        "pixels_over_tolerance": n_over,
        "band_pixels_inadmissible": n_band_bad,
        "edge_band_pixels": int(band.sum()),
        "unstable_pixels": int(unstable.sum()),
        "lod_band_pixels": int(lod_band.sum()),
        "covered_pixels": n_cov,
        "coverage_iou": round(iou, 5) if check_registration else None,
        "centroid_shift_px": (round(shift, 4) if math.isfinite(shift) else None)
        if check_registration
        else None,
        "tolerance_lsb": [round(float(t_map.min()), 3), round(float(t_map.max()), 3)],
        "deterministic": None if again is None else bool(np.array_equal(out, again)),
    }
    flip = flip_mean(ref8, out)
    metrics["flip_mean"] = round(flip, 5) if flip is not None else None
    reasons: list[str] = []
    fail = False
    allowance = int(tol.warn_fraction * max(n_cov, 1))
    gross = float(err[interior].max()) if interior.any() else 0.0
    if n_over > allowance or gross > tol.gross_lsb:
        fail = True
        reasons.append(
            f"{n_over} pixel(s) outside the edge band exceed the tolerance (max {gross:.1f} LSB; "
            f"allowed {allowance} pixel(s) and nothing over {tol.gross_lsb:g} LSB)"
        )
    elif n_over:
        reasons.append(
            f"{n_over} pixel(s) outside the edge band exceed the tolerance (max {gross:.1f} LSB)"
        )
    if n_band_bad > allowance:
        fail = True
        reasons.append(f"{n_band_bad} edge-band pixel(s) match no neighbouring reference value")
    elif n_band_bad:
        reasons.append(f"{n_band_bad} edge-band pixel(s) match no neighbouring reference value")
    if check_registration and (
        iou < tol.min_iou or not math.isfinite(shift) or shift > tol.max_centroid_shift
    ):
        fail = True
        reasons.append(
            f"coverage does not register: IoU {iou:.4f} (min {tol.min_iou}), centroid shift "
            f"{shift:.3f} px (max {tol.max_centroid_shift})"
        )
    if again is not None and not metrics["deterministic"]:
        fail = True
        reasons.append("two renders of the same draw differ")
    status = "fail" if fail else "warn" if reasons else "pass"
    return Judgement(status, reasons, metrics, diff, over_interior | bad_band, band, t_map)


def cross(
    a: npt.NDArray[np.uint8],
    b: npt.NDArray[np.uint8],
    band: npt.NDArray[np.bool_],
    tol: Tolerance = DEFAULT,
) -> dict[str, Any]:
    """Backend against backend: how many pixels are bit-identical, and the largest difference."""
    d = np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=-1)
    interior = ~band
    limit = 2 * tol.base_lsb
    worst = int(d[interior].max()) if interior.any() else 0
    return {
        "bit_identical_fraction": round(float((d == 0).mean()), 6),
        "max_abs_difference": int(d.max()),
        "max_abs_difference_interior": worst,
        "status": "pass" if worst <= limit else "warn",
    }
