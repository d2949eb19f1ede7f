"""Profile rules (``translate.profile_rules``, ``compile.slots``): each rule once at
its limit (no diagnostic) and once one over it (the message and the line).

The rules that read the effect run in-process through ``translate_pass``; the
instruction-slot rule needs the real glslang, so it goes through the CLI.
"""

from __future__ import annotations

import json
import subprocess
from collections.abc import Callable
from pathlib import Path

import pytest

from toolchain.diagnostics import Diagnostic, LanternError
from toolchain.frontend.effect import load_effect
from toolchain.frontend.profiles import PROFILES
from toolchain.translate.unit import translate_pass

RunLantern = Callable[..., "subprocess.CompletedProcess[str]"]
VS = "float4 VS(float4 p : POSITION) : POSITION { return p; }\n"


def diagnostics(tmp_path: Path, text: str, mode: str = "error") -> list[Diagnostic]:
    path = tmp_path / "rules.fx"
    path.write_text(text)
    effect = load_effect(path, tmp_path, "0")
    found: list[Diagnostic] = []
    for t in effect.techniques:
        for p in t.passes:
            try:
                translate_pass(effect, t, p, "0", mode)
            except LanternError as exc:
                found += exc.diagnostics
    return found + [w for w in effect.warnings if w.code.startswith("FX8")]


def lines(diags: list[Diagnostic]) -> list[tuple[int, str, str]]:
    return [(d.coord.line, d.code, d.message) for d in diags]


def pixel(body: str, profile: str, params: str = "float2 uv : TEXCOORD0", vs: str = "") -> str:
    return (
        f"sampler S : register(s0);\nfloat4 PS({params}) : COLOR0\n{{\n{body}\n}}\n"
        f"{vs}technique T {{ pass P {{ {'VertexShader = compile vs_3_0 VS(); ' if vs else ''}"
        f"PixelShader = compile {profile} PS(); }} }}\n"
    )


# -- FX8001 intrinsics -----------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "ok", "over", "need"),
    [
        ("ddx(uv).xyxy", "ps_2_a", "ps_2_0", "ps_2_a or ps_2_x or ps_3_0"),
        ("tex2Dgrad(S, uv, uv, uv)", "ps_3_0", "ps_2_b", "ps_2_a or ps_2_x or ps_3_0"),
        ("tex2Dlod(S, float4(uv, 0, 0))", "ps_3_0", "ps_2_a", "ps_3_0"),
        ("fwidth(uv).xyxy", "ps_2_x", "ps_4_0_level_9_3", "ps_2_a or ps_2_x or ps_3_0"),
    ],
)
def test_pixel_intrinsics(tmp_path: Path, call: str, ok: str, over: str, need: str) -> None:
    body = f"    return {call};"
    assert diagnostics(tmp_path, pixel(body, ok)) == []
    name = call.split("(")[0]
    held = f" (held to {PROFILES[over].like})" if PROFILES[over].like else ""
    assert lines(diagnostics(tmp_path, pixel(body, over))) == [
        (4, "FX8001", f"{name} needs {need}; this pass compiles PS with {over}{held}")
    ]


def test_vertex_texture_fetch(tmp_path: Path) -> None:
    def effect(lookup: str, profile: str) -> str:
        return (
            "sampler H : register(s0);\n"
            "float4 VS(float4 p : POSITION) : POSITION\n"
            f"{{\n    return p + {lookup};\n}}\n"
            "float4 PS() : COLOR0 { return 1; }\n"
            f"technique T {{ pass P {{ VertexShader = compile {profile} VS(); "
            f"PixelShader = compile {'ps_3_0' if profile == 'vs_3_0' else 'ps_2_0'} PS(); }} }}\n"
        )

    assert diagnostics(tmp_path, effect("tex2Dlod(H, float4(p.xy, 0, 0))", "vs_3_0")) == []
    assert lines(diagnostics(tmp_path, effect("tex2Dlod(H, float4(p.xy, 0, 0))", "vs_2_0"))) == [
        (4, "FX8001", "tex2Dlod needs vs_3_0; this pass compiles VS with vs_2_0")
    ]
    assert lines(diagnostics(tmp_path, effect("tex2D(H, p.xy)", "vs_3_0"))) == [
        (
            4,
            "FX8001",
            "tex2D is not available in vertex shaders (vertex shaders have no derivatives; "
            "use tex2Dlod in vs_3_0); this pass compiles VS with vs_3_0",
        )
    ]


