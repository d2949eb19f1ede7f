"""The manifest's typed model: what ``generated/manifest.json`` holds, as dataclasses.

The classes are the schema (version ``SCHEMA``): a ``Manifest`` holds the
tool versions, the conventions, the dialects built and the ``EffectEntry`` of
every effect, each with its ``UniformBlock``, ``Uniform`` parameters (a
struct's ``StructField`` members), ``Texture`` parameters, ``Sampler`` (with
``SamplerStates``), ``EffectWarning``, and ``Technique`` → ``Pass`` →
``Stage`` → ``FileRef`` with the pass's reflection (``VertexInput``,
``Varying``, ``Output``) and, for a shader-array pass, its ``Variant``.

Every class has ``to_json()`` (the JSON object the manifest writes: a key per
field, an optional field's key left out when it is absent) and
``from_json(data, path)``, which checks
every key and type and raises ``ManifestError`` naming where the document is
wrong (``effects.lamp.techniques[0].passes[1].stages.vert.files.spv: missing
"sha256"``); a key the schema does not know is an error too, so
``to_json(from_json(doc)) == doc``.  Free-form JSON values (annotations,
initialisers, the conventions, a variant's selection) are kept as read.
Paths are relative to the output folder, '/' separated; ``manifest.dumps``
writes keys sorted, and lists keep declaration order.

This module is light (the standard library and ``diagnostics``): a no-op
``lantern check``, ``lantern guide`` and the validator read manifests without
the compiler; ``read_manifest`` is the one way they read a built folder's.
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Self, TypeVar

from toolchain.diagnostics import EnvironmentProblem
from toolchain.frontend.source import display_path

SCHEMA = 1
STAGES = ("vert", "frag")  # a pass's stages, in draw order
NOT_GLSL = ("hlsl", "spv")  # the artefact kinds of a stage that are no GLSL dialect

JsonValue = Any  # any JSON value (annotations, initialisers, conventions), kept as read
T = TypeVar("T")


class ManifestError(ValueError):
    """A manifest document that does not follow the schema; ``path`` is where."""

    def __init__(self, path: str, message: str) -> None:
        super().__init__(f"{path}: {message}" if path else message)
        self.path = path
        self.message = message


_PLAIN_KEY = re.compile(r"[A-Za-z0-9_/+-]+")


def join_path(path: str, key: str | int) -> str:
    """``path`` extended by an object key (``a.b``, ``a["odd key"]``) or a list index."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    if not _PLAIN_KEY.fullmatch(key):
        return f"{path}[{json.dumps(key)}]"
    return f"{path}.{key}" if path else key


def _kind(value: object) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


_MISSING = object()


