"""Nodes of the effect layer.  Every node has a ``coord``.

Only the effect layer is modelled in full (parameters, samplers, techniques,
passes, signatures).  Function bodies, structs and other code stay token
spans into the preprocessed stream: the translator re-emits those tokens and
glslang parses them, so no HLSL statement grammar is duplicated here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from toolchain.diagnostics import Coord, Diagnostic


# -- expressions (initialisers, annotation values, states, compile arguments)
@dataclass
class Expr:
    coord: Coord


@dataclass
class Literal(Expr):
    value: float | int | bool | str
    text: str


@dataclass
class Name(Expr):
    name: str


@dataclass
class Call(Expr):  # float4(1, 2, 3, 4), or any function-style call
    callee: str
    args: list[Expr]


@dataclass
class InitList(Expr):  # { 1, 2, 3 }
    items: list[Expr]


@dataclass
class Index(Expr):  # VSArray[VSIndices[ShaderIndex]]
    base: Expr
    index: Expr


@dataclass
class Unary(Expr):
    op: str
    operand: Expr


@dataclass
class Binary(Expr):
    op: str
    left: Expr
    right: Expr


@dataclass
class TextureRef(Expr):  # Texture = <paperTexture> or (paperTexture)
    name: str


@dataclass
class Compile(Expr):  # compile ps_2_0 LampPS(true, 2.0)
    profile: str
    profile_coord: Coord
    entry: str
    entry_coord: Coord
    args: list[Expr]


# -- declarations -----------------------------------------------------------
@dataclass
class TypeSpec:
    coord: Coord
    name: str  # canonical: "float4", "float4x4", "sampler2D", "texture", a struct name


@dataclass
class Annotation:
    coord: Coord
    type: str
    name: str
    value: Expr | None


@dataclass
class State:
    coord: Coord
    name: str  # as written
    index: int | None
    value: Expr


@dataclass
class Variable:
    """A global: effect parameter, texture, sampler, static or const."""

    coord: Coord
    modifiers: list[str]
    type: TypeSpec
    name: str
    array: list[int]
    semantic: str | None
    register: str | None  # "c3", "s0"
    annotations: list[Annotation]
    init: Expr | None
    states: list[State] | None  # sampler_state { ... } / sampler s { ... }
    span: tuple[int, int]  # the whole declaration statement in the token stream


@dataclass
class Field:
    coord: Coord
    modifiers: list[str]
    type: TypeSpec
    name: str
    array: list[int]
    semantic: str | None


@dataclass
class Struct:
    coord: Coord
    name: str
    fields: list[Field]
    span: tuple[int, int]


@dataclass
class Param:
    coord: Coord
    modifiers: list[str]  # in out inout uniform ...
    type: TypeSpec
    name: str
    array: list[int]
    semantic: str | None
    default: Expr | None


@dataclass
class Function:
    coord: Coord
    name: str
    return_type: TypeSpec
    return_semantic: str | None
    params: list[Param]
    span: tuple[int, int]  # declaration and body
    has_body: bool


@dataclass
class Code:
    """Any other top-level statement kept verbatim (typedef, ...)."""

    coord: Coord
    span: tuple[int, int]


@dataclass
class Pass:
    coord: Coord
    name: str | None
    annotations: list[Annotation]
    states: list[State]


@dataclass
class Technique:
    coord: Coord
    name: str | None
    annotations: list[Annotation]
    passes: list[Pass]


Decl = Variable | Struct | Function | Code


@dataclass
class EffectAST:
    file: str
    decls: list[Decl] = field(default_factory=list)
    techniques: list[Technique] = field(default_factory=list)
    warnings: list[Diagnostic] = field(default_factory=list)
