"""`lantern guide` and the README's "Drawing the outputs in your engine".

The README's generated sections must equal what the code prints (set
LANTERN_UPDATE_GOLDEN=1 to write them anew), the schema reference must name
every key a real manifest has, the per-effect layout must agree with the
GLSL the build wrote, and the README's moderngl example is run as it stands:
its picture must be the one `lantern validate` renders and judges for the
same scene, and it must stop being that picture when the example gets a
convention wrong.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from tests.conftest import REPO, clean_env, run_cli
from toolchain import guide
from toolchain.build.model import Manifest

README = REPO / "README.md"


def _manifest() -> Manifest:
    return Manifest.from_json(json.loads((REPO / "generated" / "manifest.json").read_text()))


@pytest.mark.parametrize("name", sorted(guide.SECTIONS))
def test_readme_sections_are_what_the_code_prints(name: str) -> None:
    text = README.read_text(encoding="utf-8")
    if os.environ.get("LANTERN_UPDATE_GOLDEN"):
        README.write_text(guide.write_readme_section(text, name), encoding="utf-8")
        text = README.read_text(encoding="utf-8")
    section = guide.readme_section(text, name)
    assert section is not None, f"README.md lacks the markers of the {name!r} section"
    assert section == guide.SECTIONS[name](), (
        f"README.md's {name!r} section differs from `lantern guide`: "
        "rerun with LANTERN_UPDATE_GOLDEN=1 and review the diff"
    )


def test_cli_prints_the_sections() -> None:
    general = run_cli(["guide"], REPO)
    assert general.returncode == 0, general.stderr
    assert general.stdout == guide.general()
    scenes = run_cli(["guide", "--scenes"], REPO)
    assert scenes.returncode == 0, scenes.stderr
    assert scenes.stdout == guide.scene_schema()
    assert "``[[" not in scenes.stdout and "(`[[objects]]` tables" in scenes.stdout
    assert 'kind = "cube"' in scenes.stdout


def _keys(value: Any, path: str, out: set[str]) -> None:
    """Every object key of a JSON document as a schema path: list items and map
    entries (effect names, dialect ids...) are one level without a name."""
    if isinstance(value, dict):
        for k, v in value.items():
            _keys(v, f"{path}.{k}", out)
            out.add(f"{path}.{k}")
    elif isinstance(value, list):
        for v in value:
            _keys(v, path, out)


def test_schema_reference_names_every_key_of_a_real_manifest() -> None:
    doc = json.loads((REPO / "generated" / "manifest.json").read_text())
    reference = guide.schema_reference()
    named = set(re.findall(r"`(\w+)`", reference))
    # free-form JSON (kept as read) and maps keyed by data (effect names, dialect ids)
    free_form = {"conventions", "annotations", "select"}
    keyed = {"tools", "files", "stages", "dialects", "effects", "skipped_dialects"}
    missing = []
    for top, value in doc.items():
        seen: set[str] = set()
        _keys(value, top, seen)
        for path in seen:
            parts = path.split(".")
            cut = next((i for i, p in enumerate(parts) if p in free_form), len(parts))
            keys = [
                p for i, p in enumerate(parts[: cut + 1]) if i == 0 or parts[i - 1] not in keyed
            ]
            missing += [k for k in keys if k not in named]
    assert top in named
    assert not sorted(set(missing)), f"keys of manifest.json the guide does not describe: {missing}"


def test_schema_reference_has_no_python_leftovers() -> None:
    text = guide.general()
    assert "None" not in text and "()" not in text and "``" not in text
    assert "Sampler(name" not in text  # a class without a docstring shows no generated signature


def test_effect_layout_agrees_with_the_flattened_glsl() -> None:
    """lightPower and lightBrightness are read in the pixel stage: the ES 100 GLSL
    must read them exactly where `lantern guide lamp` says they are."""
    manifest = _manifest()
    text = guide.effect(manifest, "lamp")
    frag = (REPO / "generated/lamp/Lamp/P0/frag.100es.glsl").read_text()
    for name in ("lightPower", "lightBrightness"):
        row = next(line for line in text.splitlines() if line.startswith(f"| `{name}`"))
        register = re.search(r"`(Globals\[\d+\]\.[xyzw])`", row)
        assert register is not None, row
        assert register.group(1) in frag, (name, register.group(1))
    assert "| POSITION0 | 0 | `a_POSITION0` | float3 |" in text
    assert "| `smp0` | `smp0` | s0 | 1 | paperTexture |" in text


def test_effect_guide_errors() -> None:
    unknown = run_cli(["guide", "nope"], REPO)
    assert unknown.returncode == 2
    assert "has no effect 'nope'" in unknown.stderr and "lamp" in unknown.stderr
    assert "Traceback" not in unknown.stderr
    missing = run_cli(["guide", "lamp", "--generated", str(REPO / "hlsl")], REPO)
    assert (
        missing.returncode == 2
        and "manifest.json not found: run `lantern build` first" in missing.stderr
    )
    both = run_cli(["guide", "lamp", "--scenes"], REPO)
    assert both.returncode == 2 and "not both" in both.stderr
    ok = run_cli(["guide", "lamp"], REPO)
    assert ok.returncode == 0 and ok.stdout == guide.effect(_manifest(), "lamp")


# -- the README's example ----------------------------------------------------------------

# The README's example drawn as a scene: the same parameters and the same quad.
EXAMPLE_SCENE = """\
name = "guide-example"
effect = "lamp.fx"
technique = "Lamp"
reference = "auto"
size = [96, 96]
clear_color = [0.0, 0.0, 0.0, 1.0]

