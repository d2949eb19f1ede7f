"""Bind a scene to the manifest: the DrawCall, uniforms packed from reflection.

Uniforms are written at the offsets the manifest read from the SPIR-V (never
hand-written offsets); matrices follow the manifest's ``matrix_layout``
(see ``toolchain.compile.conventions``); sampler filter and address modes
come from the manifest's sampler states.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from toolchain.build.model import STAGES, Manifest, StructField, Uniform, read_manifest
from toolchain.compile.spirv import reflect
from toolchain.diagnostics import Diagnostic, LanternError
from toolchain.engines import mips
from toolchain.engines.base import DrawCall, RenderPass, Texture, VertexAttribute
from toolchain.engines.states import draw_state_of
from toolchain.frontend.types import parse_type
from toolchain.scenes import geometry, xna
from toolchain.scenes.loader import BLOOM_EFFECT, Scene, TextureSource
from toolchain.scenes.mesh import Mesh
from toolchain.scenes.obj import ObjError, tangent_frame
from toolchain.validate.references import (
    AUTO,
    NONE,
    EffectSource,
    ReferenceProblem,
    is_user_model,
    user_model,
)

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
    manifest: Manifest

    def read(self, rel: str) -> bytes:
        return (self.folder / rel).read_bytes()


def load_generated(folder: Path) -> Generated:
    return Generated(folder, read_manifest(folder))


def _shape(type_name: str) -> tuple[int, int] | None:
    """(rows, columns) of a numeric HLSL type; vectors are (1, n)."""
    t = parse_type(type_name)
    if not t.is_numeric:
        return None
    return (t.rows, t.cols) if t.is_matrix else (1, max(1, t.cols))


def camera_matrices(
    scene: Scene, transform: dict[str, Any] | None
) -> dict[str, npt.NDArray[np.float64]]:
    world = np.identity(4)
    if transform is not None:
        world = xna.scale(transform["scale"])
        for axis, deg in zip("xyz", transform["rotate"], strict=True):
            world = world @ xna.rotation(axis, deg)
        world = world @ xna.translation(transform["translate"])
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


def _noise(size: int, seed: int) -> npt.NDArray[np.uint8]:
    """Independent random RGB bytes per texel, opaque: every texel differs from its
    neighbours, so any filtering or half-texel slip shows (the texel-copy scenes)."""
    rng = np.random.Generator(np.random.PCG64(seed))
    image = np.full((size, size, 4), 255, dtype=np.uint8)
    image[..., :3] = rng.integers(0, 256, size=(size, size, 3), dtype=np.uint8)
    return image


# Generated textures (``[textures] x = { generator = ..., size, seed }``).
GENERATORS: dict[str, Callable[[int, int], npt.NDArray[np.uint8]]] = {
    "paper": _paper,
    "noise": _noise,
}


# The engines' texture kind for each HLSL sampler type (a plain ``sampler`` is 2D).
TEXTURE_KIND = {
    "sampler": "2d", "sampler2D": "2d", "samplerCUBE": "cube", "sampler3D": "3d", "sampler1D": "1d",
}  # fmt: skip
VOLUME_SLICES = 8  # a generated 3-D texture: this many paper slices


def texture_image(src: TextureSource, kind: str = "2d") -> npt.NDArray[np.uint8]:
    """The texture's RGBA8 texels in the layout ``engines.base.Texture`` gives
    ``kind``; ValueError naming the problem for a file that is not a readable
    image or has the wrong shape.  Generated (``GENERATORS``): a 2-D image; six
    (seeds seed..seed+5) for a cube; ``VOLUME_SLICES`` for a volume; the first row
    for a 1-D texture.  From a file: the image; a cube is a vertical strip of the
    six faces (+X, -X, +Y, -Y, +Z, -Z, each W x W); a 1-D texture its first row."""
    if src.generator is not None:
        make = GENERATORS[src.generator]
        if kind == "cube":
            return np.stack([make(src.size, src.seed + k) for k in range(6)])
        if kind == "3d":
            return np.stack([make(src.size, src.seed + k) for k in range(VOLUME_SLICES)])
        image = make(src.size, src.seed)
    else:
        from PIL import Image, UnidentifiedImageError

        assert src.file is not None
        try:
            with Image.open(src.file) as im:
                image = np.asarray(im.convert("RGBA"), dtype=np.uint8).copy()
        except (UnidentifiedImageError, OSError, SyntaxError) as exc:  # PIL raises all three
            raise ValueError(f"cannot read image {src.file.name}: {exc}") from None
        if kind == "cube":
            h, w = image.shape[:2]
            if h != 6 * w:
                raise ValueError(
                    f"{src.file.name}: a cube texture is a {w}x{6 * w} strip of six faces, "
                    f"not {w}x{h}"
                )
            return np.ascontiguousarray(image.reshape(6, w, w, 4))
        if kind == "3d":
            raise ValueError(f"{src.file.name}: a 3-D texture cannot come from an image file")
    if kind == "1d":
        return np.ascontiguousarray(image[:1])
    return image


def _pack(
    block: bytearray,
    type_name: str,
    offset: int,
    count: int,
    size: int,
    matrix_layout: str | None,
    value: npt.NDArray[np.float64],
) -> None:
    """``value`` (``count`` elements of ``type_name``, ``size`` bytes in all) into the
    block at ``offset``."""
    shape = _shape(type_name)
    assert shape is not None
    rows, cols = shape
    # Every parameter is float32 in the block, int and bool too (D3D9's float
    # registers; see compile.conventions "numeric_parameters").
    dtype = np.float32
    values = value.reshape(count, rows, cols)
    is_matrix = parse_type(type_name).is_matrix
    element = size // count if count > 1 else 0  # std140 array stride
    for k in range(count):
        base = offset + k * element
        m = values[k]
        if is_matrix:
            # column_major: the columns of M, 16 bytes apart; row_major: the rows.
            vectors = m.T if matrix_layout == "column_major" else m
            for i, vec in enumerate(vectors):
                raw = np.asarray(vec, dtype=dtype).tobytes()
                block[base + 16 * i : base + 16 * i + len(raw)] = raw
        else:
            raw = np.asarray(m.reshape(-1), dtype=dtype).tobytes()
            block[base : base + len(raw)] = raw


@dataclass
class _Binding:
    """What one draw needs from the scene: where errors point, and its values."""

    prefix: str  # field-path prefix in the scene file: "", "objects[1].", "bloom."
    effect: str
    technique: str
    reference: str
    mesh: Mesh
    matrices: dict[str, npt.NDArray[np.float64]]
    uniforms: dict[str, Any]
    # texture parameter, sampler name or register ("s0") -> source, or a render-target name
    textures: dict[str, TextureSource | str]
    pass_: str | None = None
    kind: str = ""  # the geometry kind ("mesh": an OBJ file, whose tangents are computed)
    size: tuple[int, int] | None = None  # the target's, when not the scene's (render textures)


class _Binder:
    def __init__(
        self,
        scene: Scene,
        gen: Generated,
        effects: EffectSource | None,
        override: str | None = None,
    ) -> None:
        self.scene = scene
        self.gen = gen
        self._effects = effects
        self.override = override  # validate --reference auto|model
        self.errors: list[Diagnostic] = []
        self.warnings: list[str] = []

    def fail(self, field: str, message: str) -> None:
        self.errors.append(Diagnostic(self.scene.coord_of(field), f"{field}: {message}", "FX6004"))

    def draws(self, b: _Binding) -> list[DrawCall]:
        """The object's DrawCalls: the pass it names, else every pass of its
        technique in order, each with its own states (XNA's ``foreach (pass in
        technique.Passes) { pass.Apply(); Draw(); }``) into the same render pass."""
        entry = self.gen.manifest.by_source(b.effect)
        tech = entry.technique(b.technique) if entry is not None else None
        if b.pass_ is not None or tech is None or len(tech.passes) < 2:
            d = self.draw(b)  # reports an unknown effect, technique or pass
            return [] if d is None else [d]
        out = []
        n_errors = len(self.errors)
        for p in tech.passes:
            d = self.draw(replace(b, pass_=p.name))
            if d is not None:
                out.append(d)
        # a problem the passes share (a uniform without a value) is reported once
        mine = self.errors[n_errors:]
        self.errors[n_errors:] = [e for i, e in enumerate(mine) if e not in mine[:i]]
        return out

    def draw(self, b: _Binding) -> DrawCall | None:
        effects = self.gen.manifest.effects
        entry = self.gen.manifest.by_source(b.effect)
        if entry is None:
            known = ", ".join(sorted(e.source for e in effects.values()))
            self.fail(
                f"{b.prefix}effect",
                f"unknown effect {b.effect!r} (built effects: {known or 'none'})",
            )
            return None
        tech = entry.technique(b.technique)
        if tech is None:
            known = ", ".join(t.name for t in entry.techniques)
            self.fail(
                f"{b.prefix}technique",
                f"{b.effect} has no technique {b.technique!r} (it has {known})",
            )
            return None
        p = tech.passes[0]
        if b.pass_ is not None:
            found = tech.pass_named(b.pass_)
            if found is None:
                known = ", ".join(q.name for q in tech.passes)
                self.fail(
                    f"{b.prefix}pass", f"technique {tech.name} has no pass {b.pass_!r} ({known})"
                )
                return None
            p = found
        spec = b.reference
        if self.override == AUTO:
            spec = AUTO
        elif self.override == "model" and spec in (AUTO, NONE):
            self.fail(
                f"{b.prefix}reference",
                f"--reference model: this object names no model (reference = {spec!r})",
            )
            return None
        try:
            model = self.model(spec, entry.source, tech.name, p.name)
        except ReferenceProblem as exc:
            self.fail(f"{b.prefix}reference", str(exc))
            return None
        n_errors = len(self.errors)
        width, height = b.size or (self.scene.width, self.scene.height)
        d3d9 = entry.pixel_offset == "d3d9"
        block = bytearray(entry.uniform_block.size)
        values: dict[str, Any] = {}
        by_name = {u.name: u for u in entry.uniforms}
        for key in b.uniforms:
            if key not in by_name:
                self.fail(
                    f"{b.prefix}uniforms.{key}",
                    f"{b.effect} has no parameter {key} (it has {', '.join(by_name)})",
                )
        for u in entry.uniforms:
            field = f"{b.prefix}uniforms.{u.name}"
            if u.fields is not None:  # a struct-typed parameter
                self.struct_uniform(b, u, u.fields, field, block, values)
                continue
            shape = _shape(u.type)
            if shape is None:
                self.fail(field, f"parameter type {u.type} cannot be set")
                continue
            count = u.count
            want = shape[0] * shape[1] * count
            semantic = (u.semantic or "").upper()
            if u.name in b.uniforms:
                raw = np.asarray(b.uniforms[u.name], dtype=np.float64).reshape(-1)
            elif u.builtin == "sprite":
                # the sprite vertex shader's MatrixTransform, as SpriteBatch sets it
                raw = xna.sprite_batch_matrix(width, height, d3d9).reshape(-1)
            elif u.builtin == "pixel_offset":
                # what the game sets per viewport (compile.conventions: pixel_centres)
                raw = np.array([1.0 / width, -1.0 / height, 0.0, 0.0])
            elif semantic in SEMANTIC_BINDINGS:
                raw = np.asarray(b.matrices[semantic], dtype=np.float64).reshape(-1)
            elif u.default is not None:
                raw = np.asarray(u.default, dtype=np.float64).reshape(-1)
                if raw.size == 1 and want > 1:
                    raw = np.repeat(raw, want)
            elif u.offset is None:
                continue  # glslang removed it: no code reads it, no value is needed
            else:
                self.fail(field, "has no value: set it in [uniforms]")
                continue
            if raw.size != want:
                dims = "".join(f"[{n}]" for n in u.array)
                self.fail(field, f"{u.type}{dims} needs {want} number(s), got {raw.size}")
                continue
            if u.offset is None:
                continue
            _pack(block, u.type, u.offset, count, u.size, u.matrix_layout, raw)
            value = raw.reshape((count, *shape)) if count > 1 else raw.reshape(shape)
            values[u.name] = value[0] if shape[0] == 1 and count == 1 else value
        textures: list[Texture] = []
        read = self.gen.read
        spirv = {st: read(p.stages[st].files["spv"].path) for st in STAGES}
        # glslang drops samplers a pass does not use; bind exactly those it kept.
        used = set(reflect(spirv["vert"]).bindings) | set(reflect(spirv["frag"]).bindings)
        samplers = [s for s in entry.samplers if s.glsl in used]
        # A texture may be keyed by the texture parameter, the sampler or its register:
        # SpriteBatch effects often declare only `sampler TextureSampler : register(s0);`.
        keys = {k for s in entry.samplers for k in s.texture_keys()}
        for key in b.textures:
            if key not in keys:
                self.fail(
                    f"{b.prefix}textures.{key}",
                    f"{b.effect} samples no texture {key} (no texture, sampler or register of "
                    "that name)",
                )
        for s in samplers:
            kind = TEXTURE_KIND.get(s.type, "2d")
            named = [k for k in s.texture_keys() if k in b.textures]
            key = named[0] if named else ""
            src = b.textures.get(key) if key else None
            if src is None:
                what = f"reads texture {s.texture}" if s.texture else "has no texture"
                self.fail(
                    f"{b.prefix}textures",
                    f"sampler {s.name} {what}, which the scene does not set (key it by "
                    f"{s.texture or s.name})",
                )
                continue
            st = s.states
            common: dict[str, Any] = dict(
                sampler=s.glsl,
                binding=s.binding,
                min_filter=st.min_filter,
                mag_filter=st.mag_filter,
                address_u=st.address_u,
                address_v=st.address_v,
                address_w=st.address_w,
                border_color=tuple(float(x) for x in st.border_color),
                kind=kind,
                # mip_filter, max_mip_level, mip_lod_bias, max_anisotropy (engines/mips.py)
                **mips.sampler_fields(st.to_json()),
            )
            if isinstance(src, str):
                if kind != "2d":
                    self.fail(
                        f"{b.prefix}textures.{key}",
                        f"sampler {s.name} is a {s.type}; render targets are 2D",
                    )
                    continue
                textures.append(Texture(rgba=_PLACEHOLDER, render_target=src, **common))
                continue
            try:
                rgba = texture_image(src, kind)
            except ValueError as exc:
                self.fail(f"{b.prefix}textures.{key}", str(exc))
                continue
            textures.append(Texture(rgba=rgba, **common))
        attributes = []
        for vi in p.vertex_inputs:
            stream = b.mesh.streams.get(vi.semantic)
            tangents = ("TANGENT0", "BINORMAL0")
            if (
                stream is None
                and b.kind == "mesh"
                and vi.semantic in tangents
                and "TEXCOORD0" in b.mesh.streams
            ):
                # an OBJ has no tangents: the frame from its positions, uvs and normals
                b.mesh.streams.update(zip(tangents, tangent_frame(b.mesh), strict=True))
                stream = b.mesh.streams[vi.semantic]
            if stream is None and self.scene.auto:
                # an automatic scene feeds every input the vertex shader reads; the
                # rows of a matrix input (an instance transform) are the identity's
                rows = model.matrix_rows() if hasattr(model, "matrix_rows") else {}
                made = (
                    geometry.identity_row(b.mesh, rows[vi.semantic])
                    if vi.semantic in rows
                    else geometry.synthesize(b.mesh, vi.semantic, 4)
                )
                if made is not None:
                    b.mesh.streams[vi.semantic] = stream = made
            if stream is None:
                self.fail(
                    f"{b.prefix}geometry.kind",
                    f"the mesh has no {vi.semantic} stream for {tech.name}",
                )
                continue
            attributes.append(VertexAttribute(vi.semantic, vi.location, vi.name, stream.shape[1]))
        if len(self.errors) > n_errors:
            return None
        # Every GLSL dialect the build made for the pass; one the compiler skipped
        # (``skipped_dialects``: ES 100) is {"skipped": why}, which the executor
        # reports for that case instead of rendering it.
        frag = p.stages["frag"].glsl()
        glsl = {
            d: {st: read(p.stages[st].files[d].path).decode() for st in STAGES}
            for d in p.stages["vert"].glsl()
            if d in frag
        }
        glsl.update({d: {"skipped": why} for d, why in p.skipped_dialects.items()})
        scene = self.scene
        return DrawCall(
            width=width,
            height=height,
            spirv=spirv,
            glsl=glsl,
            attributes=attributes,
            vertices={a.semantic: b.mesh.streams[a.semantic] for a in attributes},
            indices=b.mesh.indices,
            uniform_block=bytes(block),
            textures=textures,
            clear_color=scene.clear_color,
            reference=spec,
            uniforms=values,
            model=model,
            pixel_offset=entry.pixel_offset,
            **draw_state_of(p.render_states),
        )

    def struct_uniform(
        self,
        b: _Binding,
        u: Uniform,
        fields: tuple[StructField, ...],
        field: str,
        block: bytearray,
        values: dict[str, Any],
    ) -> None:
        """A struct-typed parameter from a table of its fields (a list of tables for an
        array), each field packed at the manifest's offset."""
        given = b.uniforms.get(u.name)
        count = u.count
        if given is None:
            if u.offset is not None:
                names = ", ".join(f.name for f in fields)
                self.fail(field, f"has no value: set it in [uniforms] as a table of {names}")
            return
        items = given if isinstance(given, list) else [given]
        if len(items) != count or not all(isinstance(i, dict) for i in items):
            self.fail(field, f"{u.type}{''.join(f'[{n}]' for n in u.array)} needs "
                      f"{count} table(s) of its fields")  # fmt: skip
            return
        stride = u.size // count
        known = [f.name for f in fields]
        elements = []
        for k, item in enumerate(items):
            for name in sorted(set(item) - set(known)):
                self.fail(f"{field}.{name}", f"{u.type} has no field {name} ({', '.join(known)})")
            element: dict[str, Any] = {}
            for f in fields:
                shape = _shape(f.type)
                if shape is None or f.array or shape[0] > 1:
                    self.fail(field, f"field {f.name} ({f.type}) cannot be set from a scene")
                    continue
                if f.name not in item:
                    self.fail(field, f"{u.type} needs {f.name}")
                    continue
                raw = np.asarray(item[f.name], dtype=np.float64).reshape(-1)
                if raw.size != shape[1]:
                    self.fail(f"{field}.{f.name}", f"{f.type} needs {shape[1]} number(s)")
                    continue
                if u.offset is not None:
                    where = u.offset + k * stride + f.offset
                    _pack(block, f.type, where, 1, 4 * shape[1], None, raw)
                element[f.name] = raw if shape[1] > 1 else raw.reshape(())
            elements.append(element)
        values[u.name] = elements if u.array else elements[0]

    def model(self, spec: str, source: str, technique: str, pass_name: str) -> Any:
        """The ReferenceModel object for ``reference = spec`` (None: a registered
        model, looked up by name by the engine, or ``"none"``)."""
        from toolchain.engines.ref.models import known_models

        if spec == AUTO:
            from toolchain.engines.ref.hlsl.auto import AutoModel

            if self._effects is None:
                self._effects = EffectSource.near(self.scene.path)
            return AutoModel(self._effects.load(source), technique, pass_name)
        if spec == NONE:
            return None
        if is_user_model(spec):
            return user_model(spec, self.scene.path)
        if spec not in known_models():
            raise ReferenceProblem(
                f'unknown reference {spec!r}: "auto", "none", "file.py:Class" or a '
                f"built-in model ({', '.join(known_models())})"
            )
        return None


