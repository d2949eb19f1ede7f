"""The effect corpus (``tests/corpus``) against golden snapshots, hlsl2glslfork style.

The corpus is compiled once per session (``corpus``; xdist workers share one
build through the builder's own lock and freshness check).  For every pass
the snapshots in ``tests/golden/<effect>/<technique>/<pass>/`` hold each
stage's HLSL unit, its SPIR-V as ``spirv-dis`` prints it and the five GLSL
dialects; ``tests/golden/<effect>/manifest.json`` holds the effect's manifest
entry (its ``input_hash`` masked: that changes with any edit of the compiler)
and ``tests/golden/manifest.json`` the rest of the manifest.

``LANTERN_UPDATE_GOLDEN=1 pytest tests/test_compiler_corpus.py`` rewrites the
snapshots; review the change as a git diff.

The golden GLSL is then checked independently of the compiler: glslang
re-validates each dialect at its version (linking the two stages), Mesa links
every 330 pair in a core and every 120 pair in a compatibility context, and
the vertex outputs and fragment inputs of every dialect have the same names
and types.  Some corpus effects are also rendered, to prove what their
snapshots only show (varyings meet by semantic, uninitialised consts are
parameters).
"""

from __future__ import annotations

import difflib
import json
import os
import re
import shutil
import subprocess
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from toolchain.build import builder
from toolchain.compile import spirv
from toolchain.compile.pipeline import DIALECTS
from toolchain.translate.semantics import VARYING_LOCATIONS, components

TESTS = Path(__file__).resolve().parent
CORPUS = TESTS / "corpus"
GOLDEN = TESTS / "golden"
EFFECTS = sorted(p.stem for p in CORPUS.iterdir() if p.is_file() and p.suffix.lower() == ".fx")
UPDATE = os.environ.get("LANTERN_UPDATE_GOLDEN") == "1"
MASKED_HASH = "<masked: changes with every edit of the compiler>"
STAGES = ("vert", "frag")
VERSION_LINE = {
    "330": "#version 330",
    "120": "#version 120",
    "100es": "#version 100",
    "300es": "#version 300 es",
    "450": "#version 450",
}


@dataclass
class CorpusBuild:
    out: Path
    files: dict[str, bytes]  # path under the output folder -> content
    manifest: dict[str, Any]

    def text(self, rel: str) -> str:
        return self.files[rel].decode()

    def entry(self, effect: str) -> dict[str, Any]:
        entry: dict[str, Any] = self.manifest["effects"][effect]
        return entry

    def pass_(self, effect: str, technique: str, name: str) -> dict[str, Any]:
        t = next(t for t in self.entry(effect)["techniques"] if t["name"] == technique)
        found: dict[str, Any] = next(p for p in t["passes"] if p["name"] == name)
        return found


@pytest.fixture(scope="session")
def corpus(tmp_path_factory: pytest.TempPathFactory) -> CorpusBuild:
    base = tmp_path_factory.getbasetemp()
    shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    out = shared / "lantern-corpus-build"
    plan, _ = builder.build(CORPUS, out, os.cpu_count() or 2)
    assert not plan.diagnostics, "\n".join(str(d) for d in plan.diagnostics)
    assert sorted(plan.expected) == sorted(builder.existing_files(out))
    return CorpusBuild(out, dict(plan.expected), json.loads(plan.expected["manifest.json"]))


def disassemble(data: bytes) -> bytes:
    tool = shutil.which("spirv-dis")
    assert tool, "spirv-dis (Debian package spirv-tools) is needed for the .spvasm snapshots"
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "module.spv"
        path.write_bytes(data)
        result = subprocess.run(
            [tool, "--no-color", str(path)], capture_output=True, check=True, timeout=60
        )
    return result.stdout


