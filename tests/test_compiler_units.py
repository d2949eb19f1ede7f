"""Small in-process tests of compiler pieces the corpus and CLI tests lean on."""

from __future__ import annotations

import os
import stat
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from toolchain.compile import pipeline, tools
from toolchain.diagnostics import EnvironmentProblem, LanternError
from toolchain.frontend.effect import _combined_filter, load_effect
from toolchain.frontend.preprocessor import Preprocessor
from toolchain.frontend.types import storage_type
from toolchain.translate.semantics import block_member
from toolchain.translate.unit import std140_shape

# -- effect layer ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("MIN_MAG_MIP_LINEAR", ("linear", "linear", "linear")),
        ("MIN_MAG_MIP_POINT", ("point", "point", "point")),
        ("MIN_MAG_LINEAR_MIP_POINT", ("linear", "linear", "point")),
        ("MIN_POINT_MAG_LINEAR_MIP_POINT", ("point", "linear", "point")),
        ("MIN_LINEAR_MAG_MIP_POINT", ("linear", "point", "point")),
        ("MIN_POINT_MAG_MIP_LINEAR", ("point", "linear", "linear")),
        ("COMPARISON_MIN_MAG_MIP_LINEAR", ("linear", "linear", "linear")),
        ("anisotropic", ("linear", "linear", "linear")),
        ("Min_Mag_Mip_Point", ("point", "point", "point")),
        ("LINEAR", ("linear", "linear", "linear")),  # MonoGame's one-word shorthand
        ("Point", ("point", "point", "point")),
    ],
)
def test_combined_filter(name: str, expected: tuple[str, str, str]) -> None:
    got = _combined_filter(name)
    assert got is not None
    assert (got["min_filter"], got["mag_filter"], got["mip_filter"]) == expected


@pytest.mark.parametrize(
    "name",
    ["LINEAR_POINT", "MIN_LINEAR", "MAG_MIN_MIP_POINT", "MIN_MAG_MIP", "MIN_MIN_MAG_MIP_POINT"],
)
def test_combined_filter_rejects(name: str) -> None:
    assert _combined_filter(name) is None


def _effect(tmp_path: Path, text: str, name: str = "e.fx") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


TRIVIAL = """
float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS() : COLOR { return 1; }
technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
"""


def test_array_size_may_name_a_constant(tmp_path: Path) -> None:
    text = "static const int N = 3;\nconst int M = N + 1;\nfloat4 a[M];\nfloat b[N * 2];\n"
    effect = load_effect(_effect(tmp_path, text + TRIVIAL), tmp_path, "0")
    assert {u.name: u.array for u in effect.uniforms} == {"a": [4], "b": [6]}


def test_array_size_naming_a_parameter_is_an_error(tmp_path: Path) -> None:
    text = "int count = 2;\nfloat4 a[count];\n" + TRIVIAL
    with pytest.raises(LanternError) as info:
        load_effect(_effect(tmp_path, text), tmp_path, "0")
    assert [str(d) for d in info.value.diagnostics] == [
        f"{_display(tmp_path)}/e.fx:2:10: error: array size must be a positive integer "
        "constant [FX2003]"
    ]


def _display(path: Path) -> str:
    rel = os.path.relpath(path, Path.cwd())
    return str(path) if rel.startswith("..") else rel


def test_file_macro_is_relative_to_the_source_root(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "inc.fxh").write_text("string where = __FILE__;\n")
    main = _effect(tmp_path, '#include "sub/inc.fxh"\nstring here = __FILE__;\n')
    pp = Preprocessor(tmp_path, "0").run(main)
    strings = [t.text for t in pp.tokens if t.kind == "str"]
    assert strings == ['"sub/inc.fxh"', '"e.fx"']


def test_end_of_file_is_after_the_last_token(tmp_path: Path) -> None:
    with pytest.raises(LanternError) as info:
        load_effect(_effect(tmp_path, "float4 tint\n\n"), tmp_path, "0")
    (d,) = info.value.diagnostics
    assert (d.coord.line, d.coord.col, d.code) == (1, 12, "FX2001")
    assert d.message == "expected ';' after the declaration, found the end of the file"


def test_conditionals(tmp_path: Path) -> None:
    text = (
        """
#define A 2
#if A == 1
#error one
#elif A == 2
  #ifdef B
  #error B
  #elif defined A && !defined(B)
float4 picked;
  #else
  #error else
  #endif
#else
#error two
#endif
#if 0
#if garbage ( ( (
#endif
#endif
"""
        + TRIVIAL
    )
    effect = load_effect(_effect(tmp_path, text), tmp_path, "0")
    assert [u.name for u in effect.uniforms] == ["picked"]


