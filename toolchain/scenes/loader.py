"""Scene files: ``hlsl/scenes/*.toml``.

Schema (every key but ``effect``, ``technique`` and ``reference`` optional)::

    name = "lamp-face"              # default: the file name without .toml
    description = "..."
    effect = "lamp.fx"              # file under the source folder
    technique = "Lamp"              # a technique of that effect (its passes draw in order)
    reference = "lamp"              # the NumPy reference model (toolchain.engines.ref.models)
    size = [256, 256]               # width, height in pixels, 1..4096
    clear_color = [r, g, b, a]      # 0..1

    [geometry]
    kind = "cube"                   # cube | quad
    size = 1.0                      # cube edge
    uv_scale = [1.0, 1.0]           # face uv = [0,1]² * uv_scale + uv_offset
    uv_offset = [0.0, 0.0]

    [transform]                     # the WORLD matrix: scale, then rotate x, y, z, then translate
    scale = [1, 1, 1]
    rotate = [0, 0, 0]              # degrees about x, y, z
    translate = [0, 0, 0]

    [camera]                        # VIEW (look-at) and PROJECTION (perspective), as XNA builds them
    eye = [0, 0, 3]
    target = [0, 0, 0]
    up = [0, 1, 0]
    fov_y = 45.0                    # degrees
    near = 0.1
    far = 100.0

    [uniforms]                      # by HLSL parameter name; numbers or lists of numbers
    lightPower = 1.5

    [textures]                      # by texture parameter name
    paperTexture = { generator = "paper", size = 256, seed = 7 }   # or { file = "x.png" }

Parameters whose semantic is WORLD, VIEW, PROJECTION, VIEWPROJECTION,
WORLDVIEWPROJECTION or CAMERAPOSITION are bound from the transform and
camera unless ``[uniforms]`` sets them.  Every other parameter needs a value
here or a default in the effect.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from toolchain.config import Config
from toolchain.diagnostics import Coord, Diagnostic, LanternError
from toolchain.frontend.source import display_path

MAX_SIZE = 4096
_TOP_KEYS = {
    "name",
    "description",
    "effect",
    "technique",
    "reference",
    "size",
    "clear_color",
    "geometry",
    "transform",
    "camera",
    "uniforms",
    "textures",
}
_SECTIONS: dict[str, dict[str, Any]] = {
    "geometry": {"kind": "cube", "size": 1.0, "uv_scale": [1.0, 1.0], "uv_offset": [0.0, 0.0]},
    "transform": {
        "scale": [1.0, 1.0, 1.0],
        "rotate": [0.0, 0.0, 0.0],
        "translate": [0.0, 0.0, 0.0],
    },
    "camera": {
        "eye": [0.0, 0.0, 3.0],
        "target": [0.0, 0.0, 0.0],
        "up": [0.0, 1.0, 0.0],
        "fov_y": 45.0,
        "near": 0.1,
        "far": 100.0,
    },
}


@dataclass
class TextureSource:
    generator: str | None
    file: Path | None
    size: int
    seed: int


@dataclass
class Scene:
    name: str
    path: Path
    display: str
    description: str
    effect: str
    technique: str
    reference: str
    width: int
    height: int
    clear_color: tuple[float, float, float, float]
    geometry: dict[str, Any]
    transform: dict[str, Any]
    camera: dict[str, Any]
    uniforms: dict[str, Any]
    textures: dict[str, TextureSource] = field(default_factory=dict)


class _Reader:
    def __init__(self, path: Path, text: str) -> None:
        self.path = path
        self.display = display_path(path)
        self.lines = text.splitlines()
        self.errors: list[Diagnostic] = []

    def line_of(self, section: str | None, key: str | None) -> int:
        """Best-effort line of ``key`` in ``[section]`` (TOML parsers give no positions)."""
        in_section = section is None
        for i, line in enumerate(self.lines, 1):
            stripped = line.strip()
            if stripped.startswith("["):
                in_section = section is not None and stripped.strip("[] ") == section
                if key is None and in_section:
                    return i
                continue
            if in_section and key is not None and re.match(rf"^{re.escape(key)}\s*=", stripped):
                return i
        return 1

    def fail(
        self, section: str | None, key: str | None, message: str, code: str = "FX6001"
    ) -> None:
        where = ".".join(x for x in (section, key) if x)
        prefix = f"{where}: " if where else ""
        self.errors.append(
            Diagnostic(Coord(self.display, self.line_of(section, key), 1), prefix + message, code)
        )

    def number(self, section: str | None, key: str, value: Any, lo: float | None = None) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(section, key, f"must be a number, not {_kind(value)}")
            return 0.0
        if lo is not None and value <= lo:
            self.fail(section, key, f"must be greater than {lo:g}")
        return float(value)

    def vector(self, section: str | None, key: str, value: Any, n: int) -> list[float]:
        if not isinstance(value, list) or len(value) != n:
            self.fail(section, key, f"must be a list of {n} numbers")
            return [0.0] * n
        return [self.number(section, key, v) for v in value]


def _kind(value: Any) -> str:
    return {str: "a string", bool: "a boolean", list: "a list", dict: "a table"}.get(
        type(value), type(value).__name__
    )


def load_scene(path: Path) -> Scene:
    display = display_path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise LanternError.at(Coord(display, 1, 1), "no such scene file", "FX6001") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise LanternError.at(
            Coord(display, 1, 1), f"cannot read scene file: {exc}", "FX6001"
        ) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(exc))
        coord = Coord(display, int(m.group(1)), int(m.group(2))) if m else Coord(display, 1, 1)
        raise LanternError.at(
            coord, f"not valid TOML: {str(exc).split(' (at line')[0]}", "FX6002"
        ) from None
    r = _Reader(path, text)
    for key in data:
        if key not in _TOP_KEYS:
            r.fail(None, key, f"unknown key (expected one of {', '.join(sorted(_TOP_KEYS))})")
    strings = {}
    for key in ("effect", "technique", "reference"):
        value = data.get(key)
        if not isinstance(value, str) or not value:
            r.fail(
                None,
                key if key in data else None,
                f"{key} must be a non-empty string"
                if key in data
                else f"missing required key {key}",
            )  # noqa: E501
            value = ""
        strings[key] = value
    name = data.get("name", path.stem)
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]*", name):
        r.fail(None, "name", "must be letters, digits, '-', '_' or '.'")
        name = path.stem
    size = data.get("size", [256, 256])
    width = height = 256
    if (
        not isinstance(size, list)
        or len(size) != 2
        or not all(isinstance(v, int) and not isinstance(v, bool) for v in size)
    ):  # noqa: E501
        r.fail(None, "size", "must be [width, height] in whole pixels")
    elif not all(1 <= v <= MAX_SIZE for v in size):
        r.fail(None, "size", f"each side must be 1..{MAX_SIZE} pixels, not {size[0]}x{size[1]}")
    else:
        width, height = size
    clear = r.vector(None, "clear_color", data.get("clear_color", [0.0, 0.0, 0.0, 1.0]), 4)
    sections: dict[str, dict[str, Any]] = {}
    for section, defaults in _SECTIONS.items():
        given = data.get(section, {})
        if not isinstance(given, dict):
            r.fail(section, None, "must be a table")
            given = {}
        merged = dict(defaults)
        for key, value in given.items():
            if key not in defaults:
                r.fail(section, key, f"unknown key (expected one of {', '.join(defaults)})")
                continue
            d = defaults[key]
            if isinstance(d, list):
                merged[key] = r.vector(section, key, value, len(d))
            elif isinstance(d, float):
                merged[key] = r.number(
                    section, key, value, 0.0 if key in ("size", "fov_y", "near", "far") else None
                )
            else:
                if not isinstance(value, str):
                    r.fail(section, key, f"must be a string, not {_kind(value)}")
                merged[key] = value
        sections[section] = merged
    if sections["geometry"]["kind"] not in ("cube", "quad"):
        r.fail(
            "geometry", "kind", f"unknown geometry {sections['geometry']['kind']!r} (cube, quad)"
        )
    cam = sections["camera"]
    if cam["near"] >= cam["far"]:
        r.fail("camera", "far", "must be greater than near")
    uniforms = data.get("uniforms", {})
    if not isinstance(uniforms, dict):
        r.fail("uniforms", None, "must be a table")
        uniforms = {}
    for key, value in uniforms.items():
        flat = value if isinstance(value, list) else [value]
        if not flat or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in _flatten(flat)
        ):
            r.fail("uniforms", key, f"must be a number or a list of numbers, not {_kind(value)}")
    textures: dict[str, TextureSource] = {}
    tex = data.get("textures", {})
    if not isinstance(tex, dict):
        r.fail("textures", None, "must be a table")
        tex = {}
    for key, value in tex.items():
        if not isinstance(value, dict):
            r.fail(
                "textures",
                key,
                'must be a table such as { generator = "paper" } or { file = "x.png" }',
            )
            continue
        gen, file = value.get("generator"), value.get("file")
        if (gen is None) == (file is None):
            r.fail("textures", key, "needs exactly one of generator or file")
            continue
        if gen is not None and gen != "paper":
            r.fail("textures", key, f"unknown generator {gen!r} (paper)")
            continue
        tsize, seed = value.get("size", 256), value.get("seed", 7)
        if not isinstance(tsize, int) or isinstance(tsize, bool) or not 1 <= tsize <= MAX_SIZE:
            r.fail("textures", key, f"size must be a whole number 1..{MAX_SIZE}")
            continue
        if not isinstance(seed, int) or isinstance(seed, bool):
            r.fail("textures", key, "seed must be a whole number")
            continue
        fpath = None
        if file is not None:
            fpath = (path.parent / str(file)).resolve()
            if not fpath.is_file():
                r.fail("textures", key, f"no such image file {file}")
                continue
        textures[key] = TextureSource(gen, fpath, tsize, seed)
    if r.errors:
        raise LanternError(r.errors)
    return Scene(
        name=name,
        path=path.resolve(),
        display=display,
        description=str(data.get("description", "")),
        effect=strings["effect"],
        technique=strings["technique"],
        reference=strings["reference"],
        width=width,
        height=height,
        clear_color=(clear[0], clear[1], clear[2], clear[3]),
        geometry=sections["geometry"],
        transform=sections["transform"],
        camera=sections["camera"],
        uniforms=dict(uniforms),
        textures=textures,
    )


def _flatten(values: list[Any]) -> list[Any]:
    out: list[Any] = []
    for v in values:
        out.extend(_flatten(v) if isinstance(v, list) else [v])
    return out


def scene_files(config: Config) -> list[Path]:
    if not config.scenes.is_dir():
        return []
    return sorted(config.scenes.glob("*.toml"))


def load_scenes(paths: list[Path]) -> list[Scene]:
    scenes: list[Scene] = []
    errors: list[Diagnostic] = []
    for p in paths:
        try:
            scenes.append(load_scene(p))
        except LanternError as exc:
            errors.extend(exc.diagnostics)
    names = [s.name for s in scenes]
    for s in scenes:
        if names.count(s.name) > 1:
            errors.append(
                Diagnostic(Coord(s.display, 1, 1), f"scene name {s.name} is used twice", "FX6003")
            )
    if errors:
        raise LanternError(errors)
    return scenes


def list_scenes(config: Config) -> list[str]:
    return [
        f"{s.name}\t{s.effect}\t{s.technique}\t{s.description}".rstrip()
        for s in load_scenes(scene_files(config))
    ]
