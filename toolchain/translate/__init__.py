"""Effect model → one glslang-ready HLSL translation unit per pass and stage."""
