"""judge_all: cases of a scene with the same frames are judged once, and every
case still gets the verdict the judge gives its own frames, under its own names."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from tests.conftest import REPO
from toolchain.compare.tolerance import Tolerance
from toolchain.engines.base import Frame, RenderPass
from toolchain.scenes.loader import load_scene
from toolchain.validate import judging
from toolchain.validate.judging import JudgeTask, Judging, judge_all


@pytest.fixture(autouse=True)
def _in_this_process(monkeypatch: pytest.MonkeyPatch) -> None:
    # Judged here, not in forked workers: this process has run FLIP's threads, and a
    # fork after that may inherit a held lock (validate forks before any judging).
    monkeypatch.setattr("os.cpu_count", lambda: 1)


def _context(frames: dict[str, tuple[Any, Any]]) -> Judging:
    scene = load_scene(REPO / "hlsl" / "scenes" / "lamp_face.toml")
    rng = np.random.default_rng(5)
    h, w = 24, 32
    rgba = rng.random((h, w, 4))
    primitive = np.where(rng.random((h, w)) < 0.8, 0, -1)
    ref = Frame(rgba, coverage=primitive >= 0, primitive=primitive)
    tasks = [JudgeTask(scene, case, 8, f) for case, f in frames.items()]
    job = [RenderPass("frame", w, h, scene.clear_color, [])]
    return Judging(tasks, {scene.name: ref}, {}, {}, {scene.name: job}, Tolerance())


def _frames() -> dict[str, tuple[Any, Any]]:
    rng = np.random.default_rng(6)
    a = rng.integers(0, 256, (24, 32, 4), dtype=np.uint8)
    b = a.copy()
    b[3, 4] ^= 0x40  # another picture
    return {"gl330": (a, a.copy()), "gl120": (a.copy(), a.copy()), "vk": (b, b), "vk450": (a, b)}


def test_identical_frames_are_judged_once(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[int] = []
    real = judging._judge_one

    def counting(index: int) -> Any:
        calls.append(index)
        return real(index)

    monkeypatch.setattr(judging, "_judge_one", counting)
    verdicts = judge_all(_context(_frames()))
    # gl330 and gl120 render the same two frames; vk and vk450 differ from them
    assert sorted(calls) == [0, 2, 3]
    assert set(verdicts) == {("lamp-face", c) for c in ("gl330", "gl120", "vk", "vk450")}


def test_every_case_gets_its_own_verdict_under_its_own_names() -> None:
    frames = _frames()
    together = judge_all(_context(frames))
    for case, f in frames.items():
        alone = judge_all(_context({case: f}))[("lamp-face", case)]
        got = together[("lamp-face", case)]
        assert got.update == alone.update and got.images == alone.images
        assert np.array_equal(got.band, alone.band)
        assert got.update["images"]["frame"] == f"images/lamp-face/{case}.png"
        assert set(got.images) == set(got.update["images"].values())
    vk450 = together[("lamp-face", "vk450")].update
    assert vk450["status"] == "fail" and vk450["metrics"]["deterministic"] is False