class _Object:
    """A JSON object being read at ``path``: every key must be read (``done``)."""

    def __init__(self, data: object, path: str) -> None:
        if not isinstance(data, dict):
            raise ManifestError(path, f"expected an object, got {_kind(data)}")
        self.data: dict[str, Any] = data
        self.path = path
        self._read: set[str] = set()

    def at(self, key: str | int) -> str:
        return join_path(self.path, key)

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, optional: bool = False) -> Any:
        self._read.add(key)
        value = self.data.get(key, _MISSING)
        if value is _MISSING:
            if optional:
                return _MISSING
            raise ManifestError(self.path, f'missing "{key}"')
        return value

    def _typed(
        self, key: str, ok: Callable[[object], bool], what: str, null: bool, optional: bool
    ) -> Any:
        value = self.raw(key, optional)
        if value is _MISSING:
            return None
        if (value is None and null) or (value is not None and ok(value)):
            return value
        raise ManifestError(self.at(key), f"expected {what}, got {_kind(value)}")

    def string(self, key: str, *, null: bool = False, optional: bool = False) -> Any:
        return self._typed(key, lambda v: isinstance(v, str), "a string", null, optional)

    def integer(self, key: str, *, null: bool = False, optional: bool = False) -> Any:
        return self._typed(key, _is_int, "an integer", null, optional)

    def num(self, key: str) -> Any:
        return self._typed(key, _is_number, "a number", False, False)

    def boolean(self, key: str) -> bool:
        value: bool = self._typed(key, lambda v: isinstance(v, bool), "a boolean", False, False)
        return value

    def value(self, key: str) -> JsonValue:
        """A free-form JSON value (any type), copied."""
        return copy.deepcopy(self.raw(key))

    def free(self, key: str) -> dict[str, JsonValue]:
        """A free-form JSON object, copied."""
        return dict(_Object(self.raw(key), self.at(key)).data_copy())

    def seq(self, key: str, item: Callable[[object, str], T]) -> tuple[T, ...]:
        value = self.raw(key)
        if not isinstance(value, list):
            raise ManifestError(self.at(key), f"expected a list, got {_kind(value)}")
        return tuple(item(v, self.at(key) + f"[{k}]") for k, v in enumerate(value))

    def mapping(self, key: str, item: Callable[[object, str], T]) -> dict[str, T]:
        inner = _Object(self.raw(key), self.at(key))
        return {k: item(v, inner.at(k)) for k, v in inner.data.items()}

    def data_copy(self) -> dict[str, JsonValue]:
        return copy.deepcopy(self.data)

    def rest(self) -> dict[str, JsonValue]:
        """The keys not read yet, copied (an open-ended part of the schema)."""
        out = {k: copy.deepcopy(v) for k, v in self.data.items() if k not in self._read}
        self._read.update(out)
        return out

    def done(self) -> None:
        extra = sorted(set(self.data) - self._read)
        if extra:
            raise ManifestError(self.at(extra[0]), "not a key of the manifest schema")


def _string(value: object, path: str) -> str:
    if not isinstance(value, str):
        raise ManifestError(path, f"expected a string, got {_kind(value)}")
    return value


def _integer(value: object, path: str) -> int:
    if not _is_int(value):
        raise ManifestError(path, f"expected an integer, got {_kind(value)}")
    assert isinstance(value, int)
    return value


def _number(value: object, path: str) -> float:
    if not _is_number(value):
        raise ManifestError(path, f"expected a number, got {_kind(value)}")
    assert isinstance(value, (int, float))
    return value


def _pair(value: object, path: str) -> tuple[str, str]:
    if not isinstance(value, list) or len(value) != 2:
        raise ManifestError(path, f"expected a [state, value] pair, got {_kind(value)}")
    return _string(value[0], f"{path}[0]"), _string(value[1], f"{path}[1]")


def _product(dims: tuple[int, ...]) -> int:
    count = 1
    for n in dims:
        count *= n
    return count


# -- files and stages ----------------------------------------------------------


@dataclass(frozen=True)
class FileRef:
    """One output file: its path under the output folder ('/'-separated) and sha256."""

    path: str
    sha256: str

    def to_json(self) -> dict[str, Any]:
        return {"path": self.path, "sha256": self.sha256}

    @classmethod
    def from_json(cls, data: object, path: str = "") -> FileRef:
        o = _Object(data, path)
        out = cls(o.string("path"), o.string("sha256"))
        o.done()
        return out


@dataclass(frozen=True)
class Slots:
    """A stage's estimated instruction slots (``compile.slots``) and its profile's limit:
    one number, or [arithmetic, texture] for a profile that counts them apart."""

    arithmetic: int
    texture: int
    limit: int | tuple[int, int]
    loops_known: bool

    def to_json(self) -> dict[str, Any]:
        limit = list(self.limit) if isinstance(self.limit, tuple) else self.limit
        return {
            "arithmetic": self.arithmetic,
            "texture": self.texture,
            "limit": limit,
            "loops_known": self.loops_known,
        }

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Slots:
        o = _Object(data, path)
        raw = o.raw("limit")
        limit: int | tuple[int, int]
        if isinstance(raw, list) and len(raw) == 2:
            limit = (
                _integer(raw[0], o.at("limit") + "[0]"),
                _integer(raw[1], o.at("limit") + "[1]"),
            )
        elif _is_int(raw):
            limit = raw
        else:
            raise ManifestError(o.at("limit"), f"expected an integer or two, got {_kind(raw)}")
        out = cls(o.integer("arithmetic"), o.integer("texture"), limit, o.boolean("loops_known"))
        o.done()
        return out


