"""``lantern guide``: how to draw lantern's outputs in an engine, written from the code.

A porting developer needs, per dialect, where each parameter's bytes go, which
attribute location a semantic has, which unit a sampler reads and what the
vertex stages changed (depth, y, pixel centres).  All of that is already data
in the tool: the manifest schema (``build.model``), the dialect table
(``compile.dialects``), the location tables (``translate.semantics``) and the
conventions (``compile.conventions``).  This module only formats that data, so
the page cannot drift from what the build writes: the README's section
"Drawing the outputs in your engine" is this module's output, and a test
compares the two.

``general()`` is that page; ``effect(manifest, name)`` is the same facts
worked out for one built effect (each parameter's offset and ``Globals[i]``
component, each sampler's unit, each pass's attributes and files).
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import types
import typing
from typing import Any

from toolchain.build import model
from toolchain.compile.conventions import CONVENTIONS, PIXEL_OFFSET_SCALE, UPPER_LEFT_UNIFORM
from toolchain.compile.dialects import DIALECTS, Dialect
from toolchain.translate.semantics import VARYING_LOCATIONS, VERTEX_INPUT_LOCATIONS, folded

# The README holds each generated section between a pair of these markers.
BEGIN = "<!-- lantern {}: begin (written by `lantern guide`; tests/test_guide.py compares) -->"
END = "<!-- lantern {}: end -->"


# -- the dialect table ---------------------------------------------------------------


def _uniforms_row(d: Dialect) -> str:
    if d.flattened_block:
        return (
            "`uniform vec4 Globals[N]`: the block's bytes as N vec4s in one "
            "`glUniform4fv` (a linker may drop the array if no stage reads it)"
        )
    if d.vulkan:
        return "std140 block `Globals`, `set = 0, binding = 0`"
    why = "ES 3.0 has none" if d.es else "GL 3.3 and macOS's GL 4.1 have none"
    return (
        f"std140 block `Globals`, no `layout(binding)` in the file ({why}): bind it to a "
        "binding point with `glUniformBlockBinding`"
    )


def _samplers_row(d: Dialect) -> str:
    if d.vulkan:
        return "combined image samplers, `set = 0, binding = 1 + sN`"
    return "`uniform samplerXD name`: set it to texture unit 1 + sN with `glUniform1i`"


def _inputs_row(d: Dialect) -> str:
    explicit = d.version >= (300 if d.es else 330)
    how = "`layout(location)` as in the table below" if explicit else (
        "no layout qualifiers: `glBindAttribLocation(name, location)` before linking, "
        "or look each up by name"
    )  # fmt: skip
    return f"`a_<SEMANTIC>`, {how}"


def _clip_row(d: Dialect) -> str:
    if "--fixup-clipspace" in d.cross_flags:
        return "z remapped to GL's [-w, w]; y as D3D"
    return "unchanged (Vulkan's [0, w] is D3D's); draw with a negative viewport height"


def dialect_table() -> str:
    rows = [
        "| dialect | file | uniforms | samplers | vertex inputs | clip space |",
        "| --- | --- | --- | --- | --- | --- |",
        "| SPIR-V (`spv`) | `vert.spv`, `frag.spv` | std140 block `Globals`, `set = 0, "
        "binding = 0` | combined image samplers, `set = 0, binding = 1 + sN` | "
        "`Location` decorations as in the table below | unchanged, as GLSL 450 |",
    ]
    for d in DIALECTS.values():
        rows.append(
            f"| {d.label} (`{d.id}`) | `vert.{d.id}.glsl`, `frag.{d.id}.glsl` | "
            f"{_uniforms_row(d)} | {_samplers_row(d)} | {_inputs_row(d)} | {_clip_row(d)} |"
        )
    return "\n".join(rows)


def location_tables() -> str:
    rows = [
        "| vertex input | location |   | varying | location |",
        "| --- | --- | --- | --- | --- |",
    ]
    left = folded(VERTEX_INPUT_LOCATIONS)
    right = folded(VARYING_LOCATIONS)
    for k in range(max(len(left), len(right))):
        a = left[k] if k < len(left) else ("", "")
        b = right[k] if k < len(right) else ("", "")
        rows.append(f"| {a[0]} | {a[1]} |   | {b[0]} | {b[1]} |")
    return "\n".join(rows)


# -- the schema reference --------------------------------------------------------------


def _comments(cls: type) -> dict[str, str]:
    """The trailing ``# comment`` of each field line of a dataclass's source."""
    try:
        source = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    out = {}
    for m in re.finditer(r"^    (\w+): [^#\n]*#\s*(.+)$", source, re.M):
        out[m.group(1)] = m.group(2).replace("fmt: skip", "").strip()
    return out


def _markdown(text: str) -> str:
    """A docstring's reStructuredText literals and line breaks as Markdown."""
    return re.sub(r"``([^`]+)``", r"`\1`", re.sub(r"\s*\n\s*", " ", text))


