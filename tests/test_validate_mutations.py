"""The validator catches mistranslations, and never fails a correct one.

Each test injects one realistic translation bug into a copy of generated/
(editing the GLSL the gl engine runs and the GLSL 450 that is recompiled to
the SPIR-V the vk engine runs, or the manifest's sampler states), renders it
with ``lantern validate --generated COPY`` on the real Mesa drivers, and
asserts FAIL for exactly the backends the bug touches.
"""

from __future__ import annotations

import json
import re
import subprocess
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.conftest import DefaultReport
from tests.validate_helpers import ROOT, copy_generated, statuses, validate

PASS_DIR = "lamp/Lamp/P0"
ALL = {"gl330", "gl120", "vk"}

pytestmark = pytest.mark.slow  # a matrix of full validations


def edit(path: Path, old: str, new: str, regex: bool = False) -> None:
    text = path.read_text()
    changed = re.sub(old, new, text) if regex else text.replace(old, new)
    assert changed != text, f"mutation did not apply to {path.name}: {old!r}"
    path.write_text(changed)


def before_last_brace(path: Path, statement: str) -> None:
    text = path.read_text()
    i = text.rstrip().rfind("}")
    path.write_text(text[:i] + f"    {statement}\n" + text[i:])


def respirv(g: Path) -> None:
    """Recompile the (edited) GLSL 450 to the SPIR-V the vk engine runs."""
    for stage in ("vert", "frag"):
        src = g / PASS_DIR / f"{stage}.450.glsl"
        out = g / PASS_DIR / f"{stage}.spv"
        proc = subprocess.run(
            ["glslangValidator", "-V", "--target-env", "vulkan1.1", "-S", stage, "-o", str(out), str(src)],
            capture_output=True, text=True, check=False,
        )  # fmt: skip
        assert proc.returncode == 0, proc.stdout + proc.stderr


def files(g: Path, stage: str, dialects: tuple[str, ...] = ("330", "120", "450")) -> list[Path]:
    return [g / PASS_DIR / f"{stage}.{d}.glsl" for d in dialects]


def y_flip(g: Path) -> None:
    for f in files(g, "vert"):
        before_last_brace(f, "gl_Position.y = -gl_Position.y;")


def transposed_matrix(g: Path) -> None:
    for d in ("330", "450"):
        for stage in ("vert", "frag"):
            edit(g / PASS_DIR / f"{stage}.{d}.glsl", "layout(row_major) mat4 world;", "mat4 world;")
    edit(g / PASS_DIR / "vert.120.glsl", "mat4(Globals[0], Globals[1], Globals[2], Globals[3])",
         "transpose(mat4(Globals[0], Globals[1], Globals[2], Globals[3]))")  # fmt: skip


def missing_saturate(g: Path) -> None:
    for f in files(g, "frag"):
        edit(
            f,
            r"clamp\((pow\(length\(_\d+\), [^)]+\) \* [\w.\[\]]+), 0\.0, 1\.0\)",
            r"(\1)",
            regex=True,
        )


def wrong_light_power_offset(g: Path) -> None:
    # The block members swap places: lightPower is read where lightBrightness lives.
    for d in ("330", "450"):
        for stage in ("vert", "frag"):
            edit(g / PASS_DIR / f"{stage}.{d}.glsl", "    float lightPower;\n    float lightBrightness;\n",
                 "    float lightBrightness;\n    float lightPower;\n")  # fmt: skip
    edit(g / PASS_DIR / "frag.120.glsl", "Globals[9].w", "Globals[10].x")


def _sampler_states(g: Path, **states: str) -> None:
    path = g / "manifest.json"
    doc = json.loads(path.read_text())
    for s in doc["effects"]["lamp"]["samplers"]:
        s["states"].update(states)
    path.write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")


def point_filter(g: Path) -> None:
    _sampler_states(g, min_filter="point", mag_filter="point")


def clamp_not_wrap(g: Path) -> None:
    _sampler_states(g, address_u="clamp", address_v="clamp")


def half_pixel_shift(g: Path) -> None:
    # Half a pixel of a 320x240 target in NDC is 1/320 by 1/240.
    for f in files(g, "vert"):
        before_last_brace(f, "gl_Position.xy += vec2(1.0 / 320.0, 1.0 / 240.0) * gl_Position.w;")