@dataclass(frozen=True)
class Stage:
    """One shader stage of a pass: how it was compiled and its files by kind
    ("hlsl", "spv" and the GLSL dialect ids)."""

    profile: str
    entry: str
    compile_args: tuple[str, ...]
    files: dict[str, FileRef]
    builtin: str | None = None  # "sprite": lantern's own stage (frontend.builtins)
    slots: Slots | None = None

    def glsl(self) -> dict[str, FileRef]:
        """The GLSL files, by dialect id."""
        return {k: f for k, f in self.files.items() if k not in NOT_GLSL}

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "profile": self.profile,
            "entry": self.entry,
            "compile_args": list(self.compile_args),
            "files": {k: f.to_json() for k, f in self.files.items()},
        }
        if self.builtin is not None:
            out["builtin"] = self.builtin
        if self.slots is not None:
            out["slots"] = self.slots.to_json()
        return out

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Stage:
        o = _Object(data, path)
        out = cls(
            o.string("profile"),
            o.string("entry"),
            o.seq("compile_args", _string),
            o.mapping("files", FileRef.from_json),
            o.string("builtin", optional=True),
            Slots.from_json(o.raw("slots"), o.at("slots")) if o.has("slots") else None,
        )
        o.done()
        return out


# -- a pass's reflection ---------------------------------------------------------


@dataclass(frozen=True)
class InterfaceVariable:
    """A variable of a stage's interface: its semantic, location, GLSL name and type."""

    semantic: str
    location: int
    name: str
    type: str

    def to_json(self) -> dict[str, Any]:
        return {"semantic": self.semantic, "location": self.location, "name": self.name,
                "type": self.type}  # fmt: skip

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Self:
        o = _Object(data, path)
        out = cls(o.string("semantic"), o.integer("location"), o.string("name"), o.string("type"))
        o.done()
        return out


class VertexInput(InterfaceVariable):
    """A vertex attribute the vertex shader reads (``name``: the GLSL attribute
    name, bound by name in GLSL 120)."""


class Varying(InterfaceVariable):
    """A vertex output the fragment stage meets by location."""


@dataclass(frozen=True)
class Output:
    """A fragment output: a render target (its location) or a builtin (location null: SV_Depth)."""

    semantic: str
    location: int | None
    name: str

    def to_json(self) -> dict[str, Any]:
        return {"semantic": self.semantic, "location": self.location, "name": self.name}

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Output:
        o = _Object(data, path)
        out = cls(o.string("semantic"), o.integer("location", null=True), o.string("name"))
        o.done()
        return out


@dataclass(frozen=True)
class Variant:
    """A pass picked from shader arrays: the pass it is a variant of, and the
    parameter values that select it."""

    of: str
    select: dict[str, JsonValue]

    def to_json(self) -> dict[str, Any]:
        return {"of": self.of, "select": copy.deepcopy(self.select)}

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Variant:
        o = _Object(data, path)
        out = cls(o.string("of"), o.free("select"))
        o.done()
        return out


