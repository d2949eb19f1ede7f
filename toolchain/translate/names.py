"""How the translation unit spells the effect's identifiers (no heavy imports: the
manifest reads it on the no-op path).

Names the unit cannot keep are spelled ``lantern_<name>`` there:

* ``main``: glslang compiles the unit with ``-e main --source-entrypoint
  lantern_main``, so a user function called ``main`` collides with the entry
  point (glslang 12 then writes SPIR-V that spirv-val rejects);
* a sampler named after a GLSL keyword or built-in function (``input``,
  ``smooth``, ``mix``...): SPIRV-Cross renames such names on its own (``mix``
  -> ``_mix``), harmless for every other identifier, but GLSL 120 and ES 100
  bind a sampler by its name, so the unit renames it first and the manifest
  records the name the GLSL has (``glsl_name``).
"""

from __future__ import annotations

GLSL_RESERVED = frozenset({
    "attribute", "varying", "layout", "flat", "smooth", "patch", "sample", "subroutine",
    "invariant", "coherent", "restrict", "readonly", "writeonly", "resource", "lowp",
    "mediump", "highp", "precision", "input", "output", "common", "partition", "active",
    "filter", "superp", "union", "enum", "class", "goto", "public", "sizeof", "cast",
    "namespace", "using", "fvec2", "fvec3", "fvec4", "hvec2", "hvec3", "hvec4", "mix", "fract",
    "mod", "inversesqrt", "texture2D", "texture3D", "textureCube", "dFdx", "dFdy",
    "greaterThan", "lessThan", "equal", "notEqual", "not",
})  # fmt: skip
ENTRY_CLASH = "main"


def code_name(name: str) -> str:
    """How the unit spells a function or variable of the effect."""
    return f"lantern_fx_{name}" if name == ENTRY_CLASH else name


def sampler_name(name: str) -> str:
    """How the unit (and so the GLSL) spells a sampler."""
    return f"lantern_{name}" if name in GLSL_RESERVED else code_name(name)


def renames(samplers: list[str]) -> dict[str, str]:
    """Every identifier the unit spells differently, for an effect with these samplers."""
    out = {ENTRY_CLASH: code_name(ENTRY_CLASH)}
    out.update((s, sampler_name(s)) for s in samplers if sampler_name(s) != s)
    return out
