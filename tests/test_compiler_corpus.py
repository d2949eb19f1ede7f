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

from tests.conftest import shared_temp
from toolchain.build import builder
from toolchain.compile import spirv
from toolchain.compile.pipeline import DIALECTS
from toolchain.frontend.types import components
from toolchain.translate.semantics import VARYING_LOCATIONS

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
    out = shared_temp(tmp_path_factory) / "lantern-corpus-build"
    plan, _ = builder.build(CORPUS, out, os.cpu_count() or 2)
    assert not plan.diagnostics, "\n".join(str(d) for d in plan.diagnostics)
    assert sorted(plan.expected) == sorted(builder.existing_files(out))
    return CorpusBuild(out, dict(plan.expected), json.loads(plan.expected["manifest.json"]))


def own(entry: dict[str, Any]) -> list[dict[str, Any]]:
    """The effect's own parameters: without the build's ``lantern_pixel_offset``
    (the default pixel_offset = "d3d9" adds it last; tests/test_pixel_offset.py)."""
    return [u for u in entry["uniforms"] if u.get("builtin") != "pixel_offset"]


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


def golden_tools() -> dict[str, str]:
    """The tool versions the snapshots were made with (tests/golden/manifest.json)."""
    path = GOLDEN / "manifest.json"
    tools: dict[str, str] = json.loads(path.read_text())["tools"] if path.is_file() else {}
    return tools


def same_tools(corpus: CorpusBuild) -> bool:
    """Snapshots are keyed by the tool versions that made them.  GLSL and SPIR-V are
    what glslang and SPIRV-Cross write, which changes between releases (Debian 12
    and 13 differ), so they are compared byte for byte only with those versions;
    with others only the tool-independent snapshots are (below)."""
    return UPDATE or corpus.manifest["tools"] == golden_tools()


# Made by lantern alone, whatever the tools: the translation units.
TOOL_INDEPENDENT = (".hlsl",)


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


def tool_independent(tree: dict[str, bytes]) -> dict[str, bytes]:
    """``tree`` as far as other tool versions leave it: the translation units, and the
    manifest entry with the outputs' hashes and instruction-slot counts masked (every
    path, type, offset, location and binding in it must still agree); the GLSL and
    SPIR-V files by name only."""
    out = {rel: data if rel.endswith(TOOL_INDEPENDENT) else b"" for rel, data in tree.items()}
    if "manifest.json" in tree:
        text = re.sub(rb'"sha256": "[0-9a-f]{64}"', b'"sha256": "masked"', tree["manifest.json"])
        # Instruction slots are counted on glslang's SPIR-V, which other versions
        # optimise differently (the limits they are checked against are lantern's).
        text = re.sub(rb'"(arithmetic|texture)": \d+', rb'"\1": "masked"', text)
        out["manifest.json"] = text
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


def compare_or_update(folder: Path, expected: dict[str, bytes], exact: bool = True) -> None:
    """``exact``: byte for byte; otherwise ``tool_independent`` parts only."""
    actual = read_tree(folder)
    if not exact:
        actual, expected = tool_independent(actual), tool_independent(expected)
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
    compare_or_update(GOLDEN / effect, expected_golden(corpus, effect), same_tools(corpus))


def test_golden_manifest_header(corpus: CorpusBuild) -> None:
    """Everything in the manifest but the effects: schema, tools, conventions, dialects."""
    header = {k: v for k, v in corpus.manifest.items() if k != "effects"}
    path = GOLDEN / "manifest.json"
    if UPDATE:
        if not path.is_file() or path.read_bytes() != _json(header):
            path.write_bytes(_json(header))
        return
    assert path.is_file(), "missing tests/golden/manifest.json (LANTERN_UPDATE_GOLDEN=1)"
    golden = json.loads(path.read_text())
    if not same_tools(corpus):  # other tool versions: everything else must still agree
        assert set(golden["tools"]) == set(header["tools"])
        golden["tools"] = header["tools"]
    assert golden == header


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