# -- translation -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("hlsl", "stored"),
    [
        ("float4", "float4"),
        ("bool", "float"),
        ("int3", "float3"),
        ("half4x4", "float4x4"),
        ("uint2", "float2"),
        ("float4x4", "float4x4"),
        ("sampler2D", "sampler2D"),
        ("MyStruct", "MyStruct"),
    ],
)
def test_storage_type(hlsl: str, stored: str) -> None:
    assert storage_type(hlsl) == stored


@pytest.mark.parametrize(
    ("type_", "array", "member"),
    [
        ("int", [], "lantern_n"),
        ("bool", [], "lantern_n"),
        ("uint3", [], "lantern_n"),
        ("int", [4], "n"),  # arrays keep their name (and the float type)
        ("float", [], "n"),
        ("half2", [], "n"),
        ("int4x4", [], "n"),
    ],
)
def test_block_member(type_: str, array: list[int], member: str) -> None:
    assert block_member("n", type_, array) == member


@pytest.mark.parametrize(
    ("type_", "array", "row_major", "shape"),
    [
        ("float", [], False, (4, 4)),
        ("float2", [], False, (8, 8)),
        ("float3", [], False, (16, 12)),
        ("float4", [], False, (16, 16)),
        ("float4x4", [], False, (16, 64)),
        ("float3x3", [], False, (16, 48)),
        ("float4x3", [], False, (16, 48)),  # column_major: 3 columns of 4
        ("float4x3", [], True, (16, 64)),  # row_major: 4 rows of 3
        ("float", [4], False, (16, 64)),
        ("float2", [2, 3], False, (16, 96)),
        ("float4x4", [2], False, (16, 128)),
        ("Colour", [], False, None),
    ],
)
def test_std140_shape(
    type_: str, array: list[int], row_major: bool, shape: tuple[int, int] | None
) -> None:
    assert std140_shape(type_, array, row_major) == shape


def test_packoffsets_follow_std140(tmp_path: Path) -> None:
    from toolchain.translate.unit import translate_pass

    text = "float a;\nfloat3 b;\nfloat2 c;\nfloat d;\nfloat e[2];\nfloat3x3 m;\nfloat g;\n"
    body = TRIVIAL.replace("return 1;", "return a + b.x + c.x + d + e[1] + m[0].x + g;")
    effect = load_effect(_effect(tmp_path, text + body), tmp_path, "0")
    t = effect.techniques[0]
    unit = translate_pass(effect, t, t.passes[0], "0")["frag"].text
    for decl in (
        "float a : packoffset(c0.x);",
        "float3 b : packoffset(c1.x);",
        "float2 c : packoffset(c2.x);",
        "float d : packoffset(c2.z);",
        "float e[2] : packoffset(c3.x);",
        "float3x3 m : packoffset(c5.x);",
        "float g : packoffset(c8.x);",
    ):
        assert decl in unit


# -- GLSL fix-ups ------------------------------------------------------------------

ES100 = """#version 100
precision mediump float;
precision highp int;

const vec2 _61[3] = vec2[](vec2(-2.0, 0.0), vec2(0.0), vec2(1.0, max(0.0, 1.0)));
const float _80[2] = float[](0.25, 0.75);

varying highp vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4(_61[1] * _80[0], 0.0, 1.0);
    gl_FragDepth = 0.5;
}
"""


def test_es100_fixups() -> None:
    text = pipeline.dialect_fixups("100es", "frag", ES100)
    assert "[](" not in text
    assert "\nvec2 _61[3];\nfloat _80[2];\n" in text
    assert (
        "void main()\n{\n"
        "    _61[0] = vec2(-2.0, 0.0);\n"
        "    _61[1] = vec2(0.0);\n"
        "    _61[2] = vec2(1.0, max(0.0, 1.0));\n"
        "    _80[0] = 0.25;\n"
        "    _80[1] = 0.75;\n"
        "    gl_FragData[0]"
    ) in text
    assert text.startswith("#version 100\n#extension GL_EXT_frag_depth : require\n")
    assert "gl_FragDepthEXT = 0.5;" in text
    # The other dialects are left alone.
    assert pipeline.dialect_fixups("120", "frag", ES100) == ES100


def test_texture_lod_extension_for_glsl120_vertex_shaders() -> None:
    src = "#version 120\nvoid main() { gl_Position = texture2DLod(s, uv, 0.0); }\n"
    fixed = pipeline.dialect_fixups("120", "vert", src)
    assert fixed.splitlines()[1] == "#extension GL_ARB_shader_texture_lod : enable"
    assert pipeline.dialect_fixups("120", "vert", fixed) == fixed
    assert pipeline.dialect_fixups("330", "vert", src) == src


