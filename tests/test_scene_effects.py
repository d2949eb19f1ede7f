"""``Scene.effects``: every effect a scene renders (``toolchain/scenes/loader.py``).

The objects' effects come first, in file order, then the one the ``[bloom]``
chain renders; each name once, spelt as the scene's ``effect`` keys spell it.
The scenes are the repository's own (``hlsl/scenes``) plus a few written here.
"""

from __future__ import annotations

from pathlib import Path

from toolchain.scenes.loader import BLOOM_EFFECT, load_scene

SCENES = Path(__file__).resolve().parent.parent / "hlsl" / "scenes"

OBJECT = """
[[objects]]
effect = "{effect}"
technique = "T"
reference = "lamp"
"""


def _scene(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_bloom_chain_renders_bloom_fx() -> None:
    assert BLOOM_EFFECT == "bloom.fx"
    assert (SCENES.parent / BLOOM_EFFECT).is_file()


def test_single_effect_scene_renders_only_its_effect() -> None:
    scene = load_scene(SCENES / "lamp_face.toml")
    assert scene.bloom is None
    assert scene.effects == ("lamp.fx",)
    assert load_scene(SCENES / "fin_lamp.toml").effects == ("fin_lamp.fx",)
    assert load_scene(SCENES / "lamp_bloom_off.toml").effects == ("lamp.fx",)


def test_scene_with_bloom_renders_bloom_after_its_object() -> None:
    scene = load_scene(SCENES / "lamp_bloom_on.toml")
    assert scene.bloom is not None
    assert scene.effects == ("lamp.fx", "bloom.fx")


def test_festival_renders_each_objects_effect_once_and_bloom() -> None:
    scene = load_scene(SCENES / "festival.toml")
    assert [o.effect for o in scene.objects] == ["lamp.fx", "lamp.fx", "fin_lamp.fx", "fin_lamp.fx"]
    assert scene.effects == ("lamp.fx", "fin_lamp.fx", "bloom.fx")
    assert scene.effect == "lamp.fx, fin_lamp.fx"  # the listing's column is unchanged


def test_every_repository_scene_lists_its_objects_and_bloom() -> None:
    paths = sorted(SCENES.glob("*.toml"))
    assert len(paths) >= 3
    for path in paths:
        scene = load_scene(path)
        effects = scene.effects
        assert len(set(effects)) == len(effects), path.name
        assert set(effects) == {o.effect for o in scene.objects} | (
            {"bloom.fx"} if scene.bloom is not None else set()
        ), path.name
        assert effects[0] == scene.objects[0].effect, path.name


def test_order_follows_the_objects_and_duplicates_collapse(tmp_path: Path) -> None:
    text = "".join(
        OBJECT.format(effect=e) for e in ("b.fx", "sub/a.fx", "b.fx", "c.fx", "sub/a.fx")
    )
    assert load_scene(_scene(tmp_path, text)).effects == ("b.fx", "sub/a.fx", "c.fx")
    bloomed = _scene(tmp_path, text + "\n[bloom]\nthreshold = 0.5\n", "bloomed.toml")
    assert load_scene(bloomed).effects == ("b.fx", "sub/a.fx", "c.fx", "bloom.fx")


def test_an_object_drawn_with_bloom_fx_is_not_listed_twice(tmp_path: Path) -> None:
    text = OBJECT.format(effect="bloom.fx") + OBJECT.format(effect="lamp.fx") + "\n[bloom]\n"
    assert load_scene(_scene(tmp_path, text)).effects == ("bloom.fx", "lamp.fx")