def skipped_dialects(effect: str, technique: str, pass_: str) -> dict[str, str]:
    """The optional dialects the golden manifest says a pass skips."""
    entry = json.loads((GOLDEN / effect / "manifest.json").read_text())
    t = next(t for t in entry["techniques"] if t["name"] == technique)
    p = next(p for p in t["passes"] if p["name"] == pass_)
    skipped: dict[str, str] = p.get("skipped_dialects", {})
    return skipped


def golden_pairs(effect: str) -> Iterator[tuple[str, str, str, str]]:
    """(pass label, dialect, vertex source, fragment source) of every golden pass;
    a dialect the pass skips (and the manifest says so) has no files."""
    for folder in golden_passes(effect):
        label = folder.relative_to(GOLDEN).as_posix()
        skipped = skipped_dialects(effect, folder.parent.name, folder.name)
        for dialect in DIALECTS:
            if dialect in skipped:
                assert not (folder / f"vert.{dialect}.glsl").exists(), label
                continue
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
    names = [u["name"] for u in own(entry)]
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
    assert samplers["environmentSampler"]["binding"] == 4
    assert samplers["detailSampler"]["binding"] == 3
    # GLSL 330 carries no layout(binding) (compile/dialects.py): the units are the manifest's
    glsl = corpus.text("samplers/Sampled/P0/frag.330.glsl")
    assert "uniform samplerCube environmentSampler;" in glsl
    assert "uniform sampler2D detailSampler;" in glsl


def test_desktop_glsl_below_420_has_no_binding_qualifiers(corpus: CorpusBuild) -> None:
    """macOS's OpenGL 4.1 has no GL_ARB_shading_language_420pack and rejects
    layout(binding) in GLSL 330 / 120: no such file may carry one."""
    files = [rel for rel in corpus.files if rel.endswith((".330.glsl", ".120.glsl"))]
    assert len(files) > 50
    for rel in files:
        text = corpus.text(rel)
        assert "binding" not in text and "420pack" not in text, rel


