"""Semantics, and the locations they get.

glslang's HLSL front end numbers stage inputs and outputs in declaration
order and ignores the TEXCOORDn / COLORn numbers, so a pixel shader whose
input struct lists its fields in another order than the vertex shader's
output links silently wrong.  lantern never lets glslang choose: the wrapper
gives every input and output an explicit ``[[vk::location(N)]]`` from these
tables, so both stages agree whatever order their structs use.

Vertex inputs (attribute locations; the classic fixed-function aliasing, so a
D3D9 vertex declaration maps one to one)::

    POSITION0 0   BLENDWEIGHT0 1   NORMAL0 2   COLOR0 3   COLOR1 4
    BLENDINDICES0 5   TANGENT0 6   BINORMAL0 7   TEXCOORD0..7 8..15

Varyings (vertex outputs = pixel inputs)::

    TEXCOORD0..9 0..9   COLOR0..1 10..11   FOG0 12   NORMAL0 13   TANGENT0 14   BINORMAL0 15

A semantic outside the tables still gets a location, never an error:
vs_3_0 outputs are generic registers, so any semantic may carry a varying
(``POSITION1``, ``NORMAL1``, ``TEXCOORD12``), and vertex declarations use any
usage index.  ``vertex_input_locations`` gives such an input the lowest
location this shader's table inputs leave free; ``varying_locations`` gives
extra varyings 16, 17, ... in sorted semantic order, so both stages of a pass,
which see the same set, agree.  The manifest records every location.
A matrix crossing a stage takes one semantic index per row (the wrapper
splits it), so ``float4x4 World : TEXCOORD4`` is the inputs TEXCOORD4..7.

The vertex position is ``POSITION[n]`` / ``SV_Position`` → the builtin
position; pixel outputs ``COLOR[n]`` → ``SV_Target[n]`` (location n) and
``DEPTH0`` → ``SV_Depth``.  A ``POSITION`` field in a pixel input struct (the
XNA habit of reusing the vertex output struct) is not a varying in SM2/SM3:
the wrapper sets it to zero.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from toolchain.frontend.types import storage_type

if TYPE_CHECKING:  # the manifest reads this module on the no-op check path: stay light
    from toolchain.frontend import ast

VERTEX_INPUT_LOCATIONS: dict[str, int] = {
    "POSITION0": 0,
    "BLENDWEIGHT0": 1,
    "NORMAL0": 2,
    "COLOR0": 3,
    "COLOR1": 4,
    "BLENDINDICES0": 5,
    "TANGENT0": 6,
    "BINORMAL0": 7,
    **{f"TEXCOORD{n}": 8 + n for n in range(8)},
}
VARYING_LOCATIONS: dict[str, int] = {
    **{f"TEXCOORD{n}": n for n in range(10)},
    "COLOR0": 10,
    "COLOR1": 11,
    "FOG0": 12,
    "NORMAL0": 13,
    "TANGENT0": 14,
    "BINORMAL0": 15,
}
FIRST_EXTRA_VARYING = 16
MAX_VERTEX_INPUTS = (
    16  # GL_MAX_VERTEX_ATTRIBS is at least 16; Vulkan's maxVertexInputAttributes too
)
POSITION = "POSITION0"  # the vertex position; POSITION1.. are ordinary varyings (vs_3_0)
POINT_SIZE = "PSIZE0"


def folded(table: dict[str, int]) -> list[tuple[str, str]]:
    """A location table as (semantics, locations) rows, runs of one usage folded
    (TEXCOORD0-7, 8-15): the manifest's conventions and ``lantern guide`` print it."""
    items = list(table.items())
    out: list[tuple[str, str]] = []
    i = 0
    while i < len(items):
        name, loc = items[i]
        usage = name.rstrip("0123456789")
        j = i
        while (
            j + 1 < len(items)
            and items[j + 1][0].rstrip("0123456789") == usage
            and items[j + 1][1] == items[j][1] + 1
        ):
            j += 1
        if j > i:
            out.append((f"{name}-{items[j][0][len(usage) :]}", f"{loc}-{items[j][1]}"))
        else:
            out.append((name, str(loc)))
        i = j + 1
    return out


# The semantics fxc knows for SM1-SM3 stage inputs and outputs: the D3DDECLUSAGE
# names, plus the pixel shader's system values VPOS and VFACE.
D3D9_USAGES = (
    "POSITION", "BLENDWEIGHT", "BLENDINDICES", "NORMAL", "PSIZE", "TEXCOORD", "TANGENT",
    "BINORMAL", "TESSFACTOR", "POSITIONT", "COLOR", "FOG", "DEPTH", "SAMPLE", "VPOS", "VFACE",
)  # fmt: skip


def vertex_input_locations(semantics: list[str]) -> dict[str, int]:
    """The attribute location of each vertex input of one shader (see the module comment)."""
    taken = {VERTEX_INPUT_LOCATIONS[s] for s in semantics if s in VERTEX_INPUT_LOCATIONS}
    free = iter(n for n in range(MAX_VERTEX_INPUTS) if n not in taken)
    out: dict[str, int] = {}
    for s in semantics:
        if s in VERTEX_INPUT_LOCATIONS:
            out[s] = VERTEX_INPUT_LOCATIONS[s]
        else:
            n = next(free, None)
            if n is not None:
                out[s] = n
    return out