def expected_golden(corpus: CorpusBuild, effect: str) -> dict[str, bytes]:
    """What ``tests/golden/<effect>/`` must contain, by relative path."""
    out: dict[str, bytes] = {}
    for rel, data in sorted(corpus.files.items()):
        if not rel.startswith(f"{effect}/"):
            continue
        sub = rel[len(effect) + 1 :]
        if sub.endswith(".spv"):
            out[sub[: -len(".spv")] + ".spvasm"] = disassemble(data)
        else:
            out[sub] = data
    entry = dict(corpus.entry(effect))
    entry["input_hash"] = MASKED_HASH
    out["manifest.json"] = _json(entry)
    return out


def _json(data: Any) -> bytes:
    return (json.dumps(data, indent=2, sort_keys=True, ensure_ascii=False) + "\n").encode()


def read_tree(folder: Path) -> dict[str, bytes]:
    if not folder.is_dir():
        return {}
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def compare_or_update(folder: Path, expected: dict[str, bytes]) -> None:
    actual = read_tree(folder)
    if UPDATE:
        for rel in set(actual) - set(expected):
            (folder / rel).unlink()
        for rel, data in expected.items():
            if actual.get(rel) != data:
                (folder / rel).parent.mkdir(parents=True, exist_ok=True)
                (folder / rel).write_bytes(data)
        for d in sorted((d for d in folder.rglob("*") if d.is_dir()), key=lambda d: -len(d.parts)):
            if not any(d.iterdir()):
                d.rmdir()
        return
    problems: list[str] = []
    for rel in sorted(set(expected) | set(actual)):
        shown = f"{folder.relative_to(TESTS)}/{rel}"
        if rel not in actual:
            problems.append(f"missing snapshot {shown}")
        elif rel not in expected:
            problems.append(f"snapshot {shown} is no longer produced")
        elif actual[rel] != expected[rel]:
            diff = difflib.unified_diff(
                actual[rel].decode(errors="replace").splitlines(),
                expected[rel].decode(errors="replace").splitlines(),
                shown,
                "compiled now",
                lineterm="",
            )
            problems.append("\n".join(list(diff)[:60]))
    assert not problems, (
        "\n".join(problems) + "\n\nIf the change is intended: LANTERN_UPDATE_GOLDEN=1 pytest "
        "tests/test_compiler_corpus.py, then review the git diff."
    )


# -- the corpus itself --------------------------------------------------------


def test_corpus_size() -> None:
    assert len(EFFECTS) >= 15
    assert len(EFFECTS) == len({e.lower() for e in EFFECTS})


def test_corpus_compiles_cleanly(corpus: CorpusBuild) -> None:
    assert sorted(corpus.manifest["effects"]) == sorted(EFFECTS)
    for effect in EFFECTS:
        for t in corpus.entry(effect)["techniques"]:
            assert t["passes"], f"{effect}/{t['name']} has no pass"
            for p in t["passes"]:
                for stage in STAGES:
                    for f in p["stages"][stage]["files"].values():
                        assert f["path"] in corpus.files


# -- golden snapshots ---------------------------------------------------------


@pytest.mark.parametrize("effect", EFFECTS)
def test_golden(corpus: CorpusBuild, effect: str) -> None:
    compare_or_update(GOLDEN / effect, expected_golden(corpus, effect))


def test_golden_manifest_header(corpus: CorpusBuild) -> None:
    """Everything in the manifest but the effects: schema, tools, conventions, dialects."""
    header = {k: v for k, v in corpus.manifest.items() if k != "effects"}
    path = GOLDEN / "manifest.json"
    if UPDATE:
        if not path.is_file() or path.read_bytes() != _json(header):
            path.write_bytes(_json(header))
        return
    assert path.is_file(), "missing tests/golden/manifest.json (LANTERN_UPDATE_GOLDEN=1)"
    assert json.loads(path.read_text()) == header


def test_no_orphaned_golden_folders() -> None:
    folders = sorted(p.name for p in GOLDEN.iterdir() if p.is_dir()) if GOLDEN.is_dir() else []
    orphans = [f for f in folders if f not in EFFECTS]
    if UPDATE:
        for f in orphans:
            shutil.rmtree(GOLDEN / f)
        return
    assert not orphans, f"golden folders without a corpus effect: {orphans}"