_PLACEHOLDER = np.zeros((1, 1, 4), dtype=np.uint8)
BLOOM_TECHNIQUES = ("BrightPass", "Blur", "Combine")  # what a scene's [bloom] chain draws
BLOOM_TAPS = 15


def gaussian_taps(
    sigma: float, texel: tuple[float, float], taps: int = BLOOM_TAPS
) -> tuple[list[float], list[float]]:
    """Offsets (uv, flattened float2s) and normalised weights of a 1-D Gaussian on texel centres."""
    ks = np.arange(taps) - taps // 2
    w = np.exp(-(ks.astype(np.float64) ** 2) / (2.0 * sigma * sigma))
    w /= w.sum()
    offsets = [float(v) for k in ks for v in (k * texel[0], k * texel[1])]
    return offsets, [float(x) for x in w]


def build_job(
    scene: Scene,
    gen: Generated,
    effects: EffectSource | None = None,
    reference: str | None = None,
) -> tuple[list[RenderPass], list[str]]:
    """The passes a scene renders: its objects into the frame, or, with [bloom],
    into a "scene" render texture followed by bloom.fx's extract, two blur
    passes and the combine into the frame.  Raises LanternError naming the
    scene file, line and field for anything that does not bind."""
    binder = _Binder(scene, gen, effects, reference)
    draws: list[DrawCall] = []
    for obj in scene.objects:
        mats = camera_matrices(scene, obj.transform)
        try:
            mesh = geometry.GEOMETRY[obj.geometry["kind"]](**_geometry_args(obj.geometry, scene))
        except ObjError as exc:  # a missing or malformed OBJ: its file and line
            binder.errors.append(exc.diagnostic())
            continue
        except ValueError as exc:
            binder.fail(f"{obj.where}geometry", str(exc))
            continue
        draws += binder.draws(
            _Binding(
                obj.where,
                obj.effect,
                obj.technique,
                obj.reference,
                mesh,
                mats,
                obj.uniforms,
                dict(obj.textures),
                obj.pass_,
                obj.geometry["kind"],
            )
        )
    if binder.errors:
        raise LanternError(binder.errors)
    w, h = scene.width, scene.height
    if scene.bloom is None:
        return [RenderPass("frame", w, h, scene.clear_color, draws)], binder.warnings
    bl = scene.bloom
    bw, bh = max(1, w // bl["downsample"]), max(1, h // bl["downsample"])
    quad = geometry.quad()
    mats = camera_matrices(scene, None)

    shared = {
        "bloomThreshold": bl["threshold"],
        "bloomIntensity": bl["bloom_intensity"],
        "baseIntensity": bl["base_intensity"],
        "bloomSaturation": bl["bloom_saturation"],
        "baseSaturation": bl["base_saturation"],
        "sampleOffsets": [0.0] * (2 * BLOOM_TAPS),
        "sampleWeights": [0.0] * BLOOM_TAPS,
    }

    def post(
        target: str,
        size: tuple[int, int],
        technique: str,
        reference: str,
        textures: dict[str, str],
        taps: tuple[float, float] | None = None,
    ) -> RenderPass:
        """One full-screen bloom.fx pass; ``taps`` is the blur's texel step (x, y)."""
        uniforms = dict(shared)
        if taps is not None:
            uniforms["sampleOffsets"], uniforms["sampleWeights"] = gaussian_taps(bl["sigma"], taps)
        d = binder.draw(
            _Binding(
                "bloom.",
                BLOOM_EFFECT,
                technique,
                reference,
                quad,
                mats,
                uniforms,
                dict(textures),
                size=size,
            )
        )
        if d is None:
            raise LanternError(binder.errors)
        return RenderPass(target, size[0], size[1], (0.0, 0.0, 0.0, 1.0), [d])

    small = (bw, bh)
    passes = [
        RenderPass("scene", w, h, scene.clear_color, draws),
        post("bright", small, "BrightPass", "bloom_extract", {"sceneTexture": "scene"}),
        post("blur_h", small, "Blur", "bloom_blur", {"sourceTexture": "bright"}, (1.0 / bw, 0.0)),
        post("blur_v", small, "Blur", "bloom_blur", {"sourceTexture": "blur_h"}, (0.0, 1.0 / bh)),
        post(
            "frame",
            (w, h),
            "Combine",
            "bloom_combine",
            {"sceneTexture": "scene", "bloomTexture": "blur_v"},
        ),
    ]
    passes[-1].clear_color = scene.clear_color
    return passes, binder.warnings


def build_draw(scene: Scene, gen: Generated) -> tuple[DrawCall, list[str]]:
    """The single DrawCall of a one-object scene without bloom."""
    passes, warnings = build_job(scene, gen)
    if len(passes) != 1 or len(passes[0].draws) != 1:
        raise ValueError(f"scene {scene.name} is not a single draw")
    return passes[0].draws[0], warnings


def _geometry_args(g: dict[str, Any], scene: Scene) -> dict[str, Any]:
    if g["kind"] == "fullscreen":
        return {"width": scene.width, "height": scene.height}
    if g["kind"] == "sprite":
        return {
            "width": scene.width,
            "height": scene.height,
            "rect": tuple(g["rect"]),
            "color": tuple(g["color"]),
            "uv_rect": tuple(g["uv_rect"]),
        }
    if g["kind"] == "cube":
        return {
            "size": g["size"],
            "uv_scale": tuple(g["uv_scale"]),
            "uv_offset": tuple(g["uv_offset"]),
        }
    if g["kind"] == "spheroid":
        return {"radii": tuple(g["radii"]), "segments": g["segments"], "rings": g["rings"]}
    if g["kind"] == "mesh":
        return {"file": g["file"]}  # resolved by the loader from the scene's folder
    return {}


def verify_hashes(gen: Generated) -> list[str]:
    """Files whose content differs from the manifest's sha256 (rendered as they are, with a warning)."""
    import hashlib

    odd = []
    for entry in gen.manifest.effects.values():
        for _, f in entry.files():
            try:
                data = gen.read(f.path)
            except OSError:
                odd.append(f"{f.path} (missing)")
                continue
            if hashlib.sha256(data).hexdigest() != f.sha256:
                odd.append(f.path)
    return odd
