"""Bind a scene to the manifest: the DrawCall, uniforms packed from reflection.

Uniforms are written at the offsets the manifest read from the SPIR-V (never
hand-written offsets); matrices follow the manifest's ``matrix_layout``
(see ``toolchain.compile.conventions``); sampler filter and address modes
come from the manifest's sampler states.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from toolchain.diagnostics import Coord, Diagnostic, EnvironmentProblem, LanternError
from toolchain.engines.base import DrawCall, Texture, VertexAttribute
from toolchain.frontend.source import display_path
from toolchain.scenes import geometry, xna
from toolchain.scenes.loader import Scene, TextureSource

_NUMERIC = re.compile(r"^(bool|int|uint|dword|half|float|double)([1-4])?(?:x([1-4]))?$")
SEMANTIC_BINDINGS = (
    "WORLD",
    "VIEW",
    "PROJECTION",
    "VIEWPROJECTION",
    "WORLDVIEWPROJECTION",
    "CAMERAPOSITION",
)


@dataclass
class Generated:
    folder: Path
    manifest: dict[str, Any]

    def read(self, rel: str) -> bytes:
        return (self.folder / rel).read_bytes()


def load_generated(folder: Path) -> Generated:
    path = folder / "manifest.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise EnvironmentProblem(
            f"{display_path(path)} not found: run `lantern build` first", "FX6010"
        ) from None
    except (OSError, ValueError) as exc:
        raise EnvironmentProblem(
            f"{display_path(path)} is not a readable manifest: {exc}", "FX6010"
        ) from None
    return Generated(folder, data)


def _shape(type_name: str) -> tuple[int, int] | None:
    """(rows, columns) of a numeric HLSL type; vectors are (1, n)."""
    m = _NUMERIC.match(type_name)
    if not m:
        return None
    if m.group(3):
        return int(m.group(2)), int(m.group(3))
    return 1, int(m.group(2) or 1)


def camera_matrices(scene: Scene) -> dict[str, npt.NDArray[np.float64]]:
    t = scene.transform
    world = xna.scale(t["scale"])
    for axis, deg in zip("xyz", t["rotate"], strict=True):
        world = world @ xna.rotation(axis, deg)
    world = world @ xna.translation(t["translate"])
    c = scene.camera
    view = xna.look_at(c["eye"], c["target"], c["up"])
    proj = xna.perspective(c["fov_y"], scene.width / scene.height, c["near"], c["far"])
    return {
        "WORLD": world,
        "VIEW": view,
        "PROJECTION": proj,
        "VIEWPROJECTION": view @ proj,
        "WORLDVIEWPROJECTION": world @ view @ proj,
        "CAMERAPOSITION": np.asarray(c["eye"], dtype=np.float64),
    }


@cache
def _paper(size: int, seed: int) -> npt.NDArray[np.uint8]:
    from toolchain.scenes.paper import paper_texture

    return paper_texture(size, seed)


def texture_image(src: TextureSource) -> npt.NDArray[np.uint8]:
    if src.generator == "paper":
        return _paper(src.size, src.seed)
    from PIL import Image

    assert src.file is not None
    with Image.open(src.file) as im:
        return np.asarray(im.convert("RGBA"), dtype=np.uint8).copy()


def _pack(block: bytearray, u: dict[str, Any], value: npt.NDArray[np.float64]) -> None:
    shape = _shape(u["type"])
    assert shape is not None
    rows, cols = shape
    offset = int(u["offset"])
    count = 1
    for n in u["array"]:
        count *= n
    kind = u["type"][:4]
    dtype = (
        np.int32
        if kind in ("int", "bool")
        else np.uint32
        if kind in ("uint", "dwor")
        else np.float32
    )
    values = value.reshape(count, rows, cols)
    is_matrix = _NUMERIC.match(u["type"]) and _NUMERIC.match(u["type"]).group(3)  # type: ignore[union-attr]
    element = (u["size"] + 15) // 16 * 16 if count > 1 else 0
    for k in range(count):
        base = offset + k * element
        m = values[k]
        if is_matrix:
            # column_major: the columns of M, 16 bytes apart; row_major: the rows.
            vectors = m.T if u["matrix_layout"] == "column_major" else m
            for i, vec in enumerate(vectors):
                raw = np.asarray(vec, dtype=dtype).tobytes()
                block[base + 16 * i : base + 16 * i + len(raw)] = raw
        else:
            raw = np.asarray(m.reshape(-1), dtype=dtype).tobytes()
            block[base : base + len(raw)] = raw


def build_draw(scene: Scene, gen: Generated) -> tuple[DrawCall, list[str]]:
    """The DrawCall of a scene (first pass of its technique) and any warnings."""
    effects = gen.manifest.get("effects", {})
    errors: list[Diagnostic] = []
    warnings: list[str] = []

    def fail(field: str, message: str) -> LanternError:
        from toolchain.scenes.loader import _Reader

        r = _Reader(scene.path, scene.path.read_text(encoding="utf-8"))
        section, _, key = field.rpartition(".")
        return LanternError(
            [
                Diagnostic(
                    Coord(scene.display, r.line_of(section or None, key), 1),
                    f"{field}: {message}",
                    "FX6004",
                )
            ]
        )  # noqa: E501

    entry = next((e for e in effects.values() if e.get("source") == scene.effect), None)
    if entry is None:
        known = ", ".join(sorted(e.get("source", "?") for e in effects.values()))
        raise fail("effect", f"unknown effect {scene.effect!r} (built effects: {known or 'none'})")
    tech = next((t for t in entry["techniques"] if t["name"] == scene.technique), None)
    if tech is None:
        known = ", ".join(t["name"] for t in entry["techniques"])
        raise fail(
            "technique", f"{scene.effect} has no technique {scene.technique!r} (it has {known})"
        )
    from toolchain.engines.ref.models import known_models

    if scene.reference not in known_models():
        raise fail(
            "reference",
            f"unknown reference model {scene.reference!r} (known: {', '.join(known_models())})",
        )
    p = tech["passes"][0]
    if len(tech["passes"]) > 1:
        warnings.append(
            f"technique {tech['name']} has {len(tech['passes'])} passes; only the first is drawn"
        )
    mats = camera_matrices(scene)
    block = bytearray(entry["uniform_block"]["size"])
    values: dict[str, Any] = {}
    by_name = {u["name"]: u for u in entry["uniforms"]}
    for key in scene.uniforms:
        if key not in by_name:
            errors.extend(
                fail(
                    f"uniforms.{key}",
                    f"{scene.effect} has no parameter {key} (it has {', '.join(by_name)})",
                ).diagnostics
            )
    for u in entry["uniforms"]:
        shape = _shape(u["type"])
        if shape is None:
            errors.extend(
                fail(
                    f"uniforms.{u['name']}", f"parameter type {u['type']} cannot be set"
                ).diagnostics
            )
            continue
        count = 1
        for n in u["array"]:
            count *= n
        want = shape[0] * shape[1] * count
        if u["name"] in scene.uniforms:
            raw = np.asarray(scene.uniforms[u["name"]], dtype=np.float64).reshape(-1)
        elif (u.get("semantic") or "").upper() in SEMANTIC_BINDINGS:
            raw = np.asarray(mats[u["semantic"].upper()], dtype=np.float64).reshape(-1)
        elif u.get("default") is not None:
            raw = np.asarray(u["default"], dtype=np.float64).reshape(-1)
            if raw.size == 1 and want > 1:
                raw = np.repeat(raw, want)
        else:
            errors.extend(
                fail(f"uniforms.{u['name']}", "has no value: set it in [uniforms]").diagnostics
            )
            continue
        if raw.size != want:
            errors.extend(
                fail(
                    f"uniforms.{u['name']}",
                    f"{u['type']}{''.join(f'[{n}]' for n in u['array'])} "
                    f"needs {want} number(s), got {raw.size}",
                ).diagnostics
            )
            continue
        if u["offset"] is None:
            continue
        _pack(block, u, raw)
        value = raw.reshape((count, *shape)) if count > 1 else raw.reshape(shape)
        values[u["name"]] = value[0] if shape[0] == 1 and count == 1 else value
    textures: list[Texture] = []
    for s in entry["samplers"]:
        tex_name = s["texture"]
        src = scene.textures.get(tex_name) if tex_name else None
        if src is None:
            errors.extend(
                fail(
                    "textures",
                    f"sampler {s['name']} reads texture {tex_name}, which the scene does not set",
                ).diagnostics
            )  # noqa: E501
            continue
        st = s["states"]
        textures.append(
            Texture(
                sampler=s["name"],
                binding=s["binding"],
                rgba=texture_image(src),
                min_filter=st["min_filter"],
                mag_filter=st["mag_filter"],
                mip_filter=st["mip_filter"],
                address_u=st["address_u"],
                address_v=st["address_v"],
                border_color=tuple(float(x) for x in st["border_color"]),  # type: ignore[arg-type]
            )
        )
    for key in scene.textures:
        if key not in {s["texture"] for s in entry["samplers"]}:
            errors.extend(
                fail(f"textures.{key}", f"{scene.effect} samples no texture {key}").diagnostics
            )
    if errors:
        raise LanternError(errors)
    mesh = geometry.GEOMETRY[scene.geometry["kind"]](**_geometry_args(scene))
    attributes = []
    for vi in p["vertex_inputs"]:
        stream = mesh.streams.get(vi["semantic"])
        if stream is None:
            raise fail(
                "geometry.kind",
                f"{scene.geometry['kind']} has no {vi['semantic']} stream for {tech['name']}",
            )
        attributes.append(
            VertexAttribute(vi["semantic"], vi["location"], vi["name"], stream.shape[1])
        )
    spirv = {st: gen.read(p["stages"][st]["files"]["spv"]["path"]) for st in ("vert", "frag")}
    glsl = {
        d: {st: gen.read(p["stages"][st]["files"][d]["path"]).decode() for st in ("vert", "frag")}
        for d in ("330", "120")
    }
    draw = DrawCall(
        width=scene.width,
        height=scene.height,
        spirv=spirv,
        glsl=glsl,
        attributes=attributes,
        vertices={a.semantic: mesh.streams[a.semantic] for a in attributes},
        indices=mesh.indices,
        uniform_block=bytes(block),
        textures=textures,
        clear_color=scene.clear_color,
        reference=scene.reference,
        uniforms=values,
    )
    return draw, warnings


def _geometry_args(scene: Scene) -> dict[str, Any]:
    g = scene.geometry
    if g["kind"] == "cube":
        return {
            "size": g["size"],
            "uv_scale": tuple(g["uv_scale"]),
            "uv_offset": tuple(g["uv_offset"]),
        }
    return {}


def verify_hashes(gen: Generated) -> list[str]:
    """Files whose content differs from the manifest's sha256 (rendered as they are, with a warning)."""
    import hashlib

    odd = []
    for entry in gen.manifest.get("effects", {}).values():
        for t in entry["techniques"]:
            for p in t["passes"]:
                for stage in p["stages"].values():
                    for f in stage["files"].values():
                        try:
                            data = gen.read(f["path"])
                        except OSError:
                            odd.append(f"{f['path']} (missing)")
                            continue
                        if hashlib.sha256(data).hexdigest() != f["sha256"]:
                            odd.append(f["path"])
    return odd