def swapped_varyings(g: Path) -> None:
    # Vulkan links by location: swap two locations in the pixel stage.
    f = g / PASS_DIR / "frag.450.glsl"
    edit(
        f, "layout(location = 1) in vec4 v_TEXCOORD1;", "layout(location = 2) in vec4 v_TEXCOORD1;"
    )
    edit(
        f, "layout(location = 2) in vec3 v_TEXCOORD2;", "layout(location = 1) in vec3 v_TEXCOORD2;"
    )
    # GLSL 330/120 link by name: the pixel stage reads a varying under another
    # name, which Mesa links without an error (the input is then undefined).
    for f in files(g, "frag", ("330", "120")):
        edit(f, "v_TEXCOORD2", "v_TEXCOORD5")


def rb_swap(g: Path) -> None:
    for f in files(g, "frag", ("330", "450")):
        before_last_brace(f, "o_COLOR0 = o_COLOR0.bgra;")
    before_last_brace(g / PASS_DIR / "frag.120.glsl", "gl_FragData[0] = gl_FragData[0].bgra;")


MUTATIONS: list[tuple[str, Callable[[Path], None], list[str]]] = [
    ("y_flip", y_flip, ["lamp-corner"]),
    ("transposed_matrix", transposed_matrix, ["lamp-face"]),
    ("missing_saturate", missing_saturate, ["lamp-saturate"]),
    ("wrong_light_power_offset", wrong_light_power_offset, ["lamp-face"]),
    ("point_filter", point_filter, ["lamp-face"]),
    ("clamp_not_wrap", clamp_not_wrap, ["lamp-wrap"]),
    ("half_pixel_shift", half_pixel_shift, ["lamp-corner"]),
    ("swapped_varyings", swapped_varyings, ["lamp-corner"]),
    ("rb_swap", rb_swap, ["lamp-face"]),
]


@pytest.mark.parametrize(("name", "mutate", "scenes"), MUTATIONS, ids=[m[0] for m in MUTATIONS])
def test_mutation_fails(
    tmp_path: Path, name: str, mutate: Callable[[Path], None], scenes: list[str]
) -> None:
    g = copy_generated(tmp_path / "generated")
    mutate(g)
    respirv(g)
    # gl and vk: the backends whose files the mutations edit (ALL's cases)
    proc, doc = validate(tmp_path / "report", *scenes, "--generated", str(g), "--backends", "gl,vk")
    got = statuses(doc)
    assert proc.returncode == 1, proc.stderr
    for scene in scenes:
        for backend in sorted(ALL):
            assert got[(scene, backend)] == "fail", (
                f"{name}: {scene}/{backend} was {got[(scene, backend)]}"
            )
    # The report says what differs, in numbers.
    junit = (tmp_path / "report" / "junit.xml").read_text()
    assert "max_abs_error=" in junit and "<failure" in junit


def test_recompiled_spirv_alone_still_passes(tmp_path: Path) -> None:
    """Control for the mutations: recompiling the unedited GLSL 450 to SPIR-V is not itself a failure."""
    g = copy_generated(tmp_path / "generated")
    respirv(g)
    proc, doc = validate(tmp_path / "report", "lamp-face", "lamp-corner", "--generated", str(g))
    assert proc.returncode == 0, proc.stderr
    assert set(statuses(doc).values()) == {"pass"}
    assert (
        "differ from the manifest" in proc.stderr
    )  # --generated renders edited files, with a warning


def test_clean_build_passes_run_after_run(tmp_path: Path, default_report: DefaultReport) -> None:
    """No false positives: the committed build passes every scene on every backend,
    run after run (the session's shared run and one of this test's own; each run
    also renders every job twice, and a frame that differs fails it)."""
    proc, doc = validate(tmp_path / "report")
    shared = (default_report.returncode, default_report.stderr, default_report.doc)
    for returncode, stderr, run in (shared, (proc.returncode, proc.stderr, doc)):
        assert returncode == 0, stderr
        got = statuses(run)
        assert got and set(got.values()) == {"pass"}, got
        assert {b for _, b in got} >= ALL  # and the ES and GLSL 450 cases
    metrics = [[c["metrics"]["max_abs_error"] for c in d["cases"]] for d in (shared[2], doc)]
    assert metrics[0] == metrics[1]  # renders are deterministic across runs too
    assert (ROOT / "generated").is_dir()