# -- independent checks of the golden GLSL ------------------------------------


def golden_passes(effect: str) -> list[Path]:
    return sorted(p.parent for p in (GOLDEN / effect).glob("*/*/vert.hlsl"))


def golden_pairs(effect: str) -> Iterator[tuple[str, str, str, str]]:
    """(pass label, dialect, vertex source, fragment source) of every golden pass."""
    for folder in golden_passes(effect):
        label = folder.relative_to(GOLDEN).as_posix()
        for dialect in DIALECTS:
            vert = (folder / f"vert.{dialect}.glsl").read_text()
            frag = (folder / f"frag.{dialect}.glsl").read_text()
            yield label, dialect, vert, frag


@pytest.mark.parametrize("effect", EFFECTS)
def test_golden_glsl_revalidates(effect: str, tmp_path: Path) -> None:
    glslang = shutil.which("glslangValidator")
    assert glslang, "glslangValidator (Debian package glslang-tools) is needed"
    assert golden_passes(effect), f"no golden passes for {effect}"
    failures: list[str] = []
    for label, dialect, vert, frag in golden_pairs(effect):
        for stage, text in (("vert", vert), ("frag", frag)):
            first = text.splitlines()[0] if text else ""
            if first != VERSION_LINE[dialect]:
                failures.append(f"{label} {stage}.{dialect}: starts {first!r}")
        work = tmp_path / label.replace("/", "_") / dialect
        work.mkdir(parents=True)
        (work / "shader.vert").write_text(vert)
        (work / "shader.frag").write_text(frag)
        flags = ["-V", "--target-env", "vulkan1.1", "-o", "linked.spv"] if dialect == "450" else []
        result = subprocess.run(
            [glslang, *flags, "-l", "shader.vert", "shader.frag"],
            cwd=work,
            capture_output=True,
            text=True,
            timeout=60,
            check=False,
        )
        if result.returncode != 0:
            failures.append(f"{label} {dialect}:\n{result.stdout}{result.stderr}")
    assert not failures, "\n".join(failures)


_QUALIFIERS = r"(?:(?:flat|smooth|noperspective|centroid|invariant|highp|mediump|lowp)\s+)*"


def interface(text: str, dialect: str, direction: str) -> list[tuple[str, str]]:
    """(type, name) of the varyings a stage declares: ``out`` of a vertex shader or
    ``in`` of a fragment shader (``varying`` in 120 / ES 100), in order."""
    word = "varying" if dialect in ("120", "100es") else direction
    pattern = re.compile(
        rf"^(?:layout\([^)]*\)\s*)?{_QUALIFIERS}{word}\s+{_QUALIFIERS}(\w+)\s+(\w+)\s*;",
        re.MULTILINE,
    )
    return [(m.group(1), m.group(2)) for m in pattern.finditer(text)]


@pytest.mark.parametrize("effect", EFFECTS)
def test_golden_varyings_match_by_name(effect: str) -> None:
    """Every fragment input is a vertex output of the identical name and type.

    (The vertex stage writes what the pixel shader declares; a declared input
    the pixel shader never uses is dropped from its stage alone, which GL allows.)"""
    failures: list[str] = []
    for label, dialect, vert, frag in golden_pairs(effect):
        outputs = interface(vert, dialect, "out")
        inputs = interface(frag, dialect, "in")
        if not inputs and "v_" in frag:
            failures.append(f"{label} {dialect}: fragment inputs not recognised")
        if not set(inputs) <= set(outputs) or len(set(outputs)) != len(outputs):
            failures.append(f"{label} {dialect}: vertex writes {outputs}, fragment reads {inputs}")
        for _, name in outputs:
            if not re.fullmatch(r"v_[A-Z]+\d+", name):
                failures.append(f"{label} {dialect}: varying {name} is not named v_<SEMANTIC>")
    assert not failures, "\n".join(failures)


