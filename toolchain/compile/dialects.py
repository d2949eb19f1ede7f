"""The five GLSL dialects lantern emits, and how each is made and checked.

dialect id -> (label, SPIRV-Cross flags, extra glslangValidator flags for the
re-validation).  A module of its own so that reading the manifest (a no-op
``lantern check``) does not import the compile pipeline.
"""

from __future__ import annotations

# dialect -> (label, SPIRV-Cross flags, glslang validation flags)
DIALECTS: dict[str, tuple[str, list[str], list[str]]] = {
    "330": ("GLSL 330 core", ["--version", "330", "--no-es", "--fixup-clipspace"], []),
    "120": ("GLSL 120", ["--version", "120", "--no-es", "--flatten-ubo", "--fixup-clipspace"], []),
    "100es": (
        "GLSL ES 100",
        ["--version", "100", "--es", "--flatten-ubo", "--fixup-clipspace"],
        [],
    ),
    "300es": ("GLSL ES 300", ["--version", "300", "--es", "--fixup-clipspace"], []),
    "450": (
        "GLSL 450 (Vulkan)",
        ["--version", "450", "--vulkan-semantics"],
        ["-V", "--target-env", "vulkan1.1"],
    ),
}
