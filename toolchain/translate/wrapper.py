"""The generated entry wrapper of each stage.

fxc entry points take structs, scalar parameters with semantics, ``out``
parameters and ``uniform`` parameters bound by ``compile ps_2_0 F(args)``.
glslang maps only a few of these forms correctly (an ``out`` parameter is
the position only when spelled exactly ``POSITION``), so lantern calls the
user's function from a wrapper ``lantern_main`` whose parameters are flat:
one per semantic, named after it (``a_POSITION0``, ``v_TEXCOORD0``,
``o_COLOR0``) so SPIRV-Cross emits the same varying names in both stages,
each with an explicit location from ``semantics``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from toolchain.diagnostics import Coord, Diagnostic
from toolchain.frontend import ast
from toolchain.frontend.effect import Effect, Stage, render_value
from toolchain.translate.semantics import (
    SWIZZLE,
    VARYING_LOCATIONS,
    VERTEX_INPUT_LOCATIONS,
    canonical,
    components,
)

SM2_VERTEX_PROFILES = {"vs_1_1", "vs_2_0", "vs_2_a", "vs_2_x"}


@dataclass
class Slot:
    """One value crossing the stage boundary."""

    semantic: str  # canonical, e.g. TEXCOORD0
    type: str  # HLSL type as the entry function declares it
    path: str  # how the wrapper reaches it, e.g. "r.TexCoord" or "p_input.Pos"
    coord: Coord


@dataclass
class Signature:
    function: ast.Function
    inputs: list[Slot] = field(default_factory=list)
    outputs: list[Slot] = field(default_factory=list)
    locals: list[tuple[str, str]] = field(
        default_factory=list
    )  # (type, name) declared before the call
    call_args: list[str] = field(default_factory=list)
    returns: str | None = None  # type of the return value when it is captured


@dataclass
class WrapperParam:
    direction: str  # "in" | "out"
    type: str
    name: str
    semantic: str  # as glslang should see it
    location: int | None  # None for builtins


@dataclass
class Wrapper:
    params: list[WrapperParam]
    body: list[str]


def signature(effect: Effect, stage: Stage, errors: list[Diagnostic]) -> Signature:
    fn = stage.entry
    sig = Signature(fn)
    uniform_params = [p for p in fn.params if "uniform" in p.modifiers]
    args = list(stage.args)
    if len(args) > len(uniform_params):
        errors.append(
            Diagnostic(
                stage.coord,
                f"{fn.name} takes {len(uniform_params)} uniform parameter(s), "
                f"compile passes {len(args)}",
                "FX3007",
            )
        )
        return sig
    for p in fn.params:
        if "uniform" in p.modifiers:
            if args:
                sig.call_args.append(render_value(args.pop(0)))
            elif p.default is not None:
                sig.call_args.append(render_value(p.default))
            else:
                errors.append(
                    Diagnostic(
                        stage.coord,
                        f"compile {fn.name}(...) gives no value for uniform parameter {p.name}",
                        "FX3007",
                    )
                )
                sig.call_args.append("0")
            continue
        direction = "out" if "out" in p.modifiers else "in"
        if "inout" in p.modifiers:
            errors.append(
                Diagnostic(
                    p.coord,
                    f"inout parameter {p.name} of entry {fn.name} is not supported",
                    "FX3021",
                )
            )  # noqa: E501
            continue
        local = f"p_{p.name}"
        sig.locals.append((p.type.name + "".join(f"[{n}]" for n in p.array), local))
        sig.call_args.append(local)
        target = sig.inputs if direction == "in" else sig.outputs
        _collect(
            effect,
            p.type.name,
            p.semantic,
            local,
            p.coord,
            target,
            errors,
            f"parameter {p.name} of {fn.name}",
        )
    if fn.return_type.name != "void":
        sig.returns = fn.return_type.name
        _collect(
            effect,
            fn.return_type.name,
            fn.return_semantic,
            "r",
            fn.coord,
            sig.outputs,
            errors,
            f"the return value of {fn.name}",
        )
    return sig


def _collect(
    effect: Effect,
    type_name: str,
    semantic: str | None,
    path: str,
    coord: Coord,
    out: list[Slot],
    errors: list[Diagnostic],
    what: str,
) -> None:
    struct = effect.structs.get(type_name)
    if struct is not None:
        for f in struct.fields:
            if f.semantic is None:
                errors.append(
                    Diagnostic(
                        f.coord,
                        f"field {f.name} of {struct.name} (used by {what}) has no semantic",
                        "FX3020",
                    )
                )  # noqa: E501
                continue
            if f.type.name in effect.structs:
                errors.append(
                    Diagnostic(
                        f.coord,
                        f"nested struct field {f.name} in an entry signature is not supported",
                        "FX3021",
                    )
                )  # noqa: E501
                continue
            out.append(Slot(canonical(f.semantic), f.type.name, f"{path}.{f.name}", f.coord))
        return
    if semantic is None:
        errors.append(Diagnostic(coord, f"{what} has no semantic", "FX3020"))
        return
    out.append(Slot(canonical(semantic), type_name, path, coord))


def _is_position(semantic: str) -> bool:
    return re.fullmatch(r"POSITION\d+", semantic) is not None


def _vector_check(slot: Slot, what: str, errors: list[Diagnostic]) -> int:
    n = components(slot.type)
    if n is None:
        errors.append(
            Diagnostic(
                slot.coord,
                f"{what} {slot.semantic} has type {slot.type}; only scalars and vectors cross stages",
                "FX3021",
            )
        )  # noqa: E501
        return 4
    return n


def vertex_wrapper(
    sig: Signature, profile: str, errors: list[Diagnostic], read: set[str] | None = None
) -> Wrapper:
    """The vertex stage's wrapper.  ``read``: the semantics the pass's pixel shader
    reads; other outputs are checked but not emitted, so both stages declare the
    same varyings (GL links by name; ES 2.0 guarantees only 8 varying vectors)."""
    params: list[WrapperParam] = []
    body: list[str] = [f"{t} {n};" for t, n in sig.locals]
    seen: set[str] = set()
    for s in sig.inputs:
        if s.semantic not in VERTEX_INPUT_LOCATIONS:
            errors.append(
                Diagnostic(
                    s.coord,
                    f"unsupported vertex input semantic {s.semantic} "
                    f"(supported: {', '.join(VERTEX_INPUT_LOCATIONS)})",
                    "FX3020",
                )
            )
            continue
        if s.semantic in seen:
            errors.append(
                Diagnostic(s.coord, f"vertex input semantic {s.semantic} is used twice", "FX3020")
            )
            continue
        seen.add(s.semantic)
        _vector_check(s, "vertex input", errors)
        name = f"a_{s.semantic}"
        params.append(
            WrapperParam("in", s.type, name, s.semantic, VERTEX_INPUT_LOCATIONS[s.semantic])
        )
        body.append(f"{s.path} = {name};")
    call = f"{sig.function.name}({', '.join(sig.call_args)});"
    body.append(f"{sig.returns} r = {call}" if sig.returns else call)
    has_position = False
    seen.clear()
    for s in sig.outputs:
        if s.semantic in seen:
            errors.append(
                Diagnostic(
                    s.coord, f"vertex output semantic {s.semantic} is written twice", "FX3020"
                )
            )
            continue
        seen.add(s.semantic)
        if _is_position(s.semantic):
            if has_position:
                errors.append(
                    Diagnostic(s.coord, "the vertex shader writes two positions", "FX3020")
                )
                continue
            has_position = True
            params.append(WrapperParam("out", "float4", "lantern_Position", "SV_Position", None))
            body.append(f"lantern_Position = {s.path};")
            continue
        if s.semantic not in VARYING_LOCATIONS:
            errors.append(
                Diagnostic(
                    s.coord,
                    f"unsupported vertex output semantic {s.semantic} "
                    f"(supported: POSITION, {', '.join(VARYING_LOCATIONS)})",
                    "FX3020",
                )
            )
            continue
        _vector_check(s, "vertex output", errors)
        if read is not None and s.semantic not in read:
            continue
        name = f"v_{s.semantic}"
        params.append(WrapperParam("out", s.type, name, s.semantic, VARYING_LOCATIONS[s.semantic]))
        # D3D9 clamps colour interpolators of SM1/SM2 vertex shaders to [0, 1].
        value = (
            f"saturate({s.path})"
            if s.semantic.startswith("COLOR") and profile in SM2_VERTEX_PROFILES
            else s.path
        )
        body.append(f"{name} = {value};")
    if not has_position:
        errors.append(
            Diagnostic(
                sig.function.coord,
                f"vertex shader {sig.function.name} writes no POSITION",
                "FX3020",
            )
        )  # noqa: E501
    return Wrapper(params, body)


def pixel_wrapper(sig: Signature, vs: Signature, errors: list[Diagnostic]) -> Wrapper:
    written = {s.semantic: s for s in vs.outputs if not _is_position(s.semantic)}
    params: list[WrapperParam] = []
    body: list[str] = [f"{t} {n};" for t, n in sig.locals]
    seen: set[str] = set()
    for s in sig.inputs:
        if _is_position(s.semantic):
            body.append(f"{s.path} = ({s.type})0;  // not a varying in SM2/SM3")
            continue
        if s.semantic not in VARYING_LOCATIONS:
            errors.append(
                Diagnostic(
                    s.coord,
                    f"unsupported pixel input semantic {s.semantic} "
                    f"(supported: {', '.join(VARYING_LOCATIONS)})",
                    "FX3020",
                )
            )
            continue
        src = written.get(s.semantic)
        if src is None:
            have = ", ".join(sorted(written)) or "nothing"
            errors.append(
                Diagnostic(
                    s.coord,
                    f"pixel shader {sig.function.name} reads {s.semantic}, but vertex shader "
                    f"{vs.function.name} does not write {s.semantic} (it writes {have})",
                    "FX3023",
                )
            )
            continue
        if s.semantic in seen:
            body.append(f"{s.path} = {_narrow(f'v_{s.semantic}', src, s, errors, sig, vs)};")
            continue
        seen.add(s.semantic)
        name = f"v_{s.semantic}"
        # Declared with the vertex side's type, so GL's by-name linking sees one type.
        params.append(WrapperParam("in", src.type, name, s.semantic, VARYING_LOCATIONS[s.semantic]))
        body.append(f"{s.path} = {_narrow(name, src, s, errors, sig, vs)};")
    call = f"{sig.function.name}({', '.join(sig.call_args)});"
    body.append(f"{sig.returns} r = {call}" if sig.returns else call)
    for s in sig.outputs:
        colour = re.fullmatch(r"COLOR(\d+)", s.semantic)
        if colour:
            index = int(colour.group(1))
            if index > 3:
                errors.append(
                    Diagnostic(
                        s.coord, f"pixel output {s.semantic}: at most COLOR0..COLOR3", "FX3020"
                    )
                )
                continue
            name = f"o_{s.semantic}"
            params.append(WrapperParam("out", "float4", name, f"SV_Target{index}", index))
            n = components(s.type) or 4
            value = (
                s.path if n == 4 else f"float4({s.path}{', 0' * (3 - n)}, 1)" if n < 4 else s.path
            )
            if n == 1:
                value = f"float4({s.path}, 0, 0, 1)"
            body.append(f"{name} = {value};")
        elif s.semantic == "DEPTH0":
            params.append(WrapperParam("out", "float", "o_DEPTH0", "SV_Depth", None))
            body.append(f"o_DEPTH0 = {s.path};")
        else:
            errors.append(
                Diagnostic(
                    s.coord,
                    f"unsupported pixel output semantic {s.semantic} (COLORn or DEPTH)",
                    "FX3020",
                )
            )  # noqa: E501
    if not any(p.name.startswith("o_COLOR") for p in params):
        errors.append(
            Diagnostic(
                sig.function.coord, f"pixel shader {sig.function.name} writes no COLOR", "FX3020"
            )
        )  # noqa: E501
    return Wrapper(params, body)


def _narrow(
    name: str, src: Slot, dst: Slot, errors: list[Diagnostic], ps: Signature, vs: Signature
) -> str:
    have = components(src.type) or 4
    want = components(dst.type) or 4
    if want > have:
        errors.append(
            Diagnostic(
                dst.coord,
                f"pixel shader {ps.function.name} reads {dst.semantic} as {dst.type}, but vertex shader "
                f"{vs.function.name} writes only {src.type}",
                "FX3022",
            )
        )
        return name
    return name if want == have else f"{name}.{SWIZZLE[want]}"