@pytest.fixture(scope="module")
def gl() -> Iterator[Any]:
    from toolchain.engines.base import EngineUnavailable
    from toolchain.engines.gl import GLEngine

    engine = GLEngine("auto")
    try:
        engine.open()
    except EngineUnavailable as exc:
        pytest.skip(f"no Mesa OpenGL context: {exc}")
    yield engine
    engine.close()


@pytest.mark.parametrize("effect", EFFECTS)
def test_golden_desktop_glsl_links_in_mesa(gl: Any, effect: str) -> None:
    """330 in a core context, 120 in a compatibility context (GLEngine picks by dialect)."""
    failures: list[str] = []
    for label, dialect, vert, frag in golden_pairs(effect):
        if dialect not in ("330", "120"):
            continue
        try:
            gl.link(dialect, vert, frag)
        except RuntimeError as exc:
            failures.append(f"{label} {dialect}: {exc}")
    assert not failures, "\n".join(failures)


# -- the reordered pixel input: varyings meet by semantic ---------------------


REORDERED = "reordered/Reordered/P0"
REORDERED_LOCATIONS = {
    "v_TEXCOORD0": VARYING_LOCATIONS["TEXCOORD0"],
    "v_TEXCOORD1": VARYING_LOCATIONS["TEXCOORD1"],
    "v_COLOR0": VARYING_LOCATIONS["COLOR0"],
    "v_TEXCOORD3": VARYING_LOCATIONS["TEXCOORD3"],
}


def test_reordered_struct_locations_in_spirv(corpus: CorpusBuild) -> None:
    vert = spirv.reflect(corpus.files[f"{REORDERED}/vert.spv"])
    frag = spirv.reflect(corpus.files[f"{REORDERED}/frag.spv"])
    vs_out = {n: loc for n, loc in vert.locations.items() if n.startswith("v_")}
    fs_in = {n: loc for n, loc in frag.locations.items() if n.startswith("v_")}
    assert vs_out == REORDERED_LOCATIONS
    assert fs_in == REORDERED_LOCATIONS


def test_reordered_struct_locations_in_glsl(corpus: CorpusBuild) -> None:
    pattern = re.compile(r"layout\(location = (\d+)\) (in|out) (\w+) (v_\w+);")
    vert = {
        m[3]: (int(m[0]), m[2]) for m in pattern.findall(corpus.text(f"{REORDERED}/vert.450.glsl"))
    }
    frag = {
        m[3]: (int(m[0]), m[2]) for m in pattern.findall(corpus.text(f"{REORDERED}/frag.450.glsl"))
    }
    assert vert == frag
    assert {n: loc for n, (loc, _) in vert.items()} == REORDERED_LOCATIONS
    for dialect in ("330", "120", "100es", "300es"):
        v = interface(corpus.text(f"{REORDERED}/vert.{dialect}.glsl"), dialect, "out")
        f = interface(corpus.text(f"{REORDERED}/frag.{dialect}.glsl"), dialect, "in")
        assert sorted(v) == sorted(f), dialect
        assert {name for _, name in v} == set(REORDERED_LOCATIONS), dialect
    # The pixel wrapper fills each field from the varying of its own semantic.
    unit = corpus.text(f"{REORDERED}/frag.hlsl")
    for line in (
        "p_input.Depth = v_TEXCOORD3;",
        "p_input.Tint = v_COLOR0;",
        "p_input.Normal = v_TEXCOORD1;",
        "p_input.UV = v_TEXCOORD0;",
    ):
        assert line in unit