def _summary(cls: type) -> str:
    doc = inspect.getdoc(cls) or ""
    if doc.startswith(cls.__name__ + "("):  # dataclass's generated signature: no docstring
        return ""
    return _markdown(doc.split("\n\n")[0])


def _describe(tp: Any) -> tuple[str, type | None]:
    """A JSON type's words, and the model class it holds (to list below it)."""
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        inner = [a for a in args if a is not type(None)]
        words, cls = _describe(inner[0]) if len(inner) == 1 else (
            " or ".join(_describe(a)[0] for a in inner), None
        )  # fmt: skip
        return (f"{words} or null" if len(inner) < len(args) else words), cls
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            words, cls = _describe(args[0])
            return f"list of {words}", cls
        return "[" + ", ".join(_describe(a)[0] for a in args) + "]", None
    if origin is dict:
        words, cls = _describe(args[1])
        return f"object of {words}", cls
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        return tp.__name__, tp
    names = {str: "string", int: "integer", float: "number", bool: "boolean"}
    if tp in names:
        return names[tp], None
    return "any JSON value", None


def schema_reference() -> str:
    """Every key of ``manifest.json``, nested as in the file, from ``build.model``."""
    lines: list[str] = []
    seen: set[type] = set()

    def walk(cls: type, depth: int) -> None:
        hints = typing.get_type_hints(cls, vars(model))
        notes = _comments(cls)
        for f in dataclasses.fields(cls):
            if f.name == "other":  # SamplerStates: the states no engine samples with
                lines.append(f"{'  ' * depth}- other states (`srgbtexture`, ...): as written")
                continue
            words, inner = _describe(hints[f.name])
            if f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING:
                words = words.removesuffix(" or null") + ", left out when empty"
            note = f": {notes[f.name]}" if f.name in notes else ""
            lines.append(f"{'  ' * depth}- `{f.name}` ({words}){note}")
            if inner is not None and inner not in seen:
                seen.add(inner)
                summary = _summary(inner)
                if summary:
                    lines.append(f"{'  ' * (depth + 1)}- *{inner.__name__}*: {summary}")
                walk(inner, depth + 1)

    lines.append(f"- *Manifest* (schema {model.SCHEMA}): {_summary(model.Manifest)}")
    walk(model.Manifest, 0)
    return "\n".join(lines)


# -- the page ------------------------------------------------------------------------


def _convention(key: str) -> str:
    value = CONVENTIONS[key]
    if isinstance(value, dict):
        return "; ".join(f"{k}: {v}" for k, v in value.items())
    return str(value)


def general() -> str:
    """The README's section (between ``BEGIN`` and ``END``), without the markers."""
    y_scale = PIXEL_OFFSET_SCALE[1]
    out = [
        "Every pass has a vertex and a fragment stage in each dialect the project builds, "
        "listed in `manifest.json` with the layout they expect; `lantern guide EFFECT` "
        "prints this page's tables worked out for one built effect (each parameter's "
        "offset and `Globals[i]` component, each sampler's unit, each pass's attributes "
        "and files).",
        "",
        dialect_table(),
        "",
        "Attribute and varying locations, by semantic (a semantic outside the table gets the "
        "lowest free location; the manifest lists every one):",
        "",
        location_tables(),
        "",
        "What the application does, on every target:",
        "",
        f"- **Parameters**: {_convention('uniform_block')}. Each parameter's `offset` and "
        "`size` in the manifest are std140 bytes; "
        f"{_convention('numeric_parameters')}.",
        f"- **Matrices**: {_convention('matrix_upload')}; {_convention('mul')}.",
        f"- **Depth**: {_convention('clip_depth')}.",
        f"- **y**: {_convention('y')}; {_convention('texture_rows')}.",
        f"- **Pixel centres**: {_convention('pixel_centres')} "
        f"(y scaled by {y_scale}: see `compile/conventions.py`).",
        f"- **ddy**: {_convention('ddy')} (uniform `{UPPER_LEFT_UNIFORM}`).",
        f"- **Samplers**: {_convention('sampler_binding')}; each sampler's `states` in the "
        "manifest are the effect's sampler_state, for the application's sampler object.",
        f"- **Vertex colours**: {_convention('vertex_color_clamp')}.",
        "",
        "<details><summary>Every key of manifest.json (from toolchain/build/model.py)</summary>",
        "",
        schema_reference(),
        "",
        "</details>",
    ]
    return "\n".join(out) + "\n"


def scene_schema() -> str:
    """The scene file schema: ``scenes.loader``'s module comment, as Markdown."""
    from toolchain.scenes import loader

    doc = inspect.getdoc(loader) or ""
    head, _, rest = doc.partition("::\n")
    code: list[str] = []
    prose: list[str] = []
    for line in rest.splitlines():
        if not prose and (line.startswith("    ") or not line.strip()):
            code.append(line[4:])
        else:
            prose.append(line)
    intro = _markdown(head.split("\n", 1)[1].strip().removeprefix("Schema.").strip())
    body = "\n".join(code).strip("\n")
    after = _markdown(" ".join(x.strip() for x in prose if x.strip()))
    return f"{intro}:\n\n```toml\n{body}\n```\n\n{after}\n"