def test_glslang_column_from_the_quoted_token() -> None:
    text = "float4 PS() : COLOR\n{\n    c.rgb *= brightness;\n}\n"
    assert pipeline._token_column(text, 3, "'brightness' : unknown variable") == 14
    assert pipeline._token_column(text, 3, "'' : syntax error") is None
    assert pipeline._token_column(text, 3, "'missing' : unknown variable") is None
    assert pipeline._token_column(text, 99, "'c' : x") is None


# -- tools -------------------------------------------------------------------------


def _script(folder: Path, body: str) -> Path:
    path = folder / "tool.sh"
    path.write_text(f"#!/bin/sh\n{body}\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


SetTool = Callable[[object], None]


@pytest.fixture
def fake_glslang(monkeypatch: pytest.MonkeyPatch) -> Iterator[SetTool]:
    """Point LANTERN_GLSLANGVALIDATOR at a path (``tools.find`` caches: cleared)."""
    tools.find.cache_clear()
    yield lambda path: monkeypatch.setenv("LANTERN_GLSLANGVALIDATOR", str(path))
    tools.find.cache_clear()


def test_tool_crash(tmp_path: Path, fake_glslang: SetTool) -> None:
    fake_glslang(_script(tmp_path, "kill -ABRT $$"))
    with pytest.raises(tools.ToolFailure, match=r"^glslangValidator crashed \(SIGABRT\)$"):
        tools.run("glslangValidator", [])


def test_tool_wrapper_exit_code_is_a_crash(tmp_path: Path, fake_glslang: SetTool) -> None:
    fake_glslang(_script(tmp_path, "exit 139"))
    with pytest.raises(tools.ToolFailure, match=r"crashed \(SIGSEGV\)"):
        tools.run("glslangValidator", [])


def test_tool_ordinary_failure_is_not_a_crash(tmp_path: Path, fake_glslang: SetTool) -> None:
    fake_glslang(_script(tmp_path, "echo oops >&2; exit 2"))
    result = tools.run("glslangValidator", [])
    assert (result.returncode, result.stderr) == (2, "oops\n")


def test_tool_timeout_stops_the_whole_group(
    tmp_path: Path, fake_glslang: SetTool, monkeypatch: pytest.MonkeyPatch
) -> None:
    marker = tmp_path / "survived"
    # The child would outlive its parent shell unless the whole group is killed.
    fake_glslang(_script(tmp_path, f"(sleep 2; touch {marker}) &\nsleep 30"))
    monkeypatch.setenv("LANTERN_TOOL_TIMEOUT", "0.5")
    with pytest.raises(tools.ToolFailure, match=r"did not finish within 0.5 s and was stopped"):
        tools.run("glslangValidator", [])
    time.sleep(2.5)  # the marker's time has passed (1.5 s of slack for a loaded machine)
    assert not marker.exists()


def test_tool_override_must_exist(fake_glslang: SetTool) -> None:
    fake_glslang("/nonexistent/glslangValidator")
    with pytest.raises(EnvironmentProblem) as info:
        tools.find("glslangValidator")
    assert "glslang-tools" in str(info.value) and info.value.code == "FX9001"


def test_tool_override_relative_path(
    tmp_path: Path, fake_glslang: SetTool, monkeypatch: pytest.MonkeyPatch
) -> None:
    _script(tmp_path, "echo hi")
    monkeypatch.chdir(tmp_path)
    fake_glslang("./tool.sh")
    assert tools.find("glslangValidator") == str(tmp_path / "tool.sh")
    assert tools.run("glslangValidator", [], cwd=Path("/")).stdout == "hi\n"


@pytest.mark.parametrize("value", ["0", "-1", "soon", "inf", "nan"])
def test_bad_timeouts(monkeypatch: pytest.MonkeyPatch, value: str) -> None:
    monkeypatch.setenv("LANTERN_TOOL_TIMEOUT", value)
    with pytest.raises(EnvironmentProblem, match="LANTERN_TOOL_TIMEOUT"):
        tools.timeout_s()


def test_timeout_default(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("LANTERN_TOOL_TIMEOUT", raising=False)
    assert tools.timeout_s() == tools.DEFAULT_TIMEOUT_S
    monkeypatch.setenv("LANTERN_TOOL_TIMEOUT", "2.5")
    assert tools.timeout_s() == 2.5


def test_glslang_messages_map_to_the_effect(tmp_path: Path) -> None:
    effect = load_effect(_effect(tmp_path, TRIVIAL), tmp_path, "0")
    p = effect.techniques[0].passes[0]
    display = f"{_display(tmp_path)}/e.fx"
    output = (
        "ERROR: e.fx:2:  'VS' : bad thing \n"
        "ERROR: 0:0: 'constructor' : can't convert \n"
        "ERROR: e.fx:2: ';' : Expected \n"
        "e.fx(2): error at column 30, HLSL parsing failed.\n"
        "ERROR: lantern-wrapper:9: 'p_input' : cannot convert \n"
        "ERROR: 4 compilation errors.  No code generated.\n"
    )
    diags = [str(d) for d in pipeline._glslang_diagnostics(effect, p, "frag", output)]
    assert diags == [
        f"{display}:2:8: error: glslang: 'VS' : bad thing [FX4001]",
        f"{display}:3:8: error: glslang: in the entry wrapper of PS: 'p_input' : cannot "
        "convert [FX4001]",
    ]
    only_unplaced = "ERROR: 0:0: 'linker' : oops \nERROR: 1 compilation errors.\n"
    (d,) = pipeline._glslang_diagnostics(effect, p, "frag", only_unplaced)
    assert (d.coord, d.message) == (p.stages["frag"].coord, "glslang: 'linker' : oops")
    (d,) = pipeline._glslang_diagnostics(effect, p, "frag", "Segmentation fault\n")
    assert d.message == "glslang failed: Segmentation fault"


def test_stringising_keeps_the_spelling(tmp_path: Path) -> None:
    main = _effect(tmp_path, '#define S(x) #x\nstring a = S(f(a,  b)+"q\\\\");\n')
    pp = Preprocessor(tmp_path, "0").run(main)
    (string,) = [t.text for t in pp.tokens if t.kind == "str"]
    assert string == r'"f(a, b)+\"q\\\\\""'  # as C: quotes and backslashes escaped


def test_a_duplicate_names_where_the_first_one_is(tmp_path: Path) -> None:
    """Related locations: the error is at the second definition, a note at the first;
    text prints the note on its own line, GitHub appends it, JSON and SARIF list it."""
    import json

    from toolchain.diagnostics import diagnostic_dict, format_diagnostics, sarif_log

    second = TRIVIAL.strip().splitlines()[-1]
    with pytest.raises(LanternError) as info:
        load_effect(_effect(tmp_path, TRIVIAL + second + "\n"), tmp_path, "0")
    (d,) = info.value.diagnostics
    name = f"{_display(tmp_path)}/e.fx"
    assert str(d) == (
        f"{name}:5:1: error: technique T is defined more than once [FX3009]\n"
        f"{name}:4:1: note: first defined here"
    )
    github = format_diagnostics([d], "github")
    assert github.count("\n") == 1 and f"(first defined here: {name}:4:1)" in github
    assert diagnostic_dict(d)["related"] == [
        {"file": name, "line": 4, "col": 1, "message": "first defined here"}
    ]
    (result,) = sarif_log([d], "0")["runs"][0]["results"]
    (rel,) = result["relatedLocations"]
    assert rel["physicalLocation"]["region"]["startLine"] == 4
    assert rel["message"]["text"] == "first defined here"
    assert json.loads(format_diagnostics([d], "json"))[0]["related"][0]["line"] == 4


def test_a_bare_sprite_sampler_is_sprite_batchs_linear_clamp(tmp_path: Path) -> None:
    """A sampler without sampler_state keeps the device's states: LinearClamp on s0
    when SpriteBatch draws the pass (pixel-shader-only), D3D9's defaults elsewhere."""
    text = """
sampler TextureSampler : register(s0);
sampler Other : register(s1);
sampler Stated : register(s2) = sampler_state { AddressU = Mirror; };
float4 SpritePS(float2 uv : TEXCOORD0) : COLOR0
{
    return tex2D(TextureSampler, uv) * tex2D(Other, uv) * tex2D(Stated, uv);
}
float4 VS(float4 p : POSITION0, inout float2 uv : TEXCOORD0) : POSITION0 { return p; }
float4 MeshPS(float2 uv : TEXCOORD0) : COLOR0 { return tex2D(Other, uv); }
technique Sprite { pass P { PixelShader = compile ps_2_0 SpritePS(); } }
technique Mesh { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 MeshPS(); } }
"""
    effect = load_effect(_effect(tmp_path, text), tmp_path, "0")
    states = {s.name: s.states for s in effect.samplers}
    picked = ("min_filter", "mag_filter", "mip_filter", "address_u", "address_v")
    assert [states["TextureSampler"][k] for k in picked] == [
        "linear", "linear", "none", "clamp", "clamp"
    ]  # fmt: skip
    assert [states["Other"][k] for k in picked] == ["point", "point", "none", "wrap", "wrap"]
    assert [states["Stated"][k] for k in picked] == ["point", "point", "none", "mirror", "wrap"]
