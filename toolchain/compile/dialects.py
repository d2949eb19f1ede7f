"""The five GLSL dialects lantern emits: how each is made, checked, and what it lacks.

A module of its own so that reading the manifest (a no-op ``lantern check``)
does not import the compile pipeline.  The compile step asks a ``Dialect``
for a capability (``has_determinant``...) instead of testing its id.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Dialect:
    id: str  # the manifest's and the file names' spelling: "330", "100es"
    label: str
    version: int
    es: bool
    cross_flags: tuple[str, ...]  # SPIRV-Cross
    validate_flags: tuple[str, ...] = ()  # extra glslangValidator flags for the re-validation
    # GLSL ES 100 (WebGL 1 class) lacks constructs SM2 HLSL has (non-square matrices,
    # several render targets, integer %): a pass it cannot express skips it with a
    # warning and a manifest entry (``skipped_dialects``) instead of failing the effect.
    optional: bool = False

    @property
    def has_determinant(self) -> bool:  # GLSL 1.50 / ES 3.00 added it
        return self.version >= (300 if self.es else 150)

    @property
    def has_non_square_matrices(self) -> bool:
        return not (self.es and self.version < 300)

    @property
    def has_array_constructors(self) -> bool:
        return not (self.es and self.version < 300)

    @property
    def has_frag_depth(self) -> bool:  # gl_FragDepth without GL_EXT_frag_depth
        return not (self.es and self.version < 300)

    @property
    def vulkan(self) -> bool:
        """GLSL for Vulkan: set/binding decorations, Vulkan's clip space."""
        return "--vulkan-semantics" in self.cross_flags

    @property
    def flattened_block(self) -> bool:
        """The uniform block as the register array ``uniform vec4 Globals[N]``."""
        return "--flatten-ubo" in self.cross_flags

    @property
    def window_y_up(self) -> bool:
        """An OpenGL dialect: ``dFdy`` is along GL's window y, which points up the
        picture on a lower-left-origin framebuffer (GL's default)."""
        return not self.vulkan

    @property
    def vertex_lod_extension(self) -> str | None:
        """The extension a vertex shader's ``texture*Lod`` needs, if any."""
        return "GL_ARB_shader_texture_lod" if not self.es and self.version < 130 else None


# SPIRV-Cross gives GLSL below 4.20 layout(binding) qualifiers behind an
# #extension GL_ARB_shading_language_420pack it only enables where the driver has
# it; macOS's OpenGL 4.1 does not, and rejects such a file ("Unknown identifier
# 'binding' in layout").  --no-420pack-extension leaves the qualifiers out: the
# application binds the block and the samplers itself (lantern guide says how,
# and the gl engine always did).
_NO_420PACK = "--no-420pack-extension"

_LIST = [
    Dialect(
        "330", "GLSL 330 core", 330, False,
        ("--version", "330", "--no-es", "--fixup-clipspace", _NO_420PACK),
    ),
    Dialect(
        "120", "GLSL 120", 120, False,
        ("--version", "120", "--no-es", "--flatten-ubo", "--fixup-clipspace", _NO_420PACK),
    ),
    Dialect(
        "100es", "GLSL ES 100", 100, True,
        ("--version", "100", "--es", "--flatten-ubo", "--fixup-clipspace"), optional=True,
    ),
    Dialect("300es", "GLSL ES 300", 300, True, ("--version", "300", "--es", "--fixup-clipspace")),
    Dialect(
        "450", "GLSL 450 (Vulkan)", 450, False, ("--version", "450", "--vulkan-semantics"),
        ("-V", "--target-env", "vulkan1.1"),
    ),
]  # fmt: skip
DIALECTS: dict[str, Dialect] = {d.id: d for d in _LIST}
