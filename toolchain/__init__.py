"""lantern: keeps SM2.0 HLSL effects canonical, turns them into SPIR-V and
GLSL, and proves the translation by rendering."""

__version__ = "0.4.0"