SECTIONS = {"guide": general, "scene schema": scene_schema}


def readme_section(readme: str, name: str) -> str | None:
    """The text between ``name``'s markers in ``readme`` (None when they are missing)."""
    begin, end = BEGIN.format(name), END.format(name)
    start = readme.find(begin)
    stop = readme.find(end)
    if start < 0 or stop < start:
        return None
    return readme[start + len(begin) : stop].strip("\n") + "\n"


def write_readme_section(readme: str, name: str) -> str:
    """``readme`` with ``name``'s section written anew between its markers."""
    begin, end = BEGIN.format(name), END.format(name)
    start, stop = readme.index(begin) + len(begin), readme.index(end)
    return readme[:start] + "\n" + SECTIONS[name]() + readme[stop:]


# -- one effect ------------------------------------------------------------------------


def _register(offset: int, size: int) -> str:
    """The ``Globals[i].xyzw`` components a parameter's bytes occupy (GLSL 120 / ES 100)."""
    first, last = offset // 16, (offset + size - 1) // 16
    if first == last:
        comps = "xyzw"[(offset % 16) // 4 : (offset % 16) // 4 + size // 4]
        return f"`Globals[{first}].{comps}`"
    return f"`Globals[{first}]`–`Globals[{last}]`"


def _upload(u: model.Uniform) -> str:
    if u.builtin == "pixel_offset":
        return "(1/W, -1/H, 0, 0) per viewport"
    layout = {"column_major": "M.T (columns)", "row_major": "M (rows)"}.get(u.matrix_layout or "")
    if u.builtin == "sprite":  # scenes.xna.sprite_batch_matrix
        return (
            "SpriteBatch's M: CreateOrthographicOffCenter(0, W, H, 0, 0, -1), after a "
            f"(-0.5, -0.5) translation with pixel offset d3d9; write {layout}"
        )
    if layout is not None:
        return layout
    base = u.type.rstrip("0123456789x")
    if base in ("bool", "int", "uint", "half", "double", "min16float", "min16int"):
        return "as float32"
    return ""


def effect(manifest: model.Manifest, name: str) -> str:
    """The layout of one built effect, as Markdown."""
    e = manifest.effects[name]
    block = e.uniform_block
    out = [
        f"# {name} (`{e.source}`)",
        "",
        f"Uniform block `{block.name}` (instance `{block.instance}`), {block.size} bytes, "
        f"set {block.set} binding {block.binding}; GLSL 120 / ES 100: "
        f"`uniform vec4 {block.legacy_array}`. Pixel offset: {e.pixel_offset}.",
        "",
        "| parameter | HLSL type | semantic | offset | size | GLSL 120 / ES 100 | write |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for u in e.uniforms:
        if u.offset is None:
            continue
        dims = "".join(f"[{n}]" for n in u.array)
        out.append(
            f"| `{u.name}{dims}` | {u.type} | {u.semantic or ''} | {u.offset} | {u.size} | "
            f"{_register(u.offset, u.size)} | {_upload(u)} |"
        )
    if e.samplers:
        out += [
            "",
            "| sampler | GLSL name | register | binding / unit | texture "
            "| filter (min, mag, mip) | address (u, v, w) |",
            "| --- | --- | --- | --- | --- | --- | --- |",
        ]
        for s in e.samplers:
            st = s.states
            out.append(
                f"| `{s.name}` | `{s.glsl}` | {s.register} | {s.binding} | {s.texture or ''} | "
                f"{st.min_filter}, {st.mag_filter}, {st.mip_filter} | "
                f"{st.address_u}, {st.address_v}, {st.address_w} |"
            )
    for t in e.techniques:
        for p in t.passes:
            out += ["", f"## {t.name} / {p.name}", ""]
            if p.render_states:
                states = ", ".join(f"{k} = {v}" for k, v in p.render_states)
                out += [f"Render states: {states}.", ""]
            out += ["| vertex input | location | GLSL name | type |", "| --- | --- | --- | --- |"]
            out += [
                f"| {v.semantic} | {v.location} | `{v.name}` | {v.type} |" for v in p.vertex_inputs
            ]
            out.append("")
            for stage_name in model.STAGES:
                stage = p.stages[stage_name]
                kinds = ", ".join(sorted(stage.files))
                folder = next(iter(stage.files.values())).path.rsplit("/", 1)[0]
                origin = " (lantern's sprite vertex stage)" if stage.builtin else ""
                out.append(
                    f"- {stage_name} `{stage.entry}` {stage.profile}{origin}: "
                    f"`{folder}/{stage_name}.*` ({kinds})"
                )
            for dialect, why in p.skipped_dialects.items():
                out.append(f"- no {dialect}: {why}")
    return "\n".join(out) + "\n"