def _draw(corpus: CorpusBuild, pass_dir: str, dialect: str, **kw: Any) -> Any:
    from toolchain.engines.base import DrawCall, VertexAttribute

    effect, technique, name = pass_dir.split("/")
    p = corpus.pass_(effect, technique, name)
    attributes = [
        VertexAttribute(a["semantic"], a["location"], a["name"], components(a["type"]) or 4)
        for a in p["vertex_inputs"]
    ]
    return DrawCall(
        width=4,
        height=4,
        spirv={s: corpus.files[f"{pass_dir}/{s}.spv"] for s in STAGES},
        glsl={dialect: {s: corpus.text(f"{pass_dir}/{s}.{dialect}.glsl") for s in STAGES}},
        attributes=attributes,
        indices=np.array([[0, 1, 2], [0, 2, 3]], np.uint32),
        textures=[],
        clear_color=(0.0, 0.0, 0.0, 0.0),
        dialect=dialect,
        **kw,
    )


def _block(corpus: CorpusBuild, effect: str, values: dict[str, Any]) -> bytes:
    entry = corpus.entry(effect)
    blob = bytearray(entry["uniform_block"]["size"])
    offsets = {u["name"]: u["offset"] for u in entry["uniforms"]}
    for name, value in values.items():
        data = np.asarray(value, np.float32).tobytes()
        blob[offsets[name] : offsets[name] + len(data)] = data
    return bytes(blob)


QUAD = np.array([[-1, 1, 0.5, 1], [1, 1, 0.5, 1], [1, -1, 0.5, 1], [-1, -1, 0.5, 1]], np.float32)


@pytest.mark.parametrize("dialect", ["330", "120"])
def test_reordered_struct_renders_by_semantic(corpus: CorpusBuild, gl: Any, dialect: str) -> None:
    """Every varying carries a distinct constant; a by-order match would mix them up."""
    draw = _draw(
        corpus,
        REORDERED,
        dialect,
        vertices={
            "POSITION0": QUAD,
            "NORMAL0": np.tile([0.0, 0.0, 0.6], (4, 1)).astype(np.float32),
            "TEXCOORD0": np.tile([0.2, 0.4], (4, 1)).astype(np.float32),
            "COLOR0": np.tile([0.5, 1.0, 1.0, 1.0], (4, 1)).astype(np.float32),
        },
        uniform_block=_block(corpus, "reordered", {"worldViewProj": np.eye(4)}),
    )
    rgba = gl.render(draw).rgba
    # float4(UV, Normal.z, Depth) * Tint with Depth = z / w = 0.5
    expected = np.round(np.array([0.2 * 0.5, 0.4, 0.6, 0.5]) * 255)
    assert np.abs(rgba.reshape(-1, 4).astype(int) - expected).max() <= 1, rgba[0, 0]


@pytest.mark.parametrize("dialect", ["330", "120"])
def test_uninitialised_consts_are_parameters(corpus: CorpusBuild, gl: Any, dialect: str) -> None:
    entry = corpus.entry("const_uniform")
    names = [u["name"] for u in entry["uniforms"]]
    assert names == ["worldViewProj", "highlight", "exposure", "shadowTint"]  # not half_
    values = {
        "worldViewProj": np.eye(4),
        "highlight": [0.8, 0.4, 0.2, 0.6],
        "exposure": 1.0,
        "shadowTint": [0.1, 0.2, 0.3],
    }
    draw = _draw(
        corpus,
        "const_uniform/Const/P0",
        dialect,
        vertices={"POSITION0": QUAD},
        uniform_block=_block(corpus, "const_uniform", values),
    )
    rgba = gl.render(draw).rgba
    # float4(highlight.rgb * exposure * 0.5 + shadowTint, highlight.a)
    expected = np.round(np.array([0.5, 0.4, 0.4, 0.6]) * 255)
    assert np.abs(rgba.reshape(-1, 4).astype(int) - expected).max() <= 1, rgba[0, 0]


# -- what the manifest says about particular corpus effects -------------------