@dataclass(frozen=True)
class Pass:
    """One pass: its render states as written, the reflection of its interface
    (attributes, varyings, render targets) and its two stages."""

    name: str
    annotations: dict[str, JsonValue]
    render_states: tuple[tuple[str, str], ...]  # (state, value) as written
    vertex_inputs: tuple[VertexInput, ...]
    varyings: tuple[Varying, ...]
    outputs: tuple[Output, ...]
    stages: dict[str, Stage]  # "vert", "frag"
    skipped_dialects: dict[str, str] = field(default_factory=dict)  # dialect -> why
    variant: Variant | None = None

    def files(self) -> Iterator[tuple[str, FileRef]]:
        """(kind, file) of every stage's every file."""
        for stage in self.stages.values():
            yield from stage.files.items()

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "name": self.name,
            "annotations": copy.deepcopy(self.annotations),
            "render_states": [list(s) for s in self.render_states],
            "vertex_inputs": [v.to_json() for v in self.vertex_inputs],
            "varyings": [v.to_json() for v in self.varyings],
            "outputs": [v.to_json() for v in self.outputs],
            "stages": {k: s.to_json() for k, s in self.stages.items()},
        }
        if self.skipped_dialects:
            out["skipped_dialects"] = dict(self.skipped_dialects)
        if self.variant is not None:
            out["variant"] = self.variant.to_json()
        return out

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Pass:
        o = _Object(data, path)
        out = cls(
            o.string("name"),
            o.free("annotations"),
            o.seq("render_states", _pair),
            o.seq("vertex_inputs", VertexInput.from_json),
            o.seq("varyings", Varying.from_json),
            o.seq("outputs", Output.from_json),
            o.mapping("stages", Stage.from_json),
            o.mapping("skipped_dialects", _string) if o.has("skipped_dialects") else {},
            Variant.from_json(o.raw("variant"), o.at("variant")) if o.has("variant") else None,
        )
        o.done()
        return out


@dataclass(frozen=True)
class Technique:
    """A technique and its passes, in draw order."""

    name: str
    annotations: dict[str, JsonValue]
    passes: tuple[Pass, ...]

    def pass_named(self, name: str) -> Pass | None:
        return next((p for p in self.passes if p.name == name), None)

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "annotations": copy.deepcopy(self.annotations),
            "passes": [p.to_json() for p in self.passes],
        }

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Technique:
        o = _Object(data, path)
        out = cls(o.string("name"), o.free("annotations"), o.seq("passes", Pass.from_json))
        o.done()
        return out


# -- parameters ------------------------------------------------------------------


@dataclass(frozen=True)
class UniformBlock:
    """The one std140 block every numeric parameter lives in (set 0, binding 0)."""

    name: str
    instance: str
    set: int
    binding: int
    size: int  # bytes, a multiple of 16
    legacy_array: str  # the GLSL 120/100 vec4 array: "Globals[N]"

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "instance": self.instance,
            "set": self.set,
            "binding": self.binding,
            "size": self.size,
            "legacy_array": self.legacy_array,
        }

    @classmethod
    def from_json(cls, data: object, path: str = "") -> UniformBlock:
        o = _Object(data, path)
        out = cls(o.string("name"), o.string("instance"), o.integer("set"), o.integer("binding"),
                  o.integer("size"), o.string("legacy_array"))  # fmt: skip
        o.done()
        return out


@dataclass(frozen=True)
class StructField:
    """A member of a struct-typed parameter: its std140 offset from the struct's start."""

    name: str
    type: str
    array: tuple[int, ...]
    offset: int

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "type": self.type, "array": list(self.array),
                "offset": self.offset}  # fmt: skip

    @classmethod
    def from_json(cls, data: object, path: str = "") -> StructField:
        o = _Object(data, path)
        out = cls(o.string("name"), o.string("type"), o.seq("array", _integer), o.integer("offset"))
        o.done()
        return out