[geometry]
kind = "quad"

[uniforms]
world = [[0.8, 0, 0, 0], [0, 0.8, 0, 0], [0, 0, 1, 0], [0.1, -0.05, 0, 1]]
viewProjection = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
worldLightPos = [0.05, 0.0, 1.2]
cameraPos = [0.0, 0.0, -1.0]
lightPower = 1.5
lightBrightness = 0.35
lightColor = [0.93, 0.61, 0.27, 1.0]
lampColor = [0.83, 0.31, 0.17, 1.0]

[textures]
paperTexture = { file = "paper.png" }
"""


def _example() -> str:
    text = README.read_text(encoding="utf-8")
    m = re.search(r"<!-- example: draw_lamp.py -->\n```python\n(.*?)```", text, re.S)
    assert m is not None, "README.md has no draw_lamp.py example"
    return m.group(1)


def _run_example(code: str, folder: Path, name: str) -> np.ndarray:
    script = folder / f"{name}.py"
    script.write_text(code)
    out = folder / f"{name}.png"
    proc = subprocess.run(
        [sys.executable, str(script), str(REPO / "generated"), str(folder / "paper.png"), str(out)],
        capture_output=True,
        text=True,
        env=clean_env(),
        timeout=120,
        check=False,
    )
    if proc.returncode != 0 and "EGL" in proc.stderr and "rror" in proc.stderr:
        pytest.skip(f"no EGL context here: {proc.stderr[-300:]}")
    assert proc.returncode == 0, proc.stderr
    # RGB: the report's pictures are shown opaque (alpha is judged in its numbers)
    return np.asarray(Image.open(out).convert("RGB"), dtype=np.int16)


@pytest.fixture(scope="module")
def judged(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    """The example's scene validated by lantern on gl, with the paper texture it reads."""
    from toolchain.validate.draw import _paper

    folder = tmp_path_factory.mktemp("guide-example")
    Image.fromarray(_paper(64, 7)).save(folder / "paper.png")
    (folder / "example.toml").write_text(EXAMPLE_SCENE)
    report = folder / "report"
    proc = run_cli(
        [
            "validate",
            "--scene-file",
            str(folder / "example.toml"),
            "--backends",
            "gl",
            "--report",
            str(report),
        ],  # fmt: skip
        REPO,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return folder, json.loads((report / "report.json").read_text())


def test_readme_example_draws_what_lantern_validates(judged: tuple[Path, dict[str, Any]]) -> None:
    folder, doc = judged
    cases = {c["backend"]: c["status"] for c in doc["cases"] if c["scene"] == "guide-example"}
    assert cases.get("gl330") == "pass", cases
    drawn = _run_example(_example(), folder, "example")
    images = folder / "report" / "images" / "guide-example"
    gl330 = np.asarray(Image.open(images / "gl330.png").convert("RGB"), dtype=np.int16)
    reference = np.asarray(Image.open(images / "reference.png").convert("RGB"), dtype=np.int16)
    assert drawn.shape == gl330.shape == (96, 96, 3)
    # the same GLSL on the same driver: the same picture, to the bit
    assert np.array_equal(drawn, gl330), int(np.abs(drawn - gl330).max())
    lit = drawn.sum(axis=2) > 0
    assert 0.5 < lit.mean() < 0.8  # the quad, scaled to 0.8 and moved: not the whole frame
    assert int(np.abs(drawn - reference)[lit].max()) <= 3  # and what the reference computes


@pytest.mark.parametrize(
    ("what", "old", "new"),
    [
        ("matrices uploaded as rows", "        data = data.T\n", "        pass\n"),
        ("no D3D9 pixel offset", '"lantern_pixel_offset", (1 / W, -1 / H, 0, 0)',
         '"lantern_pixel_offset", (0, 0, 0, 0)'),
        ("read-back not turned over", ".reshape(H, W, 4)[::-1]", ".reshape(H, W, 4)"),
    ],
)  # fmt: skip
def test_readme_example_with_a_wrong_convention_differs(
    judged: tuple[Path, dict[str, Any]], what: str, old: str, new: str
) -> None:
    folder, _ = judged
    code = _example()
    assert old in code, f"the example no longer has {old!r}"
    drawn = _run_example(code.replace(old, new), folder, "wrong")
    gl330 = np.asarray(
        Image.open(folder / "report/images/guide-example/gl330.png").convert("RGB"), np.int16
    )
    assert int(np.abs(drawn - gl330).max()) > 8, what
