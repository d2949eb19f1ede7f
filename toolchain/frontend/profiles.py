"""The shader profiles lantern compiles, and what each one allows.

One table, ``PROFILES``: the effect model accepts exactly these profile names,
and the profile rules (``translate.profile_rules``, ``compile.slots``) hold
every shader to its row, as fxc does.  The figures are the Direct3D 9 shader
model's, from the DirectX SDK reference ("Shader Models vs Shaders", the
``vs_1_1`` / ``vs_2_0`` / ``vs_2_x`` / ``vs_3_0`` and ``ps_1_x`` / ``ps_2_0`` /
``ps_2_x`` / ``ps_3_0`` register and instruction pages):

* **float constants**: vs_1_1 96 (the minimum a vs_1_1 device has); vs_2_0,
  vs_2_x, vs_3_0 256; ps_1_x 8; ps_2_0 and ps_2_x 32; ps_3_0 224.
* **samplers**: ps_1_1-1_3 4, ps_1_4 6, ps_2_0 and later 16; vertex texture
  fetch only in vs_3_0, 4 samplers.
* **instruction slots**: vs_1_1 128; vs_2_0 256; vs_2_x 256; vs_3_0 512 (at
  least); ps_2_0 64 arithmetic + 32 texture; ps_2_a and ps_2_b 512
  (ps_2_a: arithmetic and texture share them); ps_3_0 512 (at least).
  ps_1_x counts are not modelled (``slots`` None).
* **gradients** (``ddx``, ``ddy``, ``fwidth``, ``tex*grad``: dsx/dsy/texldd):
  ps_2_a (D3DPS20CAPS_GRADIENTINSTRUCTIONS) and ps_3_0.
* **explicit LOD** (``tex*lod``: texldl): ps_3_0 and vs_3_0.
* **flow control** (a loop whose bound is not known when compiling): the
  ``loop`` / ``rep`` instructions with integer constants exist from vs_2_0 and
  in ps_2_a / ps_3_0; ps_1_x, ps_2_0, ps_2_b and vs_1_1 have none, so fxc must
  unroll every loop there.
* **VPOS / VFACE**: ps_3_0 only.
* **input registers**: ps_1_1-1_3 TEXCOORD0-3, ps_1_4 TEXCOORD0-5, ps_2_0 and
  ps_2_x TEXCOORD0-7 and COLOR0-1; ps_3_0 ten input registers (TEXCOORD0-9,
  COLOR0-1 among them); vs_1_1-vs_2_x outputs TEXCOORD0-7 and COLOR0-1;
  vs_3_0 twelve output registers.
* **render targets** (COLORn outputs): ps_1_x 1, ps_2_0 and later 4.

MonoGame's DirectX template compiles ``*_4_0_level_9_1`` / ``_9_3``: Direct3D
11 feature levels 9.1 and 9.3, which run on SM2 hardware.  lantern holds
``level_9_1`` to ps_2_0 / vs_2_0 and ``level_9_3`` to ps_2_b / vs_2_0 (9.3 has
the longer shaders of ps_2_x but no gradient instructions).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Profile:
    name: str
    stage: str  # "vert" | "frag"
    model: int  # 1, 2 or 3
    float_constants: int
    samplers: int
    slots: tuple[int, int] | int | None  # (arithmetic, texture), a shared total, or unknown
    gradients: bool = False
    explicit_lod: bool = False
    flow_control: bool = False
    system_values: bool = False  # VPOS, VFACE
    texcoords: int = 8  # TEXCOORD0..n-1 in (pixel) or out (vertex)
    colors: int = 2  # COLOR0..n-1 in (pixel) or out (vertex)
    render_targets: int = 4
    like: str | None = None  # the D3D9 profile a feature-level-9 profile is held to


def _vs(name: str, model: int, constants: int, slots: int, **kw: object) -> Profile:
    return Profile(name, "vert", model, constants, 0, slots, **kw)  # type: ignore[arg-type]


def _ps(
    name: str, model: int, constants: int, samplers: int, slots: object, **kw: object
) -> Profile:
    return Profile(name, "frag", model, constants, samplers, slots, **kw)  # type: ignore[arg-type]


PROFILES: dict[str, Profile] = {
    p.name: p
    for p in (
        _vs("vs_1_1", 1, 96, 128),
        _vs("vs_2_0", 2, 256, 256, flow_control=True),
        _vs("vs_2_a", 2, 256, 256, flow_control=True),
        _vs("vs_2_x", 2, 256, 256, flow_control=True),
        _vs("vs_3_0", 3, 256, 512, flow_control=True, explicit_lod=True, texcoords=10),
        _vs("vs_4_0_level_9_1", 2, 256, 256, flow_control=True, like="vs_2_0"),
        _vs("vs_4_0_level_9_3", 2, 256, 256, flow_control=True, like="vs_2_0"),
        _ps("ps_1_1", 1, 8, 4, None, texcoords=4, render_targets=1),
        _ps("ps_1_2", 1, 8, 4, None, texcoords=4, render_targets=1),
        _ps("ps_1_3", 1, 8, 4, None, texcoords=4, render_targets=1),
        _ps("ps_1_4", 1, 8, 6, None, texcoords=6, render_targets=1),
        _ps("ps_2_0", 2, 32, 16, (64, 32)),
        _ps("ps_2_a", 2, 32, 16, 512, gradients=True, flow_control=True),
        _ps("ps_2_b", 2, 32, 16, 512),
        _ps("ps_2_x", 2, 32, 16, 512, gradients=True, flow_control=True),
        _ps("ps_3_0", 3, 224, 16, 512, gradients=True, explicit_lod=True, flow_control=True,
            system_values=True, texcoords=10),
        _ps("ps_4_0_level_9_1", 2, 32, 16, (64, 32), like="ps_2_0"),
        _ps("ps_4_0_level_9_3", 2, 32, 16, 512, like="ps_2_b"),
    )
}  # fmt: skip


def names(stage: str) -> list[str]:
    """The profile names of one stage, in the table's order."""
    return [p.name for p in PROFILES.values() if p.stage == stage]


def needing(stage: str, capability: str) -> list[str]:
    """The profiles of a stage that have a capability (a ``Profile`` flag)."""
    return [p.name for p in PROFILES.values() if p.stage == stage and getattr(p, capability)]