# -- FX8002 loops ------------------------------------------------------------------


LOOP = "    float4 c = 0;\n    for (int i = 0; i < {bound}; i++)\n        c += tex2D(S, uv * i);\n    return c;"


def test_loop_bound_known_when_compiling(tmp_path: Path) -> None:
    literal = LOOP.format(bound="4")
    assert diagnostics(tmp_path, pixel(literal, "ps_2_0")) == []
    param = "int Count;\n" + pixel(LOOP.format(bound="Count"), "ps_2_0")
    assert lines(diagnostics(tmp_path, param)) == [
        (
            6,
            "FX8002",
            "the loop's bound Count is a parameter, but ps_2_0 has no flow control: fxc must "
            "unroll the loop and needs a bound known when compiling (a literal, a #define, a "
            "static const, or a uniform argument of the compile); this pass compiles PS with "
            "ps_2_0",
        )
    ]
    assert diagnostics(tmp_path, param.replace("ps_2_0", "ps_2_a")) == []  # flow control
    attribute = pixel("    [loop] " + LOOP.format(bound="4").lstrip(), "ps_2_b")
    assert [(line, code) for line, code, _ in lines(diagnostics(tmp_path, attribute))] == [
        (4, "FX8002")
    ]


def test_uniform_argument_bound_is_constant(tmp_path: Path) -> None:
    text = (
        "sampler S : register(s0);\n"
        "float4 PS(float2 uv : TEXCOORD0, uniform int taps) : COLOR0\n"
        "{\n" + LOOP.format(bound="taps") + "\n}\n"
        "technique T { pass P { PixelShader = compile ps_2_0 PS(3); } }\n"
    )
    assert diagnostics(tmp_path, text) == []


# -- FX8003 registers ----------------------------------------------------------------


def test_vpos_needs_ps_3_0(tmp_path: Path) -> None:
    params = "float2 at : VPOS"
    body = "    return float4(at, 0, 1);"
    assert diagnostics(tmp_path, pixel(body, "ps_3_0", params)) == []
    text = pixel(body, "ps_2_0", params)
    assert lines(diagnostics(tmp_path, text)) == [
        (2, "FX8003", "VPOS needs ps_3_0; this pass compiles PS with ps_2_0")
    ]


@pytest.mark.parametrize(("profile", "last"), [("ps_1_4", 5), ("ps_2_0", 7)])
def test_texcoord_inputs(tmp_path: Path, profile: str, last: int) -> None:
    def text(n: int) -> str:
        vs = (
            f"void V(float4 p : POSITION, out float4 o : POSITION, out float4 t : TEXCOORD{n})"
            " { o = p; t = p; }\n"
        )
        return (
            vs + f"float4 PS(float4 t : TEXCOORD{n}) : COLOR0 {{ return t; }}\n"
            f"technique T {{ pass P {{ VertexShader = compile vs_2_0 V(); "
            f"PixelShader = compile {profile} PS(); }} }}\n"
        )

    assert diagnostics(tmp_path, text(last)) == []
    over = last + 1
    expected = [
        (
            2,
            "FX8003",
            f"TEXCOORD{over}: {profile} has TEXCOORD inputs 0 to {last}; this pass "
            f"compiles PS with {profile}",
        )
    ]
    if over >= 8:  # vs_2_0 has no TEXCOORD8 output either
        expected.insert(
            0,
            (
                1,
                "FX8003",
                f"TEXCOORD{over}: vs_2_0 has TEXCOORD outputs 0 to 7; this pass compiles VS "
                "with vs_2_0",
            ),
        )
    assert lines(diagnostics(tmp_path, text(over))) == expected


def test_render_targets_of_ps_1_x(tmp_path: Path) -> None:
    def text(outputs: str) -> str:
        return (
            VS + f"void PS({outputs}) {{ c0 = 1; }}\n"
            "technique T { pass P { VertexShader = compile vs_1_1 VS(); "
            "PixelShader = compile ps_1_4 PS(); } }\n"
        )

    assert diagnostics(tmp_path, text("out float4 c0 : COLOR0")) == []
    found = lines(diagnostics(tmp_path, text("out float4 c0 : COLOR0, out float4 c1 : COLOR1")))
    assert found == [
        (2, "FX8003", "COLOR1: ps_1_4 writes 1 render target(s); this pass compiles PS with ps_1_4")
    ]