@dataclass(frozen=True)
class Uniform:
    """A parameter in the uniform block.  ``offset`` is the SPIR-V Offset of the
    member (std140: the HLSL unit pins every member there with ``packoffset``) and
    the only offset an engine may use; null: glslang removed it, no code reads it.
    Every numeric parameter occupies float32 slots whatever its HLSL ``type``
    (``bool``, ``int``, ``half`` included), as in D3D9's float constant registers."""

    name: str
    type: str  # the HLSL spelling
    array: tuple[int, ...]  # dimensions, [] for none
    semantic: str | None
    register: str | None
    offset: int | None
    size: int  # bytes in the block (std140; an array's stride times its count)
    matrix_layout: str | None  # "row_major" | "column_major" for a matrix
    default: JsonValue  # the folded initialiser, or null
    annotations: dict[str, JsonValue]
    builtin: str | None = None  # "sprite" | "pixel_offset": added by the build
    fields: tuple[StructField, ...] | None = None  # a struct's members

    @property
    def count(self) -> int:
        """Elements: the product of the array dimensions (1 for none)."""
        return _product(self.array)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "name": self.name,
            "type": self.type,
            "array": list(self.array),
            "semantic": self.semantic,
            "register": self.register,
            "offset": self.offset,
            "size": self.size,
            "matrix_layout": self.matrix_layout,
            "default": copy.deepcopy(self.default),
            "annotations": copy.deepcopy(self.annotations),
        }
        if self.builtin is not None:
            out["builtin"] = self.builtin
        if self.fields is not None:
            out["fields"] = [f.to_json() for f in self.fields]
        return out

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Uniform:
        o = _Object(data, path)
        out = cls(
            o.string("name"),
            o.string("type"),
            o.seq("array", _integer),
            o.string("semantic", null=True),
            o.string("register", null=True),
            o.integer("offset", null=True),
            o.integer("size"),
            o.string("matrix_layout", null=True),
            o.value("default"),
            o.free("annotations"),
            o.string("builtin", optional=True),
            o.seq("fields", StructField.from_json) if o.has("fields") else None,
        )
        o.done()
        return out


@dataclass(frozen=True)
class Texture:
    """A texture parameter (``texture``, ``Texture2D``, ...)."""

    name: str
    type: str
    annotations: dict[str, JsonValue]

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "type": self.type,
                "annotations": copy.deepcopy(self.annotations)}  # fmt: skip

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Texture:
        o = _Object(data, path)
        out = cls(o.string("name"), o.string("type"), o.free("annotations"))
        o.done()
        return out


@dataclass(frozen=True)
class SamplerStates:
    """A sampler's normalised states (``frontend.effect``): filters "none", "point" or
    "linear"; address modes "wrap", "clamp", "mirror", "border", "mirror_once".
    ``other``: the states the effect sets that no engine samples with (SRGBTexture,
    ElementIndex, MinLOD...), by their lower-case name, as the effect wrote them."""

    min_filter: str
    mag_filter: str
    mip_filter: str
    address_u: str
    address_v: str
    address_w: str
    border_color: tuple[float, ...]  # RGBA
    max_anisotropy: int
    mip_lod_bias: float
    max_mip_level: int
    other: tuple[tuple[str, JsonValue], ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {
            **{k: copy.deepcopy(v) for k, v in self.other},
            "min_filter": self.min_filter,
            "mag_filter": self.mag_filter,
            "mip_filter": self.mip_filter,
            "address_u": self.address_u,
            "address_v": self.address_v,
            "address_w": self.address_w,
            "border_color": list(self.border_color),
            "max_anisotropy": self.max_anisotropy,
            "mip_lod_bias": self.mip_lod_bias,
            "max_mip_level": self.max_mip_level,
        }

    @classmethod
    def from_json(cls, data: object, path: str = "") -> SamplerStates:
        o = _Object(data, path)
        out = cls(
            o.string("min_filter"),
            o.string("mag_filter"),
            o.string("mip_filter"),
            o.string("address_u"),
            o.string("address_v"),
            o.string("address_w"),
            o.seq("border_color", _number),
            o.integer("max_anisotropy"),
            o.num("mip_lod_bias"),
            o.integer("max_mip_level"),
            tuple(sorted(o.rest().items())),
        )
        o.done()
        return out


@dataclass(frozen=True)
class Sampler:
    """A sampler parameter: its register, its binding (the GLSL texture unit) and states."""

    name: str
    type: str  # sampler2D / samplerCUBE / sampler3D / sampler1D
    register: str  # "s0"
    binding: int  # 1 + the register: the uniform block is binding 0
    texture: str | None  # the texture parameter it reads
    states: SamplerStates
    glsl_name: str | None = None  # when the GLSL spells it otherwise (translate.names)

    @property
    def glsl(self) -> str:
        """The sampler's name in the GLSL and SPIR-V."""
        return self.glsl_name or self.name

    def texture_keys(self) -> list[str]:
        """What a scene may key its texture by: the texture, the sampler, the register."""
        return [k for k in (self.texture, self.name, self.register) if k]

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "name": self.name,
            "type": self.type,
            "register": self.register,
            "binding": self.binding,
            "texture": self.texture,
            "states": self.states.to_json(),
        }
        if self.glsl_name is not None:
            out["glsl_name"] = self.glsl_name
        return out

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Sampler:
        o = _Object(data, path)
        out = cls(
            o.string("name"),
            o.string("type"),
            o.string("register"),
            o.integer("binding"),
            o.string("texture", null=True),
            SamplerStates.from_json(o.raw("states"), o.at("states")),
            o.string("glsl_name", optional=True),
        )
        o.done()
        return out