def test_techniques_passes_and_annotations(corpus: CorpusBuild) -> None:
    entry = corpus.entry("multi")
    techniques = entry["techniques"]
    assert [t["name"] for t in techniques] == ["Standard", "technique1", "GlowOnly"]
    assert [[p["name"] for p in t["passes"]] for t in techniques] == [
        ["Base", "Glow"],
        ["pass0", "pass1"],
        ["pass0"],
    ]
    assert techniques[0]["annotations"] == {"Category": "Lit", "Version": 2}
    assert techniques[0]["passes"][0]["annotations"] == {"Mode": "Opaque"}
    assert techniques[0]["passes"][1]["annotations"] == {"Weight": 0.5}
    assert techniques[2]["passes"][0]["annotations"] == {"Note": "anonymous pass with annotations"}
    assert techniques[0]["passes"][1]["render_states"] == [
        ["AlphaBlendEnable", "true"],
        ["SrcBlend", "One"],
        ["DestBlend", "One"],
        ["ZWriteEnable", "false"],
    ]
    uniforms = {u["name"]: u for u in entry["uniforms"]}
    assert uniforms["tint"]["annotations"] == {"UIName": "Tint", "UIWidget": "Color"}
    assert uniforms["glow"]["annotations"] == {"UIMin": 0.0, "UIMax": 4.0, "UIStep": 0.1}
    assert uniforms["glow"]["default"] == 1.5
    textures = {t["name"]: t for t in corpus.entry("samplers")["textures"]}
    assert textures["diffuseMap"]["annotations"] == {"ResourceName": "diffuse.png"}


def test_sampler_states(corpus: CorpusBuild) -> None:
    samplers = {s["name"]: s for s in corpus.entry("samplers")["samplers"]}
    assert {n: (s["register"], s["binding"], s["type"]) for n, s in samplers.items()} == {
        "diffuseSampler": ("s1", 2, "sampler2D"),
        "detailSampler": ("s2", 3, "sampler2D"),
        "normalSampler": ("s0", 1, "sampler2D"),
        "environmentSampler": ("s3", 4, "samplerCUBE"),
        "lookupSampler": ("s4", 5, "sampler2D"),
    }
    detail = samplers["detailSampler"]
    assert detail["texture"] == "detailMap"  # Texture = (detailMap)
    assert detail["states"] == {
        "min_filter": "linear",
        "mag_filter": "linear",
        "mip_filter": "linear",
        "address_u": "border",
        "address_v": "border",
        "address_w": "clamp",
        "border_color": [1.0, 0.0, 1.0, 1.0],
        "max_anisotropy": 4,
        "mip_lod_bias": -0.5,
        "max_mip_level": 2,
    }
    assert samplers["diffuseSampler"]["states"]["address_v"] == "mirror"
    assert samplers["diffuseSampler"]["states"]["mip_filter"] == "point"
    normal = samplers["normalSampler"]["states"]
    assert normal["min_filter"] == "linear"  # Anisotropic renders as linear
    assert normal["border_color"] == pytest.approx([0x10 / 255, 0x20 / 255, 0x30 / 255, 1.0])
    lookup = samplers["lookupSampler"]["states"]
    assert (lookup["min_filter"], lookup["mag_filter"], lookup["mip_filter"]) == ("point",) * 3
    assert lookup["address_u"] == "mirror_once"
    glsl = corpus.text("samplers/Sampled/P0/frag.330.glsl")
    assert "layout(binding = 4) uniform samplerCube environmentSampler;" in glsl
    assert "layout(binding = 3) uniform sampler2D detailSampler;" in glsl


def test_explicit_registers(corpus: CorpusBuild) -> None:
    entry = corpus.entry("registers")
    assert {u["name"]: u["register"] for u in entry["uniforms"]} == {
        "worldViewProj": "c0",
        "fogColor": "c4",
        "fogDensity": "c5",
        "ambient": "c6",
        "unregistered": None,
    }
    assert {s["name"]: s["register"] for s in entry["samplers"]} == {
        "baseSampler": "s3",
        "maskSampler": "s1",
        "freeSampler": "s0",  # the first register nobody claimed
    }
    unit = corpus.text("registers/Fogged/P0/frag.hlsl")
    assert "[[vk::binding(4, 0)]] sampler2D baseSampler : register(s3);" in unit


