"""Validation scenes: TOML files under hlsl/scenes/, their geometry, camera and textures."""
