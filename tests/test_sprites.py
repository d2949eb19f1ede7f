"""``kind = "sprite"``: SpriteBatch sprites in scenes, drawn by the sprite vertex shader."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tests.validate_helpers import run_lantern
from toolchain.scenes.geometry import sprite

TINT = """sampler TextureSampler : register(s0);
float4 TintPS(float4 color : COLOR0, float2 uv : TEXCOORD0) : COLOR0
{
    return tex2D(TextureSampler, uv) * color;
}
technique Sprite
{
    pass P0
    {
        AlphaBlendEnable = true; SrcBlend = SrcAlpha; DestBlend = InvSrcAlpha; ZEnable = false;
        PixelShader = compile ps_2_0 TintPS();
    }
}
"""

OBJECT = """[[objects]]
effect = "tint.fx"
technique = "Sprite"
[objects.geometry]
kind = "sprite"
rect = {rect}
color = {color}
uv_rect = {uv}
[objects.textures]
s0 = {{ generator = "paper", size = 32, seed = {seed} }}
"""


def test_a_sprite_is_its_rectangle_colour_and_texture_area() -> None:
    m = sprite(96, 64, (8, 4, 48, 32), (1.0, 0.5, 0.25, 0.75), (0.25, 0.0, 0.75, 0.5))
    assert m.streams["POSITION0"].tolist() == [[8, 4, 0], [56, 4, 0], [56, 36, 0], [8, 36, 0]]
    assert m.streams["TEXCOORD0"].tolist() == [[0.25, 0.0], [0.75, 0.0], [0.75, 0.5], [0.25, 0.5]]
    assert np.array_equal(m.streams["COLOR0"], np.tile([1.0, 0.5, 0.25, 0.75], (4, 1)))
    assert m.indices.tolist() == [[0, 1, 2], [0, 2, 3]]
    whole = sprite(96, 64)  # no size: the whole target, as fullscreen
    assert whole.streams["POSITION0"][2].tolist() == [96, 64, 0]


def test_overlapping_blended_sprites_pass_on_every_backend(tmp_path: Path) -> None:
    root = tmp_path / "game"
    (root / "fx" / "scenes").mkdir(parents=True)
    (root / "pyproject.toml").write_text(
        '[tool.lantern]\nsource = "fx"\noutput = "gen"\nauto_scenes = false\n'
    )
    (root / "fx" / "tint.fx").write_text(TINT)
    objects = [
        OBJECT.format(rect="[8, 8, 48, 32]", color="[1.0, 0.8, 0.6, 0.7]", uv="[0, 0, 1, 1]", seed=1),
        OBJECT.format(
            rect="[40, 24, 48, 32]", color="[0.6, 0.8, 1.0, 0.5]", uv="[0.25, 0.25, 0.75, 0.75]",
            seed=2,
        ),
    ]  # fmt: skip
    (root / "fx" / "scenes" / "two.toml").write_text(
        'name = "two-sprites"\nsize = [96, 64]\nclear_color = [0.1, 0.2, 0.3, 1.0]\n'
        + "".join(objects)
    )
    assert run_lantern("build", cwd=root).returncode == 0
    proc = run_lantern("validate", "--backends", "gl,vk", cwd=root)
    assert proc.returncode == 0, proc.stderr
    for case in ("gl330", "gl120", "vk", "vk450"):
        assert f"two-sprites {case}: PASS" in proc.stderr


def test_automatic_scenes_of_blended_sprites_register(tmp_path: Path) -> None:
    """sprites.fx's techniques alone over the clear colour: a soft disc whose alpha
    fades to zero covers its whole quad but shows only the disc. The registration
    compares what the pictures show (it compared the quad's coverage with the
    backend's disc and failed every blended technique at IoU 0.16)."""
    import json

    from tests.conftest import REPO

    report = tmp_path / "r"
    proc = run_lantern(
        "validate", "--effect", str(REPO / "hlsl" / "sprites.fx"), "--backends", "gl,vk",
        "--report", str(report), cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    cases = json.loads((report / "report.json").read_text())["cases"]
    blended = [c for c in cases if c["scene"] in ("sprites/AlphaBlended", "sprites/Additive")]
    assert len(blended) == 8 and {c["status"] for c in blended} == {
        "pass"
    }  # 2 x gl330 gl120 vk vk450
    assert all(c["metrics"]["coverage_iou"] >= 0.98 for c in blended)
