"""Reading SPIR-V binaries: reflection, and one debug-name edit.

glslang names the instance of an HLSL ``cbuffer`` with the empty string, and
SPIRV-Cross then invents a different ``_NN`` instance name in each stage
(``_25.world`` in one, ``_34.world`` in the other).  ``name_uniform_block``
sets that OpName to ``globals``: a debug name only, the module's meaning is
unchanged, and spirv-val runs on the edited module.

Reflection reads names, locations, bindings and std140 member offsets from
the module itself, so the manifest states what the SPIR-V really contains.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

MAGIC = 0x07230203
OP_NAME, OP_MEMBER_NAME, OP_ENTRY_POINT = 5, 6, 15
OP_TYPE_STRUCT, OP_TYPE_POINTER, OP_VARIABLE = 30, 32, 59
OP_DECORATE, OP_MEMBER_DECORATE = 71, 72
DEC_BLOCK, DEC_ROW_MAJOR, DEC_COL_MAJOR, DEC_ARRAY_STRIDE, DEC_MATRIX_STRIDE = 2, 4, 5, 6, 7
DEC_BUILTIN, DEC_LOCATION, DEC_BINDING, DEC_SET, DEC_OFFSET = 11, 30, 33, 34, 35
BLOCK_INSTANCE_NAME = "globals"


@dataclass
class Member:
    name: str
    offset: int
    row_major: bool = False
    matrix_stride: int = 0


@dataclass
class Reflection:
    entry_point: str = ""
    names: dict[int, str] = field(default_factory=dict)
    locations: dict[str, int] = field(default_factory=dict)  # interface variable name -> location
    bindings: dict[str, tuple[int, int]] = field(
        default_factory=dict
    )  # variable name -> (set, binding)
    block_members: list[Member] = field(default_factory=list)  # of the uniform block Globals


def _words(data: bytes) -> tuple[int, ...]:
    if len(data) % 4 or len(data) < 20:
        raise ValueError("not a SPIR-V module (size)")
    words = struct.unpack(f"<{len(data) // 4}I", data)
    if words[0] != MAGIC:
        raise ValueError("not a SPIR-V module (magic)")
    return words


def _instructions(words: tuple[int, ...]) -> list[tuple[int, int, int]]:
    """(opcode, start, count) of each instruction after the header."""
    out = []
    i = 5
    while i < len(words):
        count, op = words[i] >> 16, words[i] & 0xFFFF
        if count == 0:
            raise ValueError("malformed SPIR-V (zero word count)")
        out.append((op, i, count))
        i += count
    return out


def _string(words: tuple[int, ...], start: int, end: int) -> str:
    raw = struct.pack(f"<{end - start}I", *words[start:end])
    return raw.split(b"\0", 1)[0].decode("utf-8", "replace")


def _encode_string(text: str) -> list[int]:
    raw = text.encode() + b"\0"
    raw += b"\0" * (-len(raw) % 4)
    return list(struct.unpack(f"<{len(raw) // 4}I", raw))


def _block_variable(
    words: tuple[int, ...], insts: list[tuple[int, int, int]]
) -> tuple[int | None, int | None]:
    """(struct type id, variable id) of the uniform block named Globals."""
    names: dict[int, str] = {}
    blocks: set[int] = set()
    pointers: dict[int, int] = {}
    variables: dict[int, int] = {}
    for op, s, n in insts:
        if op == OP_NAME:
            names[words[s + 1]] = _string(words, s + 2, s + n)
        elif op == OP_DECORATE and words[s + 2] == DEC_BLOCK:
            blocks.add(words[s + 1])
        elif op == OP_TYPE_POINTER:
            pointers[words[s + 1]] = words[s + 3]
        elif op == OP_VARIABLE:
            variables[words[s + 2]] = words[s + 1]
    for type_id in blocks:
        if names.get(type_id) == "Globals":
            for var, ptr in variables.items():
                if pointers.get(ptr) == type_id:
                    return type_id, var
    return None, None


def name_uniform_block(data: bytes) -> bytes:
    """Give the Globals block's instance the debug name ``globals``."""
    words = _words(data)
    insts = _instructions(words)
    _, var = _block_variable(words, insts)
    if var is None:
        return data
    out: list[int] = list(words[:5])
    for op, s, n in insts:
        if op == OP_NAME and words[s + 1] == var:
            name = _encode_string(BLOCK_INSTANCE_NAME)
            out.append(((2 + len(name)) << 16) | OP_NAME)
            out.append(var)
            out.extend(name)
        else:
            out.extend(words[s : s + n])
    return struct.pack(f"<{len(out)}I", *out)


def reflect(data: bytes) -> Reflection:
    words = _words(data)
    insts = _instructions(words)
    r = Reflection()
    member_names: dict[tuple[int, int], str] = {}
    member_dec: dict[tuple[int, int], dict[int, int]] = {}
    decorations: dict[int, dict[int, int]] = {}
    for op, s, n in insts:
        if op == OP_NAME:
            r.names[words[s + 1]] = _string(words, s + 2, s + n)
        elif op == OP_MEMBER_NAME:
            member_names[(words[s + 1], words[s + 2])] = _string(words, s + 3, s + n)
        elif op == OP_ENTRY_POINT:
            r.entry_point = _string(words, s + 3, s + n)
        elif op == OP_DECORATE:
            decorations.setdefault(words[s + 1], {})[words[s + 2]] = words[s + 3] if n > 3 else 1
        elif op == OP_MEMBER_DECORATE:
            member_dec.setdefault((words[s + 1], words[s + 2]), {})[words[s + 3]] = (
                words[s + 4] if n > 4 else 1
            )
    for op, s, _n in insts:
        if op == OP_VARIABLE:
            var = words[s + 2]
            name = r.names.get(var, "")
            dec = decorations.get(var, {})
            if DEC_LOCATION in dec:
                r.locations[name] = dec[DEC_LOCATION]
            if DEC_BINDING in dec:
                r.bindings[name] = (dec.get(DEC_SET, 0), dec[DEC_BINDING])
    type_id, _ = _block_variable(words, insts)
    if type_id is not None:
        index = 0
        while (type_id, index) in member_names:
            dec = member_dec.get((type_id, index), {})
            r.block_members.append(
                Member(
                    member_names[(type_id, index)],
                    dec.get(DEC_OFFSET, 0),
                    DEC_ROW_MAJOR in dec,
                    dec.get(DEC_MATRIX_STRIDE, 0),
                )
            )
            index += 1
    return r