def varying_locations(semantics: list[str]) -> dict[str, int]:
    """The location of each varying of one pass (see the module comment)."""
    out = {s: VARYING_LOCATIONS[s] for s in semantics if s in VARYING_LOCATIONS}
    extras = sorted(set(semantics) - set(out))
    out.update((s, FIRST_EXTRA_VARYING + i) for i, s in enumerate(extras))
    return out


def split_semantic(semantic: str) -> tuple[str, int]:
    """``TEXCOORD3`` -> ("TEXCOORD", 3) for a canonical semantic."""
    m = _SEMANTIC.match(semantic)
    return (m.group(1), int(m.group(2) or 0)) if m else (semantic, 0)


_SEMANTIC = re.compile(r"^([A-Za-z_]+?)(\d*)$")


def canonical(semantic: str) -> str:
    """``TexCoord`` → ``TEXCOORD0``, ``SV_Target1`` → ``COLOR1``, ``SV_Position`` → ``POSITION0``."""
    m = _SEMANTIC.match(semantic)
    if not m:
        return semantic.upper()
    base, index = m.group(1).upper(), m.group(2) or "0"
    base = {
        "SV_POSITION": "POSITION",
        "SV_TARGET": "COLOR",
        "SV_DEPTH": "DEPTH",
        "SV_ISFRONTFACE": "VFACE",
        "TEXCOORD_": "TEXCOORD",
    }.get(base, base)
    return f"{base}{int(index)}"


_INTEGER = re.compile(r"^(?:bool|int|uint|dword|min16int|min16uint)[1-4]?$")


def block_member(
    name: str, type_name: str, array: list[int] | None = None, indexed: bool = False
) -> str:
    """The uniform block member that stores a parameter.

    An integer or bool scalar or vector parameter is stored as float (see
    ``storage_type``) under ``lantern_<name>``, and the code reads it through
    ``static const <type> <name> = (<type>)lantern_<name>;``: it keeps its HLSL
    type (``colors[which]`` indexes with an int, not a float, which legacy GLSL
    could not express), and a local of the same name still shadows it.  Arrays
    keep their name and the float type.

    A parameter whose code subscripts a vector or matrix inside it
    (``YGain[i]`` of a float3, ``Mat[row]``, ``Vec4Array[i][j]``) is read
    through such a copy too (``indexed``): GLSL 120 and ES 100 flatten the block
    into a ``vec4`` array, where SPIRV-Cross cannot address a component or a
    strided matrix row by a dynamic index, but can index a private copy."""
    if indexed or (_INTEGER.match(type_name) and not array):
        return f"lantern_{name}"
    return name


SWIZZLE = ["", "x", "xy", "xyz", "xyzw"]


def std140_shape(
    type_name: str,
    array: list[int],
    row_major: bool,
    structs: dict[str, ast.Struct] | None = None,
) -> tuple[int, int] | None:
    """(base alignment, size) in bytes of a parameter under std140; None if unknown.

    glslang packs a cbuffer with HLSL's relaxed vector rule (a ``float3`` may
    follow a ``float`` at offset 4), which GLSL 330 / ES 300 std140 blocks
    cannot express, so the unit gives every member its std140 offset as an
    explicit ``packoffset``.  A matrix is stored as vectors of 16 bytes: the
    HLSL columns of a ``column_major`` one (the default), the rows of a
    ``row_major`` one; arrays have a 16-byte stride.  A struct is aligned to 16
    and padded to a multiple of 16, its members laid out by the same rules."""
    struct = (structs or {}).get(type_name)
    if struct is not None:
        offset = 0
        for f in struct.fields:
            shape = std140_shape(
                storage_type(f.type.name), f.array, "row_major" in f.modifiers, structs
            )
            if shape is None:
                return None
            offset = -(-offset // shape[0]) * shape[0] + shape[1]
        size = -(-offset // 16) * 16
        count = 1
        for n in array:
            count *= n
        return 16, size * count
    m = _SHAPE.match(type_name)
    if not m:
        return None
    rows, cols = int(m.group(1) or 1), int(m.group(2) or 0)
    if cols:  # a matrix
        vectors = rows if row_major else cols
        align, size = 16, 16 * vectors
    else:
        align, size = {1: 4, 2: 8, 3: 16, 4: 16}[rows], 4 * rows
    if array:
        count = 1
        for n in array:
            count *= n
        align, size = 16, -(-size // 16) * 16 * count
    return align, size


_SHAPE = re.compile(r"^float([1-4])?(?:x([1-4]))?$")


def struct_fields(struct: ast.Struct, structs: dict[str, ast.Struct]) -> list[dict[str, object]]:
    """The std140 offset of each field of a struct parameter, from the struct's start."""
    out: list[dict[str, object]] = []
    offset = 0
    for f in struct.fields:
        shape = std140_shape(
            storage_type(f.type.name), f.array, "row_major" in f.modifiers, structs
        )
        if shape is None:
            return []
        offset = -(-offset // shape[0]) * shape[0]
        out.append({"name": f.name, "type": f.type.name, "array": f.array, "offset": offset})
        offset += shape[1]
    return out
