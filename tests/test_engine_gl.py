"""The gl engine against the real Mesa (OSMesa or EGL, llvmpipe); no mocks.

Scenes use identity matrices, so vertex positions are clip coordinates with
D3D's depth: z in [0, 1], smaller is nearer.  Expected pixels are computed in
numpy with GL's UNORM rule (round(clamp(x) * 255)); pixel centres are placed
so that no sample lands on a texel boundary, which makes point sampling exact.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest

from toolchain.engines import osmesa
from toolchain.engines.base import (
    DrawCall,
    EngineUnavailable,
    RenderPass,
    Texture,
    VertexAttribute,
)
from toolchain.engines.gl import GLEngine, parse_llvm_version, parse_mesa_version

FIXTURE = Path(__file__).parent / "data" / "engine_fixture"
DIALECTS = ("330", "120")
GLSL = {d: {s: (FIXTURE / f"{s}.{d}.glsl").read_text() for s in ("vert", "frag")} for d in DIALECTS}
SPIRV = {s: (FIXTURE / f"{s}.spv").read_bytes() for s in ("vert", "frag")}
ATTRIBUTES = [
    VertexAttribute("POSITION0", 0, "a_POSITION0", 3),
    VertexAttribute("TEXCOORD0", 8, "a_TEXCOORD0", 2),
]
GLOBALS_SIZE = 160

RED = (255, 0, 0, 255)
GREEN = (0, 255, 0, 255)
BLUE = (0, 0, 255, 255)
WHITE = (255, 255, 255, 255)

Quad = tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]


@pytest.fixture(scope="module")
def engine() -> Iterator[GLEngine]:
    eng = GLEngine("auto")
    try:
        eng.open()
    except EngineUnavailable as exc:
        pytest.skip(f"gl engine unavailable: {exc}")
    yield eng
    eng.close()


# -- scene helpers -----------------------------------------------------------


def globals_blob(
    world: npt.ArrayLike | None = None,
    view_projection: npt.ArrayLike | None = None,
    tint: Sequence[float] = (1.0, 1.0, 1.0, 1.0),
    gain: float = 1.0,
) -> bytes:
    """std140 Globals; each HLSL matrix W is stored as W.T (its columns contiguous)."""
    w = np.eye(4) if world is None else np.asarray(world, dtype=np.float64)
    vp = np.eye(4) if view_projection is None else np.asarray(view_projection, dtype=np.float64)
    blob = (
        w.T.astype(np.float32).tobytes()
        + vp.T.astype(np.float32).tobytes()
        + np.asarray(tint, dtype=np.float32).tobytes()
        + np.float32(gain).tobytes()
    )
    return blob.ljust(GLOBALS_SIZE, b"\0")


def quad(
    x0: float,
    y0: float,
    x1: float,
    y1: float,
    z: float,
    uv_top_left: tuple[float, float] = (0.0, 0.0),
    uv_bottom_right: tuple[float, float] = (1.0, 1.0),
) -> Quad:
    """An axis-aligned quad in clip space; the top edge (y1) gets v of uv_top_left."""
    (u0, v0), (u1, v1) = uv_top_left, uv_bottom_right
    positions = np.array([[x0, y1, z], [x1, y1, z], [x1, y0, z], [x0, y0, z]], np.float32)
    uvs = np.array([[u0, v0], [u1, v0], [u1, v1], [u0, v1]], np.float32)
    return positions, uvs


def texture(
    rgba: npt.ArrayLike,
    filter: str = "point",
    address: str = "clamp",
    border: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0),
) -> Texture:
    return Texture(
        sampler="smp0",
        binding=1,
        rgba=np.asarray(rgba, dtype=np.uint8),
        min_filter=filter,
        mag_filter=filter,
        address_u=address,
        address_v=address,
        border_color=border,
    )


def scene(
    quads: Sequence[Quad],
    tex: Texture,
    width: int,
    height: int,
    dialect: str,
    blob: bytes | None = None,
    triangles: npt.ArrayLike | None = None,
    positions: npt.ArrayLike | None = None,
    uvs: npt.ArrayLike | None = None,
) -> DrawCall:
    """One DrawCall; all quads share one vertex and one index buffer."""
    if quads:
        positions = np.concatenate([q[0] for q in quads])
        uvs = np.concatenate([q[1] for q in quads])
        triangles = np.concatenate(
            [np.array([[0, 1, 2], [0, 2, 3]]) + 4 * i for i in range(len(quads))]
        )
    assert positions is not None and uvs is not None and triangles is not None
    return DrawCall(
        width=width,
        height=height,
        spirv=SPIRV,
        glsl=GLSL,
        attributes=ATTRIBUTES,
        vertices={
            "POSITION0": np.asarray(positions, np.float32),
            "TEXCOORD0": np.asarray(uvs, np.float32),
        },
        indices=np.asarray(triangles, np.uint32),
        uniform_block=globals_blob() if blob is None else blob,
        textures=[tex],
        clear_color=(0.0, 0.0, 0.0, 0.0),
        dialect=dialect,
    )


def unorm(x: npt.ArrayLike) -> npt.NDArray[np.int64]:
    return np.round(np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0) * 255).astype(np.int64)


def assert_close(actual: npt.NDArray[np.uint8], expected: npt.ArrayLike, tol: int = 1) -> None:
    diff = np.abs(actual.astype(np.int64) - np.asarray(expected, dtype=np.int64))
    assert actual.shape == np.shape(expected)
    assert diff.max() <= tol, (
        f"max diff {diff.max()} at {np.unravel_index(diff.argmax(), diff.shape)}"
    )


def pixel_centres(n: int, lo: float, hi: float) -> npt.NDArray[np.float64]:
    """Interpolated value at the n pixel centres of an edge running lo..hi."""
    return lo + (hi - lo) * (np.arange(n) + 0.5) / n


# -- (1) exact values, both dialects -----------------------------------------

TEX_2x2 = np.array(
    [[[200, 40, 10, 255], [30, 220, 90, 128]], [[0, 0, 255, 255], [250, 250, 5, 64]]]
)


@pytest.mark.parametrize("dialect", DIALECTS)
def test_fullscreen_quad_exact(engine: GLEngine, dialect: str) -> None:
    tint, gain = (1.0, 0.5, 0.75, 1.0), 0.8
    width, height = 8, 6  # not square: a swapped width/height shows
    draw = scene(
        [quad(-1, -1, 1, 1, 0.5)],
        texture(TEX_2x2),
        width,
        height,
        dialect,
        globals_blob(tint=tint, gain=gain),
    )
    got = engine.render(draw).rgba
    assert got.dtype == np.uint8 and got.shape == (height, width, 4)
    # Row r samples v = (r + .5) / H, so texture row floor(2v); same for columns.
    rows = (pixel_centres(height, 0, 1) * 2).astype(int)
    cols = (pixel_centres(width, 0, 1) * 2).astype(int)
    texels = TEX_2x2[rows[:, None], cols[None, :]] / 255.0
    expected = unorm(texels * np.array(tint) * gain)
    assert_close(got, expected)


def test_dialects_identical(engine: GLEngine) -> None:
    frames = [
        engine.render(
            scene(
                [quad(-1, -1, 1, 1, 0.5)],
                texture(TEX_2x2, filter="linear"),
                16,
                12,
                d,
                globals_blob(tint=(0.9, 0.7, 0.3, 1.0), gain=1.1),
            )
        ).rgba
        for d in DIALECTS
    ]
    np.testing.assert_array_equal(frames[0], frames[1])


# -- (2) orientation -----------------------------------------------------------

WHITE_1x1 = np.full((1, 1, 4), 255)


def _coverage(frame: npt.NDArray[np.uint8]) -> npt.NDArray[np.bool_]:
    return np.asarray(frame[..., 3] > 0)


@pytest.mark.parametrize("dialect", DIALECTS)
def test_top_left_triangle_is_top_left(engine: GLEngine, dialect: str) -> None:
    # Clip x < 0, y > 0 is the top-left quarter; row 0 of the frame is y = +1.
    draw = scene(
        [],
        texture(WHITE_1x1),
        8,
        8,
        dialect,
        positions=[[-1, 1, 0.5], [0, 1, 0.5], [-1, 0, 0.5]],
        uvs=[[0, 0]] * 3,
        triangles=[[0, 1, 2]],
    )
    covered = _coverage(engine.render(draw).rgba)
    assert covered[0, 0], "the corner at clip (-1, +1) must be the frame's row 0, column 0"
    assert covered[:4, :4].sum() >= 6
    assert not covered[4:, :].any() and not covered[:, 4:].any()


@pytest.mark.parametrize("dialect", DIALECTS)
def test_world_matrix_row_vector_convention(engine: GLEngine, dialect: str) -> None:
    # XNA: translation in the last row; mul(float4(p, 1), world) moves x by +1.
    world = np.eye(4)
    world[3, :3] = (1.0, 0.0, 0.0)
    draw = scene(
        [],
        texture(WHITE_1x1),
        8,
        8,
        dialect,
        globals_blob(world=world),
        positions=[[-1, 1, 0.5], [0, 1, 0.5], [-1, 0, 0.5]],
        uvs=[[0, 0]] * 3,
        triangles=[[0, 1, 2]],
    )
    covered = _coverage(engine.render(draw).rgba)
    assert covered[0, 4], "translated triangle must start at the top, centre column"
    assert not covered[:, :4].any() and not covered[4:, :].any()


@pytest.mark.parametrize("dialect", DIALECTS)
def test_texture_row_zero_is_v_zero(engine: GLEngine, dialect: str) -> None:
    # A 1x2 texture, red on row 0; v = 0 is on the top edge of the quad.
    tex = texture([[RED], [BLUE]])
    got = engine.render(scene([quad(-1, -1, 1, 1, 0.5)], tex, 4, 4, dialect)).rgba
    assert (got[:2] == RED).all() and (got[2:] == BLUE).all()


# -- (3) depth -----------------------------------------------------------------

RED_GREEN = [[RED, GREEN]]  # 2x1: u < .5 red, u > .5 green


@pytest.mark.parametrize("dialect", DIALECTS)
@pytest.mark.parametrize("near_first", [True, False])
def test_nearer_quad_wins(engine: GLEngine, dialect: str, near_first: bool) -> None:
    # Near (z .2, red) covers x in [-1, .5]; far (z .6, green) covers [-.5, 1].
    near = quad(-1, -1, 0.5, 1, 0.2, (0.25, 0.5), (0.25, 0.5))
    far = quad(-0.5, -1, 1, 1, 0.6, (0.75, 0.5), (0.75, 0.5))
    quads = [near, far] if near_first else [far, near]
    got = engine.render(scene(quads, texture(RED_GREEN), 8, 2, dialect)).rgba
    # Column centres: x = -.875, -.625, ..., .875.
    expected = np.array([RED] * 6 + [GREEN] * 2)
    np.testing.assert_array_equal(got, np.broadcast_to(expected, (2, 8, 4)))


@pytest.mark.parametrize("dialect", DIALECTS)
def test_equal_depth_first_drawn_wins(engine: GLEngine, dialect: str) -> None:
    # LESS, not LEQUAL: a coplanar later triangle fails the test.
    first = quad(-1, -1, 1, 1, 0.4, (0.25, 0.5), (0.25, 0.5))
    second = quad(-1, -1, 1, 1, 0.4, (0.75, 0.5), (0.75, 0.5))
    got = engine.render(scene([first, second], texture(RED_GREEN), 4, 4, dialect)).rgba
    assert (got == RED).all()


@pytest.mark.parametrize("dialect", DIALECTS)
def test_depth_cleared_to_one(engine: GLEngine, dialect: str) -> None:
    # z = .999 still passes LESS against the cleared 1.0.
    got = engine.render(scene([quad(-1, -1, 1, 1, 0.999)], texture(WHITE_1x1), 4, 4, dialect))
    assert (got.rgba == WHITE).all()


# -- (4) addressing -------------------------------------------------------------


def _address(coord: npt.NDArray[np.float64], mode: str, size: int) -> npt.NDArray[np.int64]:
    """Texel index for point sampling, -1 for the border colour."""
    s: npt.NDArray[np.float64]
    if mode == "wrap":
        s = np.mod(coord, 1.0)
    elif mode == "mirror":
        t = np.mod(coord, 2.0)
        s = np.where(t < 1.0, t, 2.0 - t)
    elif mode == "clamp":
        s = np.clip(coord, 0.0, 1.0)
    else:
        inside = (coord >= 0.0) & (coord < 1.0)
        return np.where(inside, np.floor(coord * size), -1).astype(np.int64)
    return np.minimum(np.floor(s * size), size - 1).astype(np.int64)


BORDER = (0.2, 0.4, 0.6, 0.8)


def _addressing_frame(engine: GLEngine, mode: str, dialect: str) -> npt.NDArray[np.uint8]:
    # u and v run -1..2 across the frame: three periods of the 2x2 texture.
    draw = scene(
        [quad(-1, -1, 1, 1, 0.5, (-1.0, -1.0), (2.0, 2.0))],
        texture(TEX_2x2, address=mode, border=BORDER),
        12,
        12,
        dialect,
    )
    return engine.render(draw).rgba


@pytest.mark.parametrize("dialect", DIALECTS)
@pytest.mark.parametrize("mode", ["wrap", "clamp", "mirror", "border"])
def test_addressing_modes(engine: GLEngine, mode: str, dialect: str) -> None:
    got = _addressing_frame(engine, mode, dialect)
    coords = pixel_centres(12, -1.0, 2.0)  # u*2 has fraction .25/.75: no texel edges
    iu, iv = _address(coords, mode, 2), _address(coords, mode, 2)
    expected = np.zeros((12, 12, 4), dtype=np.int64)
    for r in range(12):
        for c in range(12):
            if iu[c] < 0 or iv[r] < 0:
                expected[r, c] = unorm(BORDER)
            else:
                expected[r, c] = TEX_2x2[iv[r], iu[c]]
    assert_close(got, expected)


def test_wrap_and_clamp_differ(engine: GLEngine) -> None:
    wrap = _addressing_frame(engine, "wrap", "330")
    clamp = _addressing_frame(engine, "clamp", "330")
    centre = slice(4, 8)  # uv in [0, 1]: both modes agree there
    np.testing.assert_array_equal(wrap[centre, centre], clamp[centre, centre])
    # Left of u = 0, clamp repeats the edge column; wrap shows the texture again.
    assert (clamp[:, :4] == clamp[:, 4:5]).all()
    assert not np.array_equal(wrap[:, :4], clamp[:, :4])


# -- (5) determinism --------------------------------------------------------------


@pytest.mark.parametrize("dialect", DIALECTS)
def test_render_twice_bit_identical(engine: GLEngine, dialect: str) -> None:
    draw = _rich_scene(dialect)
    first, second = engine.render(draw).rgba, engine.render(draw).rgba
    np.testing.assert_array_equal(first, second)


def _rich_scene(dialect: str) -> DrawCall:
    """Linear filtering, a rotation and two overlapping depths: lots of arithmetic."""
    rng = np.random.default_rng(7)
    tex = texture(rng.integers(0, 256, (8, 8, 4)), filter="linear", address="mirror")
    angle = 0.3
    world = np.eye(4)
    world[:2, :2] = [[np.cos(angle), np.sin(angle)], [-np.sin(angle), np.cos(angle)]]
    quads = [
        quad(-0.9, -0.8, 0.6, 0.7, 0.3, (-0.3, -0.2), (1.4, 1.7)),
        quad(-0.4, -0.9, 0.9, 0.9, 0.1, (0.1, 0.0), (0.9, 2.5)),
    ]
    blob = globals_blob(world=world, tint=(0.9, 0.8, 1.0, 1.0), gain=1.05)
    return scene(quads, tex, 37, 29, dialect, blob)


# -- (6) OSMesa vs EGL ---------------------------------------------------------------


def _open_or_skip(context: str) -> GLEngine:
    eng = GLEngine(context)
    try:
        eng.open()
    except EngineUnavailable as exc:
        pytest.skip(f"{context} unavailable: {exc}")
    return eng


def test_osmesa_and_egl_identical() -> None:
    osm = _open_or_skip("osmesa")
    try:
        egl = _open_or_skip("egl")
        try:
            assert osm.open().details["context"] == "osmesa"
            assert egl.open().details["context"] == "egl"
            for dialect in DIALECTS:
                for draw in (_rich_scene(dialect), _addressing_draw_border(dialect)):
                    np.testing.assert_array_equal(osm.render(draw).rgba, egl.render(draw).rgba)
                job = two_pass_job(dialect, RT_W // 2, RT_H // 2)
                job[1].draws[0].textures[0] = rt_texture(filter="linear")
                np.testing.assert_array_equal(
                    osm.render_passes(job).rgba, egl.render_passes(job).rgba
                )
                np.testing.assert_array_equal(
                    egl.render_passes(two_pass_job(dialect)).rgba, top_left_picture()
                )
        finally:
            egl.close()
    finally:
        osm.close()


def _addressing_draw_border(dialect: str) -> DrawCall:
    return scene(
        [quad(-1, -1, 1, 1, 0.5, (-1.0, -1.0), (2.0, 2.0))],
        texture(TEX_2x2, filter="linear", address="border", border=BORDER),
        20,
        20,
        dialect,
    )


def test_auto_prefers_osmesa(engine: GLEngine) -> None:
    ok, why = osmesa.available()
    info = engine.open()
    assert info.details["context"] == ("osmesa" if ok else "egl")
    assert info.details["context_reason"].startswith("auto:")


def test_missing_osmesa(monkeypatch: pytest.MonkeyPatch) -> None:
    # What Mesa >= 25.1 looks like: the library is simply not there.
    monkeypatch.setenv(osmesa.LIBRARY_ENV, "/nonexistent/libOSMesa.so.8")
    with pytest.raises(EngineUnavailable, match="25.1"):
        GLEngine("osmesa").open()
    auto = _open_or_skip("auto")
    try:
        info = auto.open()
        assert info.details["context"] == "egl"
        assert "25.1" in info.details["context_reason"]
    finally:
        auto.close()


# -- (7) info and lifecycle --------------------------------------------------------


def test_info(engine: GLEngine) -> None:
    info = engine.open()
    assert info.engine == "gl"
    assert info.renderer and info.version
    d = info.details
    assert d["context"] in ("osmesa", "egl")
    assert "Core Profile" in d["GL_VERSION_core"]
    assert "Compatibility Profile" in d["GL_VERSION_compat"]
    if "Mesa" in info.version:
        assert d["mesa"] == parse_mesa_version(info.version) and d["mesa"][0].isdigit()
    if "LLVM" in info.renderer:
        assert d["llvm"] and d["llvm"][0].isdigit()
    assert int(d["GL_MAX_TEXTURE_SIZE"]) >= 1024
    assert int(d["GL_SUBPIXEL_BITS"]) >= 4
    assert d["depth_bits_core"] == d["depth_bits_compat"] == "24"


def test_version_parsers() -> None:
    assert parse_mesa_version("4.5 (Core Profile) Mesa 22.3.6") == "22.3.6"
    assert parse_mesa_version("4.6.0 NVIDIA 550.54") == ""
    assert parse_llvm_version("llvmpipe (LLVM 15.0.6, 256 bits)") == "15.0.6"


def test_close_is_idempotent() -> None:
    eng = _open_or_skip("auto")
    eng.close()
    eng.close()
    with pytest.raises(RuntimeError, match="open"):
        eng.render(_rich_scene("330"))


# -- errors and optimised-away inputs ----------------------------------------------

UNUSED_330 = {
    "vert": """#version 330