def test_includes_recorded(corpus: CorpusBuild) -> None:
    entry = corpus.entry("includes")
    assert entry["includes"] == ["inc/common.fxh", "inc/transforms.fxh", "inc/lighting.fxh"]
    unit = corpus.text("includes/Lit/P0/vert.hlsl")
    assert '#line 8 "inc/transforms.fxh"' in unit  # ToClip, under the include's own name
    assert unit.count("struct VSIn") == 1  # #pragma once


def test_macros(corpus: CorpusBuild) -> None:
    entry = corpus.entry("macros")
    assert [t["name"] for t in entry["techniques"]] == ["Macros"]  # GLUE(Mac, ros)
    uniforms = {u["name"]: u for u in entry["uniforms"]}
    assert list(uniforms) == ["worldViewProj", "tint", "detailStrength"]
    assert uniforms["tint"]["annotations"] == {"Spelled": "MIX(a, b)"}
    assert uniforms["detailStrength"]["default"] == 0.5  # SCALE, before its #undef
    unit = corpus.text("macros/Macros/P0/frag.hlsl")
    assert "c.a = 1.0;" in unit and "c.a = 0.0;" not in unit  # #if BRANCH_OK
    vert = corpus.text("macros/Macros/P0/vert.hlsl")
    assert re.search(r"output\.UV = uv \* 4\s*;", vert)  # SAMPLES, expanded


def test_compile_arguments(corpus: CorpusBuild) -> None:
    lit = corpus.pass_("uniform_args", "Variants", "Lit")["stages"]
    unlit = corpus.pass_("uniform_args", "Variants", "Unlit")["stages"]
    assert lit["frag"]["compile_args"] == ["true", "2.0"]
    assert unlit["frag"]["compile_args"] == ["false", "1.0", "8"]
    assert unlit["vert"]["compile_args"] == ["0.05", "true"]
    assert "ShadePS(p_input, true, 2.0, 3);" in corpus.text("uniform_args/Variants/Lit/frag.hlsl")
    assert "ShadePS(p_input, false, 1.0, 8);" in corpus.text(
        "uniform_args/Variants/Unlit/frag.hlsl"
    )
    # Bound at compile time: not parameters of the effect.
    assert [u["name"] for u in corpus.entry("uniform_args")["uniforms"]] == [
        "worldViewProj",
        "baseColor",
    ]


def test_profiles(corpus: CorpusBuild) -> None:
    def profiles(effect: str) -> list[tuple[str, str]]:
        return [
            (p["stages"]["vert"]["profile"], p["stages"]["frag"]["profile"])
            for t in corpus.entry(effect)["techniques"]
            for p in t["passes"]
        ]

    assert profiles("sm1") == [("vs_1_1", "ps_1_1"), ("vs_1_1", "ps_1_4")]
    assert profiles("sm3") == [("vs_3_0", "ps_3_0")]
    assert profiles("OddCase") == [("vs_2_0", "ps_2_0")] * 2  # PS_2_0, VS_2_0 normalised


def test_odd_case_keywords(corpus: CorpusBuild) -> None:
    entry = corpus.entry("OddCase")
    assert entry["source"] == "OddCase.Fx"
    assert [(t["name"], [p["name"] for p in t["passes"]]) for t in entry["techniques"]] == [
        ("Upper", ["First"]),
        ("lower", ["second"]),
    ]
    states = entry["samplers"][0]["states"]
    assert (states["min_filter"], states["mag_filter"]) == ("linear", "linear")
    assert (states["address_u"], states["address_v"]) == ("clamp", "clamp")


