#!/bin/sh
# Regenerates the fixture exactly as lantern's compiler will emit it.
set -e
cd "$(dirname "$0")"
for s in vert frag; do
  glslangValidator -V -S $s -e main -D --hlsl-dx9-compatible -o $s.spv $s.hlsl >/dev/null
  spirv-val $s.spv
  spirv-cross $s.spv --version 330 --no-es --fixup-clipspace --output $s.330.glsl
  spirv-cross $s.spv --version 120 --no-es --flatten-ubo --fixup-clipspace --output $s.120.glsl
  spirv-cross $s.spv --version 450 --vulkan-semantics --output $s.450.glsl
done
