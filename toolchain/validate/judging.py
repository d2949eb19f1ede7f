"""Judging the rendered cases, in forked worker processes.

FLIP and PNG encoding dominate a run's judging time, so the cases are judged
in parallel: the parent sets ``_CONTEXT`` (the references, the frames, the
tolerance), forks the workers, which read it, and clears it afterwards.  A
task is one backend case of one scene; cases of a scene whose frames are the
same bytes are judged once (the default suite renders 42 distinct pictures in
108 cases), and each case gets that verdict under its own image names.
"""

from __future__ import annotations

import copy
import hashlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from toolchain.compare.judge import judge
from toolchain.compare.tolerance import Tolerance
from toolchain.engines.base import RenderPass
from toolchain.report.images import error_mask, heatmap, png_bytes
from toolchain.scenes.loader import Scene

FULL_SCALE_LSB = 16.0  # the difference image's white


@dataclass(frozen=True)
class JudgeTask:
    scene: Scene
    case: str  # "gl330", "gl120", "vk"
    sub_texel_bits: int | None  # the device's, when it reports them
    frames: tuple[Any, Any]  # the two renders (uint8 (H, W, 4)): determinism is judged too


@dataclass(frozen=True)
class Judging:
    """What every task is judged with, by scene name."""

    tasks: list[JudgeTask]
    refs: dict[str, Any]  # the reference Frame
    edges: dict[str, Any]  # post-processed scenes: the scene pass's primitive map
    alternatives: dict[str, list[Any]]  # the stability run's references
    jobs: dict[str, list[RenderPass]]
    tolerance: Tolerance
    # The LOD band's references (mip-mapped scenes; compare/tolerance.py).
    bands: dict[str, list[Any]] = field(default_factory=dict)


@dataclass(frozen=True)
class Verdict:
    update: dict[str, Any]  # the case's entry in the report: status, reasons, metrics, images
    images: dict[str, bytes]  # report-relative path -> PNG
    band: npt.NDArray[np.bool_]  # the edge band (for the cross-backend comparison)


_CONTEXT: Judging | None = None  # read by forked workers; set only while judging


def chain_gain(scene: Scene) -> float:
    """How much the render-texture chain after the scene amplifies a rounding difference."""
    if scene.bloom is None:
        return 0.0
    return float(scene.bloom["bloom_intensity"] / (1.0 - scene.bloom["threshold"]))


def triangles(job: list[RenderPass]) -> npt.NDArray[np.int64]:
    """Vertex indices of every primitive id of the pass whose edges are judged
    (the scene pass), unique across its draws (as the reference numbers them)."""
    first = job[0]
    out, base = [], 0
    for d in first.draws:
        out.append(np.asarray(d.indices, dtype=np.int64).reshape(-1, 3) + base)
        base += max(len(v) for v in d.vertices.values()) if d.vertices else 0
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


@dataclass(frozen=True)
class _Judged:
    """One judgement with its pictures, before it is named for a case."""

    update: dict[str, Any]  # status, reasons, metrics
    pngs: dict[str, bytes]  # "frame", "diff", "mask"
    band: npt.NDArray[np.bool_]


def _judge_one(index: int) -> _Judged:
    c = _CONTEXT
    assert c is not None, "judging context not set"
    task = c.tasks[index]
    s = task.scene
    first, second = task.frames
    ref = c.refs[s.name]
    j = judge(
        ref.rgba,
        c.edges.get(s.name, ref.primitive),
        s.clear_color,
        first,
        second,
        c.tolerance,
        task.sub_texel_bits,
        check_registration=s.name not in c.edges,
        triangles=triangles(c.jobs[s.name]),
        chain_gain=chain_gain(s),
        alternatives=c.alternatives.get(s.name),
        bands=c.bands.get(s.name),
    )
    pngs = {
        "frame": png_bytes(first),
        "diff": png_bytes(heatmap(j.diff, FULL_SCALE_LSB)),
        "mask": png_bytes(error_mask(j.over, j.band, ref.coverage)),
    }
    update = {
        "status": j.status,
        "reasons": j.reasons,
        "metrics": j.metrics,
        "max_abs_error": j.metrics["max_abs_error"],
        "mean_abs_error": j.metrics["mean_abs_error"],
    }
    return _Judged(update, pngs, j.band)


def _verdict(task: JudgeTask, judged: _Judged) -> Verdict:
    base = f"images/{task.scene.name}/{task.case}"
    names = {"frame": f"{base}.png", "diff": f"{base}-diff.png", "mask": f"{base}-mask.png"}
    update = {**copy.deepcopy(judged.update), "images": names}
    return Verdict(update, {names[k]: data for k, data in judged.pngs.items()}, judged.band)


def _same_inputs(task: JudgeTask) -> tuple[object, ...]:
    """What a judgement depends on besides its scene's shared inputs: cases of one
    scene whose two frames are the same bytes (backends often render identical
    pictures: gl330 and gl120, vk and vk450) get one judgement."""
    digests = tuple(
        None if f is None else (f.shape, str(f.dtype), hashlib.sha256(f.tobytes()).digest())
        for f in task.frames
    )
    return (task.scene.name, task.sub_texel_bits, digests)


def judge_all(context: Judging) -> dict[tuple[str, str], Verdict]:
    """Every task's verdict, by (scene, case)."""
    import multiprocessing as mp
    import os
    from concurrent.futures import ProcessPoolExecutor

    from toolchain.validate import executor

    global _CONTEXT
    _CONTEXT = context
    first_of: dict[tuple[object, ...], int] = {}
    for i, t in enumerate(context.tasks):
        first_of.setdefault(_same_inputs(t), i)
    unique = sorted(set(first_of.values()))
    try:
        workers = min(len(unique), os.cpu_count() or 1)
        if workers <= 1:
            results = [_judge_one(i) for i in unique]
        else:
            with ProcessPoolExecutor(
                max_workers=workers,
                mp_context=mp.get_context("fork"),
                initializer=executor.ignore_interrupts,
            ) as pool:
                results = list(pool.map(_judge_one, unique))
    finally:
        _CONTEXT = None
    judged = dict(zip(unique, results, strict=True))
    return {
        (t.scene.name, t.case): _verdict(t, judged[first_of[_same_inputs(t)]])
        for t in context.tasks
    }