def test_colour_varyings_clamped_only_below_sm3(corpus: CorpusBuild) -> None:
    sm2 = corpus.text("colors/SM2/P0/vert.hlsl")
    sm3 = corpus.text("colors/SM3/P0/vert.hlsl")
    assert "v_COLOR0 = saturate(r.Diffuse);" in sm2
    assert "v_COLOR1 = saturate(r.Specular);" in sm2
    assert "v_COLOR0 = r.Diffuse;" in sm3
    varyings = corpus.pass_("colors", "SM2", "P0")["varyings"]
    assert [(v["semantic"], v["location"]) for v in varyings] == [
        ("COLOR0", 10),
        ("COLOR1", 11),
        ("FOG0", 12),
    ]
    frag = corpus.text("colors/SM2/P0/frag.100es.glsl")
    assert "#extension GL_EXT_frag_depth : require" in frag and "gl_FragDepthEXT" in frag


def test_matrix_layouts(corpus: CorpusBuild) -> None:
    uniforms = {u["name"]: u for u in corpus.entry("row_major")["uniforms"]}
    assert uniforms["worldViewProj"]["matrix_layout"] == "row_major"
    assert uniforms["world"]["matrix_layout"] == "column_major"
    assert uniforms["viewMatrix"]["type"] == "float4x4"  # matrix<float, 4, 4>
    assert uniforms["lightDir"]["type"] == "float4"  # vector<float, 4>
    assert uniforms["bones"]["array"] == [4]
    glsl = corpus.text("row_major/Skinned/P0/vert.330.glsl")
    # HLSL row_major is SPIR-V ColMajor (glslang swaps the two), so no layout(row_major).
    assert re.search(r"^\s+mat4 worldViewProj;", glsl, re.MULTILINE)
    assert re.search(r"layout\(row_major\) mat4 world;", glsl)


def test_numeric_parameters_are_float_registers(corpus: CorpusBuild) -> None:
    uniforms = {u["name"]: u for u in corpus.entry("misc")["uniforms"]}
    assert [(n, u["type"], u["offset"]) for n, u in uniforms.items()] == [
        ("worldViewProj", "float4x4", 0),
        ("useTint", "bool", 64),
        ("bandCount", "int", 68),
        ("tint", "half3", 80),
        ("gridSize", "int2", 96),
        ("palette", "float4", 112),
    ]
    glsl = corpus.text("misc/Misc/P0/frag.330.glsl")
    for decl in (
        "float lantern_useTint;",
        "float lantern_bandCount;",
        "vec3 tint;",
        "vec2 lantern_gridSize;",
    ):
        assert decl in glsl
    # The code still sees the HLSL types.
    unit = corpus.text("misc/Misc/P0/frag.hlsl")
    assert "static const bool useTint = (bool)lantern_useTint;" in unit
    assert "static const int bandCount = (int)lantern_bandCount;" in unit
    assert "static const int2 gridSize = (int2)lantern_gridSize;" in unit
    legacy = corpus.text("misc/Misc/P0/frag.120.glsl")
    assert "bandCount = int(Globals[" in legacy


def test_std140_offsets(corpus: CorpusBuild) -> None:
    """A float3 after a float starts a new 16-byte register, as std140 demands."""
    uniforms = {u["name"]: u["offset"] for u in corpus.entry("const_uniform")["uniforms"]}
    assert uniforms == {"worldViewProj": 0, "highlight": 64, "exposure": 80, "shadowTint": 96}
    sm3 = {u["name"]: u["offset"] for u in corpus.entry("sm3")["uniforms"]}
    assert sm3 == {
        "worldViewProj": 0,
        "lightPositions": 64,
        "lightColors": 128,
        "lightCount": 192,
        "heightScale": 196,
    }


def test_es100_constant_arrays(corpus: CorpusBuild) -> None:
    frag = corpus.text("const_arrays/Blur/Horizontal/frag.100es.glsl")
    assert "[](" not in frag
    assert re.search(r"^float _\d+\[5\];$", frag, re.MULTILINE)
    assert "[](" in corpus.text("const_arrays/Blur/Horizontal/frag.120.glsl")