# -- FX8004 / FX8005 resources ---------------------------------------------------------


def test_float_constants(tmp_path: Path) -> None:
    def text(n: int) -> str:
        return f"float4 Table[{n}];\n" + pixel(
            f"    return Table[(int)uv.x] + Table[{n - 1}];", "ps_2_0"
        )

    assert diagnostics(tmp_path, text(32)) == []
    assert lines(diagnostics(tmp_path, text(33))) == [
        (
            3,
            "FX8004",
            "the parameters this shader reads take 33 float constant registers; ps_2_0 has 32; "
            "this pass compiles PS with ps_2_0",
        )
    ]


def test_samplers(tmp_path: Path) -> None:
    def text(n: int) -> str:
        decls = "".join(f"sampler S{i} : register(s{i});\n" for i in range(n))
        taps = " + ".join(f"tex2D(S{i}, uv)" for i in range(n))
        return (
            decls + VS + f"float4 PS(float2 uv : TEXCOORD0) : COLOR0 {{ return {taps}; }}\n"
            "technique T { pass P { VertexShader = compile vs_1_1 VS(); "
            "PixelShader = compile ps_1_4 PS(); } }\n"
        )

    assert not [d for d in diagnostics(tmp_path, text(6)) if d.code == "FX8005"]
    found = [d for d in diagnostics(tmp_path, text(7)) if d.code == "FX8005"]
    assert lines(found) == [
        (7, "FX8005", "7 samplers: ps_1_4 has 6; this pass compiles PS with ps_1_4")
    ]


# -- modes ---------------------------------------------------------------------------


def test_warn_off_and_pragma(tmp_path: Path) -> None:
    text = pixel("    return ddx(uv).xyxy;", "ps_2_0")
    assert [d.severity for d in diagnostics(tmp_path, text, "warn")] == ["warning"]
    assert diagnostics(tmp_path, text, "off") == []
    assert diagnostics(tmp_path, "#pragma lantern profile_rules(off)\n" + text) == []
    warned = diagnostics(tmp_path, "#pragma lantern profile_rules(warn)\n" + text)
    assert [(d.code, d.severity) for d in warned] == [("FX8001", "warning")]
    with pytest.raises(LanternError) as bad:
        diagnostics(tmp_path, "#pragma lantern profile_rules(maybe)\n" + text)
    assert bad.value.diagnostics[0].code == "FX1117"


# -- FX8006 instruction slots (real glslang) ---------------------------------------------


def _taps(n: int, profile: str) -> str:
    return (
        "sampler S : register(s0);\n"
        "float4 PS(float2 uv : TEXCOORD0) : COLOR0\n{\n    float4 c = 0;\n"
        f"    for (int i = 0; i < {n}; i++)\n        c += tex2D(S, uv + i * 0.01);\n"
        f"    return c;\n}}\ntechnique T {{ pass P {{ PixelShader = compile {profile} PS(); }} }}\n"
    )


def test_instruction_slots(tmp_path: Path, lantern_cli: RunLantern) -> None:
    """ps_2_b shares 512 slots; each tap is a sample and 3 arithmetic (mul, add,
    add), so 179 taps estimate 716 (lower bound 511) and 180 estimate 720 (514)."""
    src = tmp_path / "taps.fx"
    src.write_text(_taps(179, "ps_2_b"))
    result = lantern_cli(["compile", str(src), "--out", "out"], tmp_path)
    assert result.returncode == 0, result.stderr
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text())
    slots = manifest["effects"]["taps"]["techniques"][0]["passes"][0]["stages"]["frag"]["slots"]
    assert slots == {"arithmetic": 537, "texture": 179, "limit": 512, "loops_known": True}
    src.write_text(_taps(180, "ps_2_b"))
    result = lantern_cli(["compile", str(src), "--out", "out"], tmp_path)
    assert result.returncode == 1
    assert result.stderr == (
        "taps.fx:9:38: error: about 720 instruction slots (fxc's count is at least 514 by "
        "lantern's estimate); ps_2_b has 512; this pass compiles PS with ps_2_b [FX8006]\n"
    )