def test_explicit_registers(corpus: CorpusBuild) -> None:
    entry = corpus.entry("registers")
    assert {u["name"]: u["register"] for u in own(entry)} == {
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
    uniforms = {u["name"]: u for u in own(entry)}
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
    assert [u["name"] for u in own(corpus.entry("uniform_args"))] == [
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
    uniforms = {u["name"]: u for u in own(corpus.entry("misc"))}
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
    uniforms = {u["name"]: u["offset"] for u in own(corpus.entry("const_uniform"))}
    assert uniforms == {"worldViewProj": 0, "highlight": 64, "exposure": 80, "shadowTint": 96}
    sm3 = {u["name"]: u["offset"] for u in own(corpus.entry("sm3"))}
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


# -- real-world constructs, proved by pixels (issue: real XNA/D3D9 effects) ----


@pytest.fixture(scope="module")
def vk() -> Iterator[Any]:
    from toolchain.engines.base import EngineUnavailable
    from toolchain.engines.vk import VKEngine

    engine = VKEngine()
    try:
        engine.open()
    except EngineUnavailable as exc:
        pytest.skip(f"no Vulkan device: {exc}")
    yield engine
    engine.close()


def _engine(request: pytest.FixtureRequest, backend: str) -> Any:
    return request.getfixturevalue("vk" if backend == "vk" else "gl")


def _uniforms(corpus: CorpusBuild, effect: str, values: dict[str, Any]) -> bytes:
    """The std140 block: matrices as the HLSL sees them (column_major: their
    columns are stored), struct fields by the manifest's ``fields``."""
    entry = corpus.entry(effect)
    blob = bytearray(entry["uniform_block"]["size"])
    by_name = {u["name"]: u for u in entry["uniforms"]}

    def put(offset: int, type_: str, value: Any) -> None:
        v = np.asarray(value, np.float64)
        if v.ndim == 2:  # a matrix: one 16-byte register per stored vector
            for i, vec in enumerate(v.T):
                raw = vec.astype(np.float32).tobytes()
                blob[offset + 16 * i : offset + 16 * i + len(raw)] = raw
        else:
            raw = v.astype(np.float32).tobytes()
            blob[offset : offset + len(raw)] = raw

    for name, value in values.items():
        path, _, field = name.partition(".")
        base, _, index = path.partition("[")
        u = by_name[base]
        offset = u["offset"]
        if index:
            offset += int(index.rstrip("]")) * (u["size"] // u["array"][0])
        if field:
            f = next(f for f in u["fields"] if f["name"] == field)
            put(offset + f["offset"], f["type"], value)
        else:
            put(offset, u["type"], value)
    return bytes(blob)


def _render(
    request: pytest.FixtureRequest,
    corpus: CorpusBuild,
    pass_dir: str,
    backend: str,
    vertices: dict[str, Any],
    values: dict[str, Any],
    size: int = 8,
    indices: Any = None,
) -> Any:
    dialect = "120" if backend == "gl120" else "330"
    block = _uniforms(corpus, pass_dir.split("/")[0], values)
    draw = _draw(corpus, pass_dir, dialect, vertices=vertices, uniform_block=block)
    draw.width = draw.height = size
    if indices is not None:
        draw.indices = indices
    return _engine(request, backend).render(draw).rgba


BACKENDS = ["gl330", "gl120", "vk"]


def _const(value: list[float], n: int = 4) -> Any:
    return np.tile(np.asarray(value, np.float32), (n, 1))


@pytest.mark.parametrize("backend", BACKENDS)
def test_sprite_vertex_shader_renders(
    request: pytest.FixtureRequest, corpus: CorpusBuild, backend: str
) -> None:
    """A PS-only pass draws through the built-in sprite vertex shader: pixel
    coordinates through SpriteBatch's MatrixTransform (row vector), the vertex
    colour into COLOR0.  The sprite covers the left half of the target only."""
    from toolchain.scenes.xna import sprite_batch_matrix

    p = corpus.pass_("sprite_tint", "Colour", "P0")
    assert p["stages"]["vert"]["builtin"] == "sprite"
    assert [a["semantic"] for a in p["vertex_inputs"]] == ["COLOR0", "TEXCOORD0", "POSITION0"]
    assert [v["semantic"] for v in p["varyings"]] == ["COLOR0"]  # what ColourPS reads
    sprite = np.array([[0, 0, 0, 1], [4, 0, 0, 1], [4, 8, 0, 1], [0, 8, 0, 1]], np.float32)
    rgba = _render(
        request,
        corpus,
        "sprite_tint/Colour/P0",
        backend,
        {
            "POSITION0": sprite,
            "COLOR0": _const([0.8, 0.6, 0.4, 1.0]),
            "TEXCOORD0": _const([0.0, 0.0], 4),
        },
        {"MatrixTransform": sprite_batch_matrix(8, 8), "Tint": [1.0, 0.5, 0.25, 1.0]},
    ).astype(int)
    expected = np.round(np.array([0.8, 0.3, 0.1, 1.0]) * 255)
    assert np.abs(rgba[:, :4] - expected).max() <= 1, rgba[0, 0]
    assert (rgba[:, 4:] == 0).all(), "the sprite spilled past x = 4"


def test_sprite_matrix_added_only_when_missing(corpus: CorpusBuild) -> None:
    own = [u for u in corpus.entry("sprite_tint")["uniforms"] if u["name"] == "MatrixTransform"]
    assert len(own) == 1 and "builtin" not in own[0]  # the effect's own, shared
    added = corpus.entry("windows_1252")["uniforms"]
    assert [(u["name"], u.get("builtin")) for u in added] == [
        ("Glow", None),
        ("MatrixTransform", "sprite"),
        ("lantern_pixel_offset", "pixel_offset"),  # the build's, after every other
    ]
    grey = corpus.pass_("sprite_tint", "Grey", "P0")["stages"]["vert"]
    assert grey["profile"] == "vs_3_0"  # ps_3_0 pairs with an SM3 vertex shader


@pytest.mark.parametrize("backend", BACKENDS)
def test_matrix_vertex_input_and_varying(
    request: pytest.FixtureRequest, corpus: CorpusBuild, backend: str
) -> None:
    """float4x4 : TEXCOORD1 arrives one row per register (TEXCOORD1..4); the
    float3x3 varying travels in TEXCOORD3..5 and the PS reads off-diagonal elements."""
    p = corpus.pass_("instancing", "Instanced", "P0")
    assert [(a["semantic"], a["location"]) for a in p["vertex_inputs"]] == [
        ("POSITION0", 0),
        ("TEXCOORD1", 9),
        ("TEXCOORD2", 10),
        ("TEXCOORD3", 11),
        ("TEXCOORD4", 12),
    ]
    assert [v["semantic"] for v in p["varyings"]] == [
        "TEXCOORD3",
        "TEXCOORD4",
        "TEXCOORD5",
        "TEXCOORD0",
    ]
    rows = [[0.9, 0.2, 0.0, 0.0], [0.1, 0.8, 0.0, 0.0], [0.0, 0.3, 0.6, 0.0], [0.0, 0.0, 0.2, 1.0]]
    rgba = _render(
        request,
        corpus,
        "instancing/Instanced/P0",
        backend,
        {
            "POSITION0": QUAD,
            **{f"TEXCOORD{1 + i}": _const(row) for i, row in enumerate(rows)},
        },
        {"ViewProjection": np.eye(4)},
    ).astype(int)
    expected = np.round(np.array([0.2, 0.1, 0.3, 1.0]) * 255)  # basis[0].y, [1].x, [2].y
    assert np.abs(rgba[4, 4] - expected).max() <= 1, rgba[4, 4]


@pytest.mark.parametrize("backend", BACKENDS)
def test_narrow_varying_is_padded(
    request: pytest.FixtureRequest, corpus: CorpusBuild, backend: str
) -> None:
    warnings = corpus.entry("widths")["warnings"]
    assert [(w["code"], w["line"]) for w in warnings] == [("FX3022", 10)]
    rgba = _render(request, corpus, "widths/Widths/P0", backend, {"POSITION0": QUAD}, {})
    expected = np.round(np.array([0.25, 0.75, 0.0, 1.0]) * 255)  # z 0, w 1
    assert np.abs(rgba.reshape(-1, 4).astype(int) - expected).max() <= 1, rgba[0, 0]


@pytest.mark.parametrize("backend", BACKENDS)
def test_tool_gap_rewrites_render(
    request: pytest.FixtureRequest, corpus: CorpusBuild, backend: str
) -> None:
    """Scattered matrix swizzles read the right elements, a float bone index picks
    bone 2 (the others are zero and would collapse the quad), and a function called
    main is the pixel shader."""
    unit = corpus.text("tool_gaps/Skinned/P0/vert.hlsl")
    assert "float3(View._m30, View._m31, View._m32)" in unit
    assert "float3(View._41, View._42, View._43)" in unit
    assert "Bones[(int)(input.Indices.x)]" in unit
    assert "float4 lantern_fx_main(float3 eye" in corpus.text("tool_gaps/Skinned/P0/frag.hlsl")
    view = np.zeros((4, 4))
    view[3, :3] = [0.1, 0.2, 0.05]  # row 3: _m30_m31_m32 and _41_42_43
    view[:3, 2] = [0.02, 0.04, 0.3]  # column 2: _m02_m12_m22
    bones = np.zeros((4, 4, 4))
    bones[2] = np.eye(4)
    values: dict[str, Any] = {"View": view, "LightColor": [1.0, 0.9, 0.8, 1.0]}
    values.update({f"Bones[{i}]": bones[i] for i in range(4)})
    rgba = _render(
        request,
        corpus,
        "tool_gaps/Skinned/P0",
        backend,
        {"POSITION0": QUAD, "BLENDINDICES0": _const([2.0, 0.0, 0.0, 0.0])},
        values,
    )
    eye = view[3, :3] * 1.5 + view[:3, 2]
    expected = np.round(np.append(eye * [1.0, 0.9, 0.8], 1.0) * 255)
    assert np.abs(rgba.reshape(-1, 4).astype(int) - expected).max() <= 1, rgba[0, 0]


@pytest.mark.parametrize("backend", BACKENDS)
def test_shader_array_variants_render(
    request: pytest.FixtureRequest, corpus: CorpusBuild, backend: str
) -> None:
    t = next(t for t in corpus.entry("shader_arrays")["techniques"] if t["name"] == "Stock")
    assert [(p["name"], p["variant"]) for p in t["passes"]] == [
        (f"pass0_ShaderIndex{i}", {"of": "pass0", "select": {"ShaderIndex": i}}) for i in range(4)
    ]
    stages = [
        (p["stages"]["vert"]["entry"], p["stages"]["frag"]["compile_args"]) for p in t["passes"]
    ]
    assert stages == [
        ("PlainVS", ["false"]),
        ("PlainVS", ["true"]),
        ("TexturedVS", ["DiffuseSampler", "float2(1, 1)"]),
        ("TexturedVS", ["DetailSampler", "float2(4, 4)"]),
    ]
    tint = [0.2, 0.4, 0.6, 0.8]
    for index, expected in ((0, [1.0, 1.0, 1.0, 1.0]), (1, tint)):
        rgba = _render(
            request,
            corpus,
            f"shader_arrays/Stock/pass0_ShaderIndex{index}",
            backend,
            {"POSITION0": QUAD},
            {"WorldViewProj": np.eye(4), "Tint": tint},
        )
        want = np.round(np.array(expected) * 255)
        assert np.abs(rgba.reshape(-1, 4).astype(int) - want).max() <= 1, (index, rgba[0, 0])


@pytest.mark.parametrize("backend", BACKENDS)
def test_struct_parameters_render(
    request: pytest.FixtureRequest, corpus: CorpusBuild, backend: str
) -> None:
    lights = [u for u in corpus.entry("struct_params")["uniforms"] if u["name"] == "Lights"][0]
    assert [(f["name"], f["offset"]) for f in lights["fields"]] == [
        ("Position", 0),
        ("Radius", 12),
        ("Color", 16),
    ]
    values = {
        "Key.Color": [0.1, 0.2, 0.1, 0.2],
        "Key.Radius": 0.5,
        "Ambient": 0.05,
        "Lights[0].Color": [0.4, 0.0, 0.2, 0.0],
        "Lights[0].Radius": 1.0,
        "Lights[1].Color": [0.0, 0.4, 0.2, 0.4],
        "Lights[1].Radius": 0.5,
        "MatrixTransform": np.eye(4),  # a PS-only pass: the quad in clip space as it is
    }
    sprite = {"POSITION0": QUAD, "COLOR0": _const([1.0] * 4), "TEXCOORD0": _const([0.0] * 2)}
    rgba = _render(request, corpus, "struct_params/Lit/P0", backend, sprite, values)
    key = np.array([0.1, 0.2, 0.1, 0.2]) * 0.5 + 0.05
    # Weights[i + 1] = 0.5, 0.25; Offsets[0].x = 0, Offsets[1].x = 1
    c = (
        key
        + np.array([0.4, 0.0, 0.2, 0.0]) * 0.5 * 1.0
        + np.array([0.0, 0.4, 0.2, 0.4]) * 0.25 * 1.5
    )
    want = np.round(c * 255)
    assert np.abs(rgba.reshape(-1, 4).astype(int) - want).max() <= 1, rgba[0, 0]


def test_real_world_constructs(corpus: CorpusBuild) -> None:
    entry = corpus.entry("real_world")
    assert [(w["code"], w["line"]) for w in entry["warnings"]] == [("FX2020", 13), ("FX1116", 18)]
    names = [u["name"] for u in entry["uniforms"]]
    assert names[:2] == ["WorldViewProj", "Gains"]  # the cbuffer's members are parameters
    assert entry["samplers"][0]["glsl_name"] == "lantern_smooth"
    p = corpus.pass_("real_world", "Morph", "P0")
    locations = {a["semantic"]: a["location"] for a in p["vertex_inputs"]}
    assert locations["POSITION1"] not in (0, 2, 6)  # a free location, not a table one
    assert {v["semantic"]: v["location"] for v in p["varyings"]} == {
        "NORMAL0": 13,
        "TANGENT0": 14,
        "BINORMAL0": 15,
        "COLOR1": 11,
    }
    frag120 = corpus.text("real_world/Morph/P0/frag.120.glsl")
    assert "floor(gl_FragCoord.xy)" in frag120 and "gl_FrontFacing" in frag120
    assert "uniform sampler2D lantern_smooth;" in frag120
    vert120 = corpus.text("real_world/Morph/P0/vert.120.glsl")
    # GLSL 120 has no determinant(): every call is to a function the file defines,
    # lantern's lantern_determinant (compile/pipeline.py) or, from SPIRV-Cross
    # 1.4.304 (Debian 13) on, SPIRV-Cross's own spvDeterminant.
    called = set(re.findall(r"\b(\w*eterminant)\(mat3\(", vert120))
    assert called and called <= {"lantern_determinant", "spvDeterminant"}, called
    for name in called:
        assert re.search(rf"^float {name}\(mat3 \w+\)", vert120, re.M), name
    assert not re.search(r"(?<![\w])determinant\(", vert120)


def test_optional_dialect_skipped_with_warning(corpus: CorpusBuild) -> None:
    entry = corpus.entry("es100_optional")
    split = corpus.pass_("es100_optional", "Split", "P0")
    assert list(split["skipped_dialects"]) == ["100es"]
    assert "100es" not in split["stages"]["frag"]["files"]
    assert [w["code"] for w in entry["warnings"]] == ["FX5004"]
    normals = corpus.pass_("es100_optional", "Normals", "P0")
    assert "skipped_dialects" not in normals  # the non-square product was lowered
    vert = corpus.text("es100_optional/Normals/P0/vert.100es.glsl")
    assert "mat3x4" not in vert and "mat4(" in vert


def test_windows_1252_source(corpus: CorpusBuild) -> None:
    warnings = corpus.entry("windows_1252")["warnings"]
    assert warnings == [
        {
            "file": "windows_1252.fx",
            "line": 1,
            "col": 4,
            "code": "FX1006",
            "message": "not UTF-8 (byte 0x93): read as Windows-1252, as fxc reads the ANSI code "
            "page; save the file as UTF-8 to silence this",
        }
    ]


def test_shared_registers(corpus: CorpusBuild) -> None:
    samplers = {s["name"]: s["register"] for s in corpus.entry("shared_registers")["samplers"]}
    assert samplers == {"SceneSampler": "s0", "MaskSampler": "s1", "OverlaySampler": "s0"}
    frag = corpus.text("shared_registers/Overlay/P0/frag.450.glsl")
    assert "OverlaySampler" in frag and "SceneSampler" not in frag


def test_sas_annotations_kept(corpus: CorpusBuild) -> None:
    entry = corpus.entry("sas")
    t = entry["techniques"][0]
    assert t["annotations"]["Script"] == (
        "RenderColorTarget0=SceneMap;ClearSetColor=ClearColor;Clear=Color;"
        "ScriptExternal=color;Pass=Glow;"
    )
    assert t["passes"][0]["annotations"]["Script"] == "RenderColorTarget0=;Draw=Buffer;"
    script = next(u for u in entry["uniforms"] if u["name"] == "Script")
    assert (
        script["semantic"] == "STANDARDSGLOBAL" and script["annotations"]["ScriptClass"] == "scene"
    )
    glow = next(u for u in entry["uniforms"] if u["name"] == "GlowStrength")
    assert glow["annotations"]["UIName"] == "Glow strength"
    assert entry["textures"][0]["annotations"]["Format"] == "A8R8G8B8"


def test_profiles_mix(corpus: CorpusBuild) -> None:
    profiles = {
        (t["name"], p["name"]): (p["stages"]["vert"]["profile"], p["stages"]["frag"]["profile"])
        for t in corpus.entry("profiles_mix")["techniques"]
        for p in t["passes"]
    }
    assert profiles == {
        ("SM1", "pass0"): ("vs_1_1", "ps_1_4"),
        ("SM2x", "A"): ("vs_2_0", "ps_2_b"),
        ("SM2x", "B"): ("vs_2_0", "ps_2_a"),
        ("Level9", "P0"): ("vs_4_0_level_9_1", "ps_4_0_level_9_3"),
    }


@pytest.mark.parametrize("backend", BACKENDS)
def test_real_world_renders(
    request: pytest.FixtureRequest, corpus: CorpusBuild, backend: str
) -> None:
    """VPOS is the integer pixel position (it picks texel x of a 64-texel ramp), a
    dynamic subscript inside the float3 Gains works on GLSL 120's flattened block,
    the cbuffer members are ordinary parameters, POSITION1 arrives."""
    from toolchain.engines.base import Texture

    ramp = np.zeros((1, 64, 4), np.uint8)
    ramp[0, :, 0] = np.arange(64) * 4
    ramp[0, :, 1] = 255 - np.arange(64) * 4
    ramp[0, :, 3] = 255
    zero = _const([0.0, 0.0, 0.0, 0.0])
    block = _uniforms(
        corpus,
        "real_world",
        {
            "WorldViewProj": np.eye(4),
            "Gains": [0.1, 0.5, 0.9],
            "Channel": 2.0,
            "Center": [0.5, 0.5],
        },
    )
    dialect = "120" if backend == "gl120" else "330"
    draw = _draw(
        corpus,
        "real_world/Morph/P0",
        dialect,
        vertices={"POSITION0": QUAD, "POSITION1": QUAD, "NORMAL0": zero[:, :3], "TANGENT0": zero},
        uniform_block=block,
    )
    draw.width, draw.height = 16, 4
    sampler = corpus.entry("real_world")["samplers"][0]
    draw.textures = [
        Texture(
            sampler["glsl_name"], sampler["binding"], ramp, min_filter="point", mag_filter="point"
        )
    ]
    rgba = _engine(request, backend).render(draw).rgba.astype(int)
    x = np.arange(16)
    want = np.stack([x * 4 * 0.9, (255 - x * 4) * 0.9, np.zeros(16)], axis=1)
    for row in rgba:
        assert np.abs(row[:, :3] - np.round(want)).max() <= 1, row[:, :3]


def test_snapshots_with_other_tool_versions_still_compare_the_units(corpus: CorpusBuild) -> None:
    """What the golden tests check on a machine with other tool versions: GLSL and
    SPIR-V changes pass, a changed translation unit or manifest entry does not."""
    if UPDATE:
        pytest.skip("compare_or_update writes snapshots under LANTERN_UPDATE_GOLDEN")
    expected = expected_golden(corpus, "colors")
    glsl = next(rel for rel in expected if rel.endswith(".330.glsl"))
    spirv_cross_rewrote = {**expected, glsl: expected[glsl] + b"// another SPIRV-Cross\n"}
    compare_or_update(GOLDEN / "colors", spirv_cross_rewrote, exact=False)
    unit = next(rel for rel in expected if rel.endswith("frag.hlsl"))
    for changed in (
        {**expected, unit: expected[unit] + b"// a translation change\n"},
        {
            **expected,
            "manifest.json": expected["manifest.json"].replace(b'"offset": 0', b'"offset": 16', 1),
        },
    ):
        with pytest.raises(AssertionError):
            compare_or_update(GOLDEN / "colors", changed, exact=False)