@dataclass(frozen=True)
class EffectWarning:
    """A warning the build reported for the effect; ``file`` is under the source root."""

    file: str
    line: int
    col: int
    code: str
    message: str

    def to_json(self) -> dict[str, Any]:
        return {"file": self.file, "line": self.line, "col": self.col, "code": self.code,
                "message": self.message}  # fmt: skip

    @classmethod
    def from_json(cls, data: object, path: str = "") -> EffectWarning:
        o = _Object(data, path)
        out = cls(
            o.string("file"),
            o.integer("line"),
            o.integer("col"),
            o.string("code"),
            o.string("message"),
        )
        o.done()
        return out


# -- effects and the manifest ------------------------------------------------------


@dataclass(frozen=True)
class EffectEntry:
    """One effect: its sources (paths under the source root), the hash of its inputs,
    its parameters and its techniques; ``warnings`` is written only when any."""

    source: str
    includes: tuple[str, ...]
    input_hash: str
    pixel_offset: str  # "d3d9" | "none" (compile.conventions: pixel_centres)
    uniform_block: UniformBlock
    uniforms: tuple[Uniform, ...]
    textures: tuple[Texture, ...]
    samplers: tuple[Sampler, ...]
    techniques: tuple[Technique, ...]
    warnings: tuple[EffectWarning, ...] = ()

    def technique(self, name: str) -> Technique | None:
        return next((t for t in self.techniques if t.name == name), None)

    def files(self) -> Iterator[tuple[str, FileRef]]:
        """(kind, file) of every file of every pass."""
        for t in self.techniques:
            for p in t.passes:
                yield from p.files()

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "source": self.source,
            "includes": list(self.includes),
            "input_hash": self.input_hash,
            "pixel_offset": self.pixel_offset,
            "uniform_block": self.uniform_block.to_json(),
            "uniforms": [u.to_json() for u in self.uniforms],
            "textures": [t.to_json() for t in self.textures],
            "samplers": [s.to_json() for s in self.samplers],
            "techniques": [t.to_json() for t in self.techniques],
        }
        if self.warnings:
            out["warnings"] = [w.to_json() for w in self.warnings]
        return out

    @classmethod
    def from_json(cls, data: object, path: str = "") -> EffectEntry:
        o = _Object(data, path)
        out = cls(
            o.string("source"),
            o.seq("includes", _string),
            o.string("input_hash"),
            o.string("pixel_offset"),
            UniformBlock.from_json(o.raw("uniform_block"), o.at("uniform_block")),
            o.seq("uniforms", Uniform.from_json),
            o.seq("textures", Texture.from_json),
            o.seq("samplers", Sampler.from_json),
            o.seq("techniques", Technique.from_json),
            o.seq("warnings", EffectWarning.from_json) if o.has("warnings") else (),
        )
        o.done()
        return out


