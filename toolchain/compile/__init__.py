"""Compile steps: the external tools (glslang, spirv-val, SPIRV-Cross) and the
small SPIR-V edits and reflection lantern does between them."""