layout(std140) uniform Globals { vec4 colour; vec4 unused; } g;
layout(location = 0) in vec3 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
void main() { gl_Position = vec4(a_POSITION0, 1.0); }
""",
    "frag": """#version 330
layout(std140) uniform Globals { vec4 colour; vec4 unused; } g;
uniform sampler2D smp0;
layout(location = 0) out vec4 o_COLOR0;
void main() { o_COLOR0 = g.colour; }
""",
}
UNUSED_120 = {
    "vert": """#version 120
uniform vec4 Globals[10];
attribute vec3 a_POSITION0;
attribute vec2 a_TEXCOORD0;
void main() { gl_Position = vec4(a_POSITION0, 1.0); }
""",
    "frag": """#version 120
uniform vec4 Globals[10];
uniform sampler2D smp0;
void main() { gl_FragData[0] = Globals[0]; }
""",
}


@pytest.mark.parametrize("dialect", DIALECTS)
def test_optimised_away_inputs(engine: GLEngine, dialect: str) -> None:
    # a_TEXCOORD0, smp0 and most of Globals are unused, so the linker drops them.
    draw = scene([quad(-1, -1, 1, 1, 0.5)], texture(WHITE_1x1), 4, 4, dialect)
    draw.glsl = {"330": UNUSED_330, "120": UNUSED_120}
    draw.uniform_block = np.array([0.0, 1.0, 0.0, 1.0], np.float32).tobytes().ljust(160, b"\0")
    assert (engine.render(draw).rgba == GREEN).all()


@pytest.mark.parametrize("dialect", DIALECTS)
def test_compile_error_has_log(engine: GLEngine, dialect: str) -> None:
    draw = scene([quad(-1, -1, 1, 1, 0.5)], texture(WHITE_1x1), 4, 4, dialect)
    broken = dict(GLSL[dialect], frag=GLSL[dialect]["frag"].replace("smp0,", "no_such_sampler,"))
    draw.glsl = {dialect: broken}
    with pytest.raises(RuntimeError, match="no_such_sampler"):
        engine.render(draw)
    # The failure must leave the context usable.
    draw.glsl = GLSL
    assert engine.render(draw).rgba.shape == (4, 4, 4)


def test_missing_dialect(engine: GLEngine) -> None:
    draw = scene([quad(-1, -1, 1, 1, 0.5)], texture(WHITE_1x1), 4, 4, "330")
    draw.glsl = {"120": GLSL["120"]}
    with pytest.raises(ValueError, match="330"):
        engine.render(draw)


# -- (8) multi-pass jobs: render to texture -------------------------------------------

SOLID = (200, 40, 10, 255)
RT_CLEAR = (0.2, 0.4, 0.6, 1.0)  # UNORM exactly (51, 102, 153, 255)
RT_W, RT_H = 16, 12  # not square, so a transposed or mis-sized target shows


def in_pass(draw: DrawCall) -> DrawCall:
    """A DrawCall whose own size and clear colour are nonsense: passes ignore them."""
    draw.width, draw.height, draw.clear_color = 3, 5, (1.0, 0.0, 1.0, 1.0)
    return draw


def rt_texture(
    name: str = "rt", filter: str = "point", address: str = "clamp", binding: int = 1
) -> Texture:
    """Samples the render texture ``name``; its rgba is ignored (deliberately 1x1)."""
    return Texture(
        sampler="smp0",
        binding=binding,
        rgba=np.zeros((1, 1, 4), np.uint8),
        min_filter=filter,
        mag_filter=filter,
        address_u=address,
        address_v=address,
        render_target=name,
    )


def top_left_triangle(dialect: str) -> DrawCall:
    """A solid triangle over clip x < 0, y > 0, with its right angle at (-1, +1)."""
    return in_pass(
        scene(
            [],
            texture([[SOLID]]),
            RT_W,
            RT_H,
            dialect,
            positions=[[-1, 1, 0.5], [0, 1, 0.5], [-1, 0, 0.5]],
            uvs=[[0, 0]] * 3,
            triangles=[[0, 1, 2]],
        )
    )


def top_left_picture(width: int = RT_W, height: int = RT_H) -> npt.NDArray[np.int64]:
    """What top_left_triangle draws on RT_CLEAR, row 0 = top.  Its slanted edge,
    y = x + 1, passes through no pixel centre at 16x12, so coverage is unambiguous."""
    x = pixel_centres(width, -1.0, 1.0)[None, :]
    y = pixel_centres(height, 1.0, -1.0)[:, None]
    inside = y > x + 1.0
    return np.where(inside[..., None], np.array(SOLID), unorm(RT_CLEAR)[None, None, :])


def blit(tex: Texture, dialect: str) -> DrawCall:
    """A full-screen quad, uv (0, 0) at clip (-1, +1) and (1, 1) at (1, -1)."""
    return in_pass(scene([quad(-1, -1, 1, 1, 0.5)], tex, RT_W, RT_H, dialect))


def two_pass_job(dialect: str, width: int = RT_W, height: int = RT_H) -> list[RenderPass]:
    return [
        RenderPass("rt", RT_W, RT_H, RT_CLEAR, [top_left_triangle(dialect)]),
        RenderPass("frame", width, height, (0.0, 0.0, 0.0, 0.0), [blit(rt_texture(), dialect)]),
    ]


@pytest.fixture(scope="module")
def flipped_engine(engine: GLEngine) -> Iterator[GLEngine]:
    """The deliberately wrong engine: render textures drawn without clip control."""
    eng = GLEngine(engine.open().details["context"], render_target_origin="lower_left")
    eng.open()
    yield eng
    eng.close()


@pytest.mark.parametrize("dialect", DIALECTS)
def test_render_texture_round_trip_exact(engine: GLEngine, dialect: str) -> None:
    expected = top_left_picture()
    assert expected[0, 0].tolist() == list(SOLID) and expected[-1, -1].tolist() != list(SOLID)
    # Pass 1 drawn straight into the frame is the picture...
    direct = engine.render_passes(
        [RenderPass("frame", RT_W, RT_H, RT_CLEAR, [top_left_triangle(dialect)])]
    ).rgba
    np.testing.assert_array_equal(direct, expected)
    # ...and through a render texture, point-sampled at texel centres, it is unchanged.
    got = engine.render_passes(two_pass_job(dialect)).rgba
    assert got.dtype == np.uint8 and got.shape == (RT_H, RT_W, 4)
    np.testing.assert_array_equal(got, expected)


@pytest.mark.parametrize("dialect", DIALECTS)
def test_lower_left_origin_flips_render_textures(
    flipped_engine: GLEngine, engine: GLEngine, dialect: str
) -> None:
    assert flipped_engine.open().details["render_target_origin"] == "lower_left"
    assert engine.open().details["render_target_origin"] == "upper_left"
    expected = top_left_picture()
    got = flipped_engine.render_passes(two_pass_job(dialect)).rgba
    np.testing.assert_array_equal(got, expected[::-1])
    assert not np.array_equal(got, expected)  # so an orientation check can fail
    # Only render textures are wrong: the frame pass itself is still upright.
    direct = flipped_engine.render_passes(
        [RenderPass("frame", RT_W, RT_H, RT_CLEAR, [top_left_triangle(dialect)])]
    ).rgba
    np.testing.assert_array_equal(direct, expected)


@pytest.mark.parametrize("dialect", DIALECTS)
def test_render_texture_chain(engine: GLEngine, flipped_engine: GLEngine, dialect: str) -> None:
    # rt -> rt2 -> frame: two hops through render textures.
    job = [
        RenderPass("rt", RT_W, RT_H, RT_CLEAR, [top_left_triangle(dialect)]),
        RenderPass("rt2", RT_W, RT_H, (0.0, 0.0, 0.0, 0.0), [blit(rt_texture("rt"), dialect)]),
        RenderPass("frame", RT_W, RT_H, (0.0, 0.0, 0.0, 0.0), [blit(rt_texture("rt2"), dialect)]),
    ]
    expected = top_left_picture()
    np.testing.assert_array_equal(engine.render_passes(job).rgba, expected)
    # Beware: with the flip bug, an even number of hops cancels out.
    np.testing.assert_array_equal(flipped_engine.render_passes(job).rgba, expected)


@pytest.mark.parametrize("dialect", DIALECTS)
@pytest.mark.parametrize("target", ["frame", "rt"])
@pytest.mark.parametrize("near_first", [True, False])
def test_depth_shared_across_draws(
    engine: GLEngine, dialect: str, target: str, near_first: bool
) -> None:
    # Two DrawCalls, one pass: near (z .2, red) over x in [-1, .5], far (z .6,
    # green) over [-.5, 1].  The nearer wins whichever is drawn first.
    near = in_pass(
        scene(
            [quad(-1, -1, 0.5, 1, 0.2, (0.25, 0.5), (0.25, 0.5))], texture(RED_GREEN), 8, 2, dialect
        )
    )
    far = in_pass(
        scene(
            [quad(-0.5, -1, 1, 1, 0.6, (0.75, 0.5), (0.75, 0.5))], texture(RED_GREEN), 8, 2, dialect
        )
    )
    draws = [near, far] if near_first else [far, near]
    clear = (0.0, 0.0, 0.0, 0.0)
    if target == "frame":
        job = [RenderPass("frame", 8, 2, clear, draws)]
    else:
        job = [
            RenderPass("rt", 8, 2, clear, draws),
            RenderPass("frame", 8, 2, clear, [blit(rt_texture(), dialect)]),
        ]
    got = engine.render_passes(job).rgba
    expected = np.array([RED] * 6 + [GREEN] * 2)
    np.testing.assert_array_equal(got, np.broadcast_to(expected, (2, 8, 4)))


def _random_rt_pass(dialect: str, rng_seed: int = 11) -> tuple[RenderPass, npt.NDArray[np.int64]]:
    """Pass 1 copies a random RT_W x RT_H texture 1:1 into "rt" (point, texel centres)."""
    texels = np.random.default_rng(rng_seed).integers(0, 256, (RT_H, RT_W, 4))
    draw = blit(texture(texels), dialect)
    return RenderPass("rt", RT_W, RT_H, (0.0, 0.0, 0.0, 0.0), [draw]), texels


@pytest.mark.parametrize("dialect", DIALECTS)
def test_render_texture_linear_half_resolution(engine: GLEngine, dialect: str) -> None:
    first, texels = _random_rt_pass(dialect)
    # A half-size frame: each pixel centre sits on the corner of 2x2 texels.
    second = RenderPass(
        "frame",
        RT_W // 2,
        RT_H // 2,
        (0.0, 0.0, 0.0, 0.0),
        [blit(rt_texture(filter="linear"), dialect)],
    )
    got = engine.render_passes([first, second]).rgba
    assert got.shape == (RT_H // 2, RT_W // 2, 4)
    blocks = texels.reshape(RT_H // 2, 2, RT_W // 2, 2, 4).mean(axis=(1, 3))
    assert_close(got, blocks, tol=1)
    # The copy itself is exact, in the right orientation.
    exact = engine.render_passes(
        [
            first,
            RenderPass("frame", RT_W, RT_H, (0.0, 0.0, 0.0, 0.0), [blit(rt_texture(), dialect)]),
        ]
    ).rgba
    np.testing.assert_array_equal(exact, texels)


@pytest.mark.parametrize("dialect", DIALECTS)
def test_render_texture_sampled_two_ways(engine: GLEngine, dialect: str) -> None:
    # One render texture, two draws with different address modes at u in [1, 1.5]:
    # clamp repeats the last column, wrap starts again at column 0.
    first, texels = _random_rt_pass(dialect)
    clamped = in_pass(
        scene(
            [quad(-1, -1, 0, 1, 0.5, (1.0, 0.0), (1.5, 1.0))],
            rt_texture(address="clamp"),
            1,
            1,
            dialect,
        )
    )
    wrapped = in_pass(
        scene(
            [quad(0, -1, 1, 1, 0.5, (1.0, 0.0), (1.5, 1.0))],
            rt_texture(address="wrap"),
            1,
            1,
            dialect,
        )
    )
    got = engine.render_passes(
        [first, RenderPass("frame", RT_W, RT_H, (0.0, 0.0, 0.0, 0.0), [clamped, wrapped])]
    ).rgba
    half = RT_W // 2
    np.testing.assert_array_equal(got[:, :half], np.repeat(texels[:, -1:], half, axis=1))
    np.testing.assert_array_equal(got[:, half:], texels[:, :half])


@pytest.mark.parametrize("dialect", DIALECTS)
def test_pass_without_draws_is_cleared(engine: GLEngine, dialect: str) -> None:
    job = [
        RenderPass("rt", 4, 4, RT_CLEAR, []),
        RenderPass("frame", 6, 2, (0.0, 0.0, 0.0, 0.0), [blit(rt_texture(), dialect)]),
    ]
    got = engine.render_passes(job).rgba
    assert (got == unorm(RT_CLEAR)).all()


def test_render_is_the_single_pass_job(engine: GLEngine) -> None:
    draw = _rich_scene("330")
    np.testing.assert_array_equal(
        engine.render(draw).rgba,
        engine.render_passes(
            [RenderPass("frame", draw.width, draw.height, draw.clear_color, [draw])]
        ).rgba,
    )


# -- multi-pass errors --------------------------------------------------------------


def test_unknown_render_target(engine: GLEngine) -> None:
    job = [RenderPass("frame", 4, 4, (0.0, 0.0, 0.0, 1.0), [blit(rt_texture("nope"), "330")])]
    with pytest.raises(ValueError, match="'nope'.*no pass makes it"):
        engine.render_passes(job)


def test_render_target_made_later(engine: GLEngine) -> None:
    job = [
        RenderPass("a", 4, 4, RT_CLEAR, [blit(rt_texture("b"), "330")]),
        RenderPass("b", 4, 4, RT_CLEAR, []),
        RenderPass("frame", 4, 4, RT_CLEAR, [blit(rt_texture("a"), "330")]),
    ]
    with pytest.raises(ValueError, match="'b'.*first made by pass"):
        engine.render_passes(job)


def test_render_target_feedback_loop(engine: GLEngine) -> None:
    job = [
        RenderPass("rt", 4, 4, RT_CLEAR, []),
        RenderPass("rt", 4, 4, RT_CLEAR, [blit(rt_texture("rt"), "330")]),
        RenderPass("frame", 4, 4, RT_CLEAR, [blit(rt_texture("rt"), "330")]),
    ]
    with pytest.raises(ValueError, match="feedback"):
        engine.render_passes(job)


def test_render_target_reused(engine: GLEngine) -> None:
    # Ping-pong: "rt" is drawn again after "rt2" read it; the frame sees the newest.
    job = [
        RenderPass("rt", 4, 4, (1.0, 0.0, 0.0, 1.0), []),
        RenderPass("rt2", 4, 4, RT_CLEAR, [blit(rt_texture("rt"), "330")]),
        RenderPass("rt", 2, 2, (0.0, 1.0, 0.0, 1.0), []),
        RenderPass("frame", 4, 4, RT_CLEAR, [blit(rt_texture("rt"), "330")]),
    ]
    assert (engine.render_passes(job).rgba == GREEN).all()


@pytest.mark.parametrize(
    ("targets", "message"),
    [
        (["rt"], "last pass must target 'frame'"),
        (["frame", "rt"], "last pass must target 'frame'"),
        (["frame", "frame"], "only the last pass may target 'frame'"),
        ([], "no passes"),
    ],
)
def test_frame_must_be_last(engine: GLEngine, targets: list[str], message: str) -> None:
    job = [RenderPass(t, 4, 4, RT_CLEAR, []) for t in targets]
    with pytest.raises(ValueError, match=message):
        engine.render_passes(job)


def test_mixed_profiles_rejected(engine: GLEngine) -> None:
    job = [
        RenderPass("rt", RT_W, RT_H, RT_CLEAR, [top_left_triangle("330")]),
        RenderPass("frame", RT_W, RT_H, RT_CLEAR, [blit(rt_texture(), "120")]),
    ]
    with pytest.raises(ValueError, match="one GL context"):
        engine.render_passes(job)


def test_render_passes_before_open() -> None:
    with pytest.raises(RuntimeError, match="open"):
        GLEngine().render_passes(two_pass_job("330"))


@pytest.mark.parametrize("dialect", DIALECTS)
def test_failed_job_restores_state(engine: GLEngine, dialect: str) -> None:
    # A compile error inside a render-texture pass (clip origin UPPER_LEFT by then)
    # must leave the context as it was: the frame is upright afterwards.
    job = two_pass_job(dialect)
    broken = top_left_triangle(dialect)
    broken.glsl = {
        dialect: dict(
            GLSL[dialect], frag=GLSL[dialect]["frag"].replace("smp0,", "no_such_sampler,")
        )
    }
    job[0].draws.append(broken)
    with pytest.raises(RuntimeError, match="no_such_sampler"):
        engine.render_passes(job)
    direct = engine.render_passes(
        [RenderPass("frame", RT_W, RT_H, RT_CLEAR, [top_left_triangle(dialect)])]
    ).rgba
    np.testing.assert_array_equal(direct, top_left_picture())
    np.testing.assert_array_equal(
        engine.render_passes(two_pass_job(dialect)).rgba, top_left_picture()
    )


def test_missing_clip_control(monkeypatch: pytest.MonkeyPatch, engine: GLEngine) -> None:
    # What a pre-4.5 driver without ARB_clip_control looks like to the engine.
    assert engine.open().details["clip_control_core"] == "yes"
    monkeypatch.setattr(engine._contexts["core"].raw, "clip_control", None)
    with pytest.raises(RuntimeError, match="glClipControl"):
        engine.render_passes(two_pass_job("330"))
    # Single-pass jobs need no clip control.
    direct = engine.render_passes(
        [RenderPass("frame", RT_W, RT_H, RT_CLEAR, [top_left_triangle("330")])]
    ).rgba
    np.testing.assert_array_equal(direct, top_left_picture())