@dataclass(frozen=True)
class Toolchain:
    """The lantern that wrote the manifest."""

    name: str  # "lantern"
    version: str

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "version": self.version}

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Toolchain:
        o = _Object(data, path)
        out = cls(o.string("name"), o.string("version"))
        o.done()
        return out


@dataclass(frozen=True)
class DialectInfo:
    """A GLSL dialect the build made: its label and the SPIRV-Cross flags it used."""

    label: str
    spirv_cross: tuple[str, ...]

    def to_json(self) -> dict[str, Any]:
        return {"label": self.label, "spirv_cross": list(self.spirv_cross)}

    @classmethod
    def from_json(cls, data: object, path: str = "") -> DialectInfo:
        o = _Object(data, path)
        out = cls(o.string("label"), o.seq("spirv_cross", _string))
        o.done()
        return out


@dataclass(frozen=True)
class Manifest:
    """``generated/manifest.json``; ``effects`` by name (the path under the source
    root without the suffix, also the effect's output folder); ``targets`` is
    written only when the build keeps no SPIR-V."""

    toolchain: Toolchain
    tools: dict[str, str]  # glslangValidator, spirv-val, spirv-cross -> version
    conventions: dict[str, JsonValue]  # compile.conventions.CONVENTIONS
    dialects: dict[str, DialectInfo]
    effects: dict[str, EffectEntry]
    targets: tuple[str, ...] | None = None
    schema: int = SCHEMA

    def by_source(self, source: str) -> EffectEntry | None:
        """The effect built from ``source`` (as scenes name it: the path under the root)."""
        return next((e for e in self.effects.values() if e.source == source), None)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "schema": self.schema,
            "toolchain": self.toolchain.to_json(),
            "tools": dict(self.tools),
            "conventions": copy.deepcopy(self.conventions),
            "dialects": {k: d.to_json() for k, d in self.dialects.items()},
            "effects": {k: e.to_json() for k, e in self.effects.items()},
        }
        if self.targets is not None:
            out["targets"] = list(self.targets)
        return out

    @classmethod
    def from_json(cls, data: object, path: str = "") -> Manifest:
        o = _Object(data, path)
        schema = o.integer("schema")
        if schema != SCHEMA:
            raise ManifestError(o.at("schema"), f"schema {schema}; this lantern reads {SCHEMA}")
        out = cls(
            Toolchain.from_json(o.raw("toolchain"), o.at("toolchain")),
            o.mapping("tools", _string),
            o.free("conventions"),
            o.mapping("dialects", DialectInfo.from_json),
            o.mapping("effects", EffectEntry.from_json),
            o.seq("targets", _string) if o.has("targets") else None,
            schema,
        )
        o.done()
        return out


def read_manifest(folder: Path) -> Manifest:
    """``folder``'s manifest.json; a missing, unreadable or malformed one is an
    EnvironmentProblem (FX6010) naming the file and what to do."""
    path = folder / "manifest.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise EnvironmentProblem(
            f"{display_path(path)} not found: run `lantern build` first", "FX6010"
        ) from None
    except (OSError, ValueError) as exc:
        raise EnvironmentProblem(
            f"{display_path(path)} is not a readable manifest: {exc}", "FX6010"
        ) from None
    try:
        return Manifest.from_json(data)
    except ManifestError as exc:
        raise EnvironmentProblem(
            f"{display_path(path)} is not a lantern manifest: {exc} (`lantern build` rewrites it)",
            "FX6010",
        ) from None
