"""Build the HLSL translation unit of one stage of one pass.

What the unit changes relative to the effect, and why:

* Effect-only syntax (techniques, passes, annotations, ``sampler_state``,
  ``texture`` objects, parameter semantics and initialisers) is removed:
  glslang's DX9-compatible HLSL front end rejects it.
* Every parameter goes into one ``cbuffer Globals`` in declaration order, so
  both stages share one std140 layout.  Uninitialised ``const`` globals are
  kept there as uniforms: glslang would otherwise make them constant zero,
  while fxc treats them as parameters the application sets.
* ``int``, ``bool`` (and ``half``, ``double``) parameters are stored as
  ``float`` of the same shape, as Direct3D 9 keeps them in its float constant
  registers: the std140 block then has one element type, which the flattened
  ``vec4`` register array of GLSL 120 / ES 100 requires, and the application
  writes float32 for every parameter.  The code reads them with HLSL's
  implicit conversions.
* Every sampler gets an explicit register and Vulkan binding (1 + register;
  binding 0 is the uniform block).
* The original code is re-emitted from the preprocessed tokens under
  ``#line`` markers naming the source file relative to the source root, so a
  glslang error inside a function body maps back to the ``.fx`` line.
* A wrapper entry point ``lantern_main`` flattens the stage interface (see
  ``wrapper``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import jinja2

from toolchain.diagnostics import Diagnostic, LanternError
from toolchain.frontend import ast
from toolchain.frontend.effect import Effect, PassModel, TechniqueModel
from toolchain.frontend.lexer import Token
from toolchain.translate import wrapper as wrap
from toolchain.translate.semantics import storage_type


@dataclass
class Unit:
    stage: str  # vert | frag
    text: str
    params: list[wrap.WrapperParam]


@cache
def _environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.PackageLoader("toolchain.translate", "templates"),
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        undefined=jinja2.StrictUndefined,
        autoescape=False,  # HLSL source, not HTML
    )


def translate_pass(
    effect: Effect, technique: TechniqueModel, pass_: PassModel, version: str
) -> dict[str, Unit]:  # noqa: E501
    """Both stage units of a pass; raises LanternError listing every interface problem."""
    errors: list[Diagnostic] = []
    vs_stage, ps_stage = pass_.stages["vert"], pass_.stages["frag"]
    vs_sig = wrap.signature(effect, vs_stage, errors)
    ps_sig = wrap.signature(effect, ps_stage, errors)
    if errors:
        raise LanternError(errors)
    vs_wrap = wrap.vertex_wrapper(vs_sig, vs_stage.profile, errors)
    ps_wrap = wrap.pixel_wrapper(ps_sig, vs_sig, errors)
    if errors:
        raise LanternError(errors)
    code = emit_code(effect)
    units = {}
    for stage, wrapper in (("vert", vs_wrap), ("frag", ps_wrap)):
        st = pass_.stages[stage]
        text = (
            _environment()
            .get_template("stage.hlsl.j2")
            .render(
                version=version,
                source=effect.pp.files[0].name,
                technique=technique.name,
                pass_=pass_.name,
                stage_word="vertex" if stage == "vert" else "pixel",
                profile=st.profile,
                entry=st.entry.name,
                uniforms=[_uniform_decl(effect, u.decl) for u in effect.uniforms],
                samplers=[
                    {
                        "line": s.coord.line,
                        "file": _unit_name(effect, s.coord.file),
                        "binding": 1 + s.register,
                        "type": s.type,
                        "name": s.name,
                        "register": s.register,
                    }
                    for s in effect.samplers
                ],
                code=code,
                params=wrapper.params,
                body=wrapper.body,
            )
        )
        units[stage] = Unit(stage, text, wrapper.params)
    return units


def _unit_name(effect: Effect, display: str) -> str:
    src = effect.pp.sources.get(display)
    return src.name if src else display


_DROP = {"uniform", "extern", "shared", "const", "static", "volatile"}


def _uniform_decl(effect: Effect, v: ast.Variable) -> dict[str, object]:
    mods = [m for m in v.modifiers if m not in _DROP]
    dims = "".join(f"[{n}]" for n in v.array)
    return {
        "line": v.coord.line,
        "file": _unit_name(effect, v.coord.file),
        "decl": " ".join([*mods, storage_type(v.type.name), v.name]) + dims,
    }


def _kept(effect: Effect, d: ast.Decl) -> bool:
    if isinstance(d, (ast.Struct, ast.Function, ast.Code)):
        return True
    # Globals that are code, not parameters: statics and initialised consts.
    return "static" in d.modifiers or ("const" in d.modifiers and d.init is not None)


def emit_code(effect: Effect) -> str:
    """The effect's code (structs, functions, statics) re-spelled from tokens under #line markers."""
    out: list[str] = []
    seen: set[tuple[int, int]] = set()
    toks = effect.pp.tokens
    for d in effect.tree.decls:
        if not _kept(effect, d):
            continue
        span = d.span
        if span in seen:
            continue
        seen.add(span)
        out.append(_spell(effect, toks[span[0] : span[1]]))
    return "\n".join(out)


def _spell(effect: Effect, tokens: list[Token]) -> str:
    parts: list[str] = []
    file = ""
    line = 0
    col = 1
    for t in tokens:
        c = t.coord
        if c.file != file or c.line < line or c.line > line + 8:
            parts.append(f'\n#line {c.line} "{_unit_name(effect, c.file)}"\n')
            file, line, col = c.file, c.line, 1
        elif c.line > line:
            parts.append("\n" * (c.line - line))
            line, col = c.line, 1
        if c.col > col:
            parts.append(" " * (c.col - col))
            col = c.col
        elif c.col < col and col > 1:  # tokens of one macro expansion share a coordinate
            parts.append(" ")
            col += 1
        parts.append(t.text)
        col += len(t.text)
    return "".join(parts).lstrip("\n")
