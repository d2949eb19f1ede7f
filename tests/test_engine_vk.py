"""The vk engine on the real driver (lavapipe here), with the shared engine fixture.

The fixture program: POSITION0 (location 0, 3 floats) and TEXCOORD0 (location 8,
2 floats); Globals std140 = world mat4 @0, viewProjection mat4 @64, tint vec4
@128, gain float @144 (160 bytes); smp0 at binding 1; colour = tex(uv) * tint * gain.
Matrices are HLSL/XNA row-vector matrices, stored in the blob as ``W.T`` bytes.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from toolchain.engines.base import (
    DrawCall,
    EngineUnavailable,
    RenderPass,
    Texture,
    VertexAttribute,
    single_pass,
)
from toolchain.engines.vk import VKEngine

FIXTURE = Path(__file__).parent / "data" / "engine_fixture"
SPIRV = {"vert": (FIXTURE / "vert.spv").read_bytes(), "frag": (FIXTURE / "frag.spv").read_bytes()}
ATTRIBUTES = [
    VertexAttribute("POSITION0", 0, "a_POSITION0", 3),
    VertexAttribute("TEXCOORD0", 8, "a_TEXCOORD0", 2),
]
IDENTITY = np.eye(4)
RED, GREEN, BLUE = (255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 255)
CLEAR = (0.0, 0.0, 0.0, 1.0)


@pytest.fixture(scope="module")
def engine() -> Iterator[VKEngine]:
    eng = VKEngine()
    try:
        eng.open()
    except EngineUnavailable as exc:
        pytest.skip(f"vk engine unavailable: {exc}")
    yield eng
    eng.close()


def globals_blob(
    world: np.ndarray = IDENTITY,
    view_projection: np.ndarray = IDENTITY,
    tint: tuple[float, ...] = (1.0, 1.0, 1.0, 1.0),
    gain: float = 1.0,
) -> bytes:
    blob = (
        np.asarray(world).T.astype(np.float32).tobytes()
        + np.asarray(view_projection).T.astype(np.float32).tobytes()
        + np.asarray(tint, np.float32).tobytes()
        + np.float32(gain).tobytes()
    )
    return blob + b"\0" * (160 - len(blob))


def quad(x0: float, y0: float, x1: float, y1: float, z: float, uv: tuple[float, ...]) -> tuple:
    """Corners (x0,y0)-(x1,y1) in clip space; uv = (u_left, v_top, u_right, v_bottom)."""
    ul, vt, ur, vb = uv
    pos = [[x0, y1, z], [x1, y1, z], [x1, y0, z], [x0, y0, z]]  # TL, TR, BR, BL
    tex = [[ul, vt], [ur, vt], [ur, vb], [ul, vb]]
    return pos, tex, [[0, 1, 2], [0, 2, 3]]


def make_draw(
    shapes: list[tuple],
    texture: Texture,
    size: tuple[int, int] = (16, 16),
    blob: bytes | None = None,
) -> DrawCall:
    pos: list = []
    uv: list = []
    idx: list = []
    for p, t, i in shapes:
        idx += [[a + len(pos) for a in tri] for tri in i]
        pos += p
        uv += t
    return DrawCall(
        width=size[0],
        height=size[1],
        spirv=SPIRV,
        glsl={},
        attributes=ATTRIBUTES,
        vertices={
            "POSITION0": np.asarray(pos, np.float32),
            "TEXCOORD0": np.asarray(uv, np.float32),
        },
        indices=np.asarray(idx, np.uint32),
        uniform_block=globals_blob() if blob is None else blob,
        textures=[texture],
        clear_color=CLEAR,
    )


def tex(rgba: list, **state: object) -> Texture:
    state.setdefault("min_filter", "point")
    state.setdefault("mag_filter", "point")
    return Texture("smp0", 1, np.asarray(rgba, np.uint8), **state)  # type: ignore[arg-type]


FULL = quad(-1, -1, 1, 1, 0.5, (0, 0, 1, 1))


def test_full_screen_quad_exact(engine: VKEngine) -> None:
    texels = np.array(
        [[[10, 200, 30, 255], [250, 100, 0, 128]], [[64, 64, 64, 255], [0, 40, 240, 200]]],
        np.uint8,
    )
    tint, gain = (1.0, 0.5, 0.75, 1.0), 0.9
    frame = engine.render(
        make_draw([FULL], tex(texels), (8, 8), globals_blob(tint=tint, gain=gain))
    )
    assert frame.rgba.dtype == np.uint8 and frame.rgba.shape == (8, 8, 4)
    # Pixel centres -> uv; point sampling picks texel floor(uv * 2), v 0 = row 0 = top.
    centres = (np.arange(8) + 0.5) / 8
    rows, cols = np.floor(centres * 2).astype(int), np.floor(centres * 2).astype(int)
    sampled = texels[rows[:, None], cols[None, :]] / 255.0
    expected = np.round(np.clip(sampled * np.array(tint) * gain, 0, 1) * 255)
    assert np.abs(frame.rgba.astype(int) - expected).max() <= 1


def test_orientation_row0_is_top_and_v0(engine: VKEngine) -> None:
    # A triangle in the clip-space top-left (x < 0, y > 0) lands in the image's top-left.
    tri = ([[-1, 1, 0.5], [0, 1, 0.5], [-1, 0, 0.5]], [[0.5, 0.5]] * 3, [[0, 1, 2]])
    frame = engine.render(make_draw([tri], tex([[RED]])))
    rgba = frame.rgba
    assert tuple(rgba[1, 1]) == RED  # near the top-left corner
    assert tuple(rgba[1, 14]) == (0, 0, 0, 255)  # top-right: clear
    assert tuple(rgba[14, 1]) == (0, 0, 0, 255)  # bottom-left: clear
    assert tuple(rgba[14, 14]) == (0, 0, 0, 255)
    assert (rgba[8:, :, 0] == 0).all() and (rgba[:, 8:, 0] == 0).all()

    # Texture row 0 is v = 0: v runs 0 (top) .. 1 (bottom) over a 1x2 texture.
    frame = engine.render(make_draw([FULL], tex([[RED], [BLUE]])))
    assert (frame.rgba[:8] == RED).all()
    assert (frame.rgba[8:] == BLUE).all()


def test_world_matrix_row_vector_convention(engine: VKEngine) -> None:
    # XNA translation lives in row 3 (p' = p W); the blob holds W.T.
    world = np.eye(4)
    world[3, :3] = (0.5, 0.5, 0.0)
    small = quad(-0.5, -0.5, 0.5, 0.5, 0.5, (0, 0, 1, 1))
    frame = engine.render(make_draw([small], tex([[GREEN]]), blob=globals_blob(world=world)))
    green = (frame.rgba == GREEN).all(axis=2)
    # Lands on x, y in [0, 1] = columns 8..15 and rows 0..7.
    expected = np.zeros((16, 16), bool)
    expected[0:8, 8:16] = True
    assert (green == expected).all()


@pytest.mark.parametrize("near_first", [True, False])
def test_depth_nearer_wins(engine: VKEngine, near_first: bool) -> None:
    # 2x1 texture: u < 0.5 red (near quad), u > 0.5 green (far quad).
    near = quad(-1, -1, 0.5, 1, 0.25, (0.25, 0.5, 0.25, 0.5))
    far = quad(-0.5, -1, 1, 1, 0.75, (0.75, 0.5, 0.75, 0.5))
    # D3D depth is [0, 1]: z = -0.25 is clipped (GL's [-1, 1] would keep it).
    behind = quad(-1, -1, 1, 1, -0.25, (0.75, 0.5, 0.75, 0.5))
    shapes = [near, far] if near_first else [far, near]
    frame = engine.render(make_draw([*shapes, behind], tex([[RED, GREEN]])))
    cols = frame.rgba[8]
    assert (cols[0:4] == RED).all()  # near only
    assert (cols[4:12] == RED).all()  # overlap: nearer wins
    assert (cols[12:16] == GREEN).all()  # far only


def _stripe(address: str, u: np.ndarray) -> np.ndarray:
    """Texel index (0 red, 1 green) a point sampler picks for u over a 2-texel row."""
    if address == "wrap":
        t = u - np.floor(u)
    elif address == "mirror":
        t = np.abs(u - 2 * np.floor(u / 2))
        t = np.where(t > 1, 2 - t, t)
    else:  # clamp
        t = np.clip(u, 0, 1 - 1e-9)
    return np.floor(t * 2).astype(int)


@pytest.mark.parametrize("address", ["wrap", "clamp", "mirror"])
def test_address_modes_outside_unit_range(engine: VKEngine, address: str) -> None:
    # u runs -1 .. 2 across 12 pixels; centres never sit on a texel edge.
    wide = quad(-1, -1, 1, 1, 0.5, (-1, 0.5, 2, 0.5))
    draw = make_draw([wide], tex([[RED, GREEN]], address_u=address), (12, 4))
    row = engine.render(draw).rgba[2]
    u = -1 + 3 * (np.arange(12) + 0.5) / 12
    expected = np.array([RED, GREEN])[_stripe(address, u)]
    assert (row == expected).all(), (address, row[:, :2].tolist())
    if address != "clamp":  # the modes really differ on this row
        assert not (row == np.array([RED, GREEN])[_stripe("clamp", u)]).all()


def test_border_colour(engine: VKEngine) -> None:
    border = (0.2, 0.4, 0.6, 1.0)
    wide = quad(-1, -1, 1, 1, 0.5, (-1, 0.5, 2, 0.5))
    draw = make_draw([wide], tex([[RED, GREEN]], address_u="border", border_color=border), (12, 4))
    row = engine.render(draw).rgba[2]
    assert engine.info is not None
    if engine.info.details["customBorderColor"] == "yes":
        want = tuple(round(c * 255) for c in border)
    else:
        want = (0, 0, 0, 255)  # nearest standard colour: opaque black
    assert (row[0:4] == want).all() and (row[8:12] == want).all()
    assert (row[4:6] == RED).all() and (row[6:8] == GREEN).all()


@pytest.mark.parametrize(
    ("min_filter", "mag_filter", "size", "expected"),
    [
        # 16 texels (red = 16 k) onto 4 pixels: minified; linear averages texels 4i+1, 4i+2.
        ("linear", "point", 4, [24, 88, 152, 216]),
        ("point", "linear", 4, [32, 96, 160, 224]),
        # 16 texels onto 64 pixels: magnified; pixel 2's centre is 0.125 past texel 0's.
        ("point", "linear", 64, None),
        ("linear", "point", 64, None),
    ],
)
def test_min_and_mag_filters_are_distinct(
    engine: VKEngine, min_filter: str, mag_filter: str, size: int, expected: list[int] | None
) -> None:
    texels = [[[16 * k, 0, 0, 255] for k in range(16)]]
    draw = make_draw([FULL], tex(texels, min_filter=min_filter, mag_filter=mag_filter), (size, 1))
    red = engine.render(draw).rgba[0, :, 0].astype(int)
    if expected is not None:
        assert red.tolist() == expected
    elif mag_filter == "linear":
        assert abs(red[2] - round(0.125 * 16)) <= 1
        assert len(set(red.tolist())) > 16  # interpolated between texels
    else:
        assert sorted(set(red.tolist())) == [16 * k for k in range(16)]


def test_render_twice_bit_identical(engine: VKEngine) -> None:
    rng = np.random.default_rng(7)
    texels = rng.integers(0, 256, (5, 7, 4), dtype=np.uint8)
    angle = 0.3
    world = np.eye(4)
    world[:2, :2] = [[np.cos(angle), np.sin(angle)], [-np.sin(angle), np.cos(angle)]]
    shape = quad(-0.8, -0.7, 0.9, 0.6, 0.4, (-0.3, 0.1, 1.4, 1.2))
    draw = make_draw(
        [shape],
        tex(texels, min_filter="linear", mag_filter="linear"),
        (33, 27),
        globals_blob(world=world, tint=(0.9, 0.8, 1.0, 1.0), gain=1.1),
    )
    first = engine.render(draw).rgba
    second = engine.render(draw).rgba
    assert first.shape == (27, 33, 4)
    assert np.array_equal(first, second)
    assert len(np.unique(first.reshape(-1, 4), axis=0)) > 10  # really filtered, not flat


# -- multi-pass jobs (render to texture) -------------------------------------

SKY = (0.2, 0.4, 0.6, 1.0)  # a clear colour no texture uses: 51, 102, 153, 255
SKY8 = (51, 102, 153, 255)
# A triangle in the clip-space top-left, uv (0,0) at its top-left corner.
TOP_LEFT = ([[-1, 1, 0.5], [0.5, 1, 0.5], [-1, -0.5, 0.5]], [[0, 0], [1, 0], [0, 1]], [[0, 1, 2]])


def rt(name: str, **state: object) -> Texture:
    """A Texture sampling render target ``name`` (point filter unless told otherwise)."""
    return tex(np.zeros((1, 1, 4), np.uint8), render_target=name, **state)


def test_two_pass_render_texture_is_exact(engine: VKEngine) -> None:
    # Pass 1: a triangle in the clip-space top-left, textured with a 2x2 point-sampled
    # texture, over a distinct clear colour, into "rt" (16x12, not square on purpose).
    texels = [[RED, GREEN], [BLUE, (250, 250, 10, 200)]]
    first = make_draw([TOP_LEFT], tex(texels), (16, 12))
    first.clear_color = SKY
    # Pass 2: a full-screen quad, uv (0,0) at clip (-1,+1), sampling "rt" point-wise.
    copy = make_draw([FULL], rt("rt"), (16, 12))
    frame = engine.render_passes(
        [RenderPass("rt", 16, 12, SKY, [first]), RenderPass("frame", 16, 12, CLEAR, [copy])]
    ).rgba
    direct = engine.render(first).rgba  # the picture pass 1 drew, read back directly
    assert frame.dtype == np.uint8 and frame.shape == (12, 16, 4)
    assert np.array_equal(frame, direct)
    # Orientation preserved: the triangle is at the top-left, the clear colour elsewhere.
    assert tuple(frame[0, 0]) == RED and tuple(frame[11, 15]) == SKY8
    assert tuple(frame[0, 15]) == SKY8 and tuple(frame[11, 0]) == SKY8
    # u + v <= 1 on the triangle: texels (0,0) red, (0,1) green, (1,0) blue, and the clear.
    assert tuple(frame[0, 8]) == GREEN and tuple(frame[7, 0]) == BLUE
    assert len({tuple(c) for c in frame.reshape(-1, 4)}) == 4


def test_render_texture_linear_half_resolution_is_2x2_average(engine: VKEngine) -> None:
    rng = np.random.default_rng(11)
    texels = rng.integers(0, 256, (12, 16, 4), dtype=np.uint8)
    fill = make_draw([FULL], tex(texels), (1, 1))  # size ignored inside passes
    half = make_draw([FULL], rt("big", min_filter="linear", mag_filter="linear"), (1, 1))
    frame = engine.render_passes(
        [RenderPass("big", 16, 12, CLEAR, [fill]), RenderPass("frame", 8, 6, CLEAR, [half])]
    ).rgba
    assert frame.shape == (6, 8, 4)
    # Pixel centres land exactly between 2x2 texels of the point-copied render texture.
    average = texels.astype(float).reshape(6, 2, 8, 2, 4).mean(axis=(1, 3))
    assert np.abs(frame.astype(float) - average).max() <= 1
    # Point filtering at the same place picks one of the four instead.
    point = make_draw([FULL], rt("big"), (1, 1))
    picked = engine.render_passes(
        [RenderPass("big", 16, 12, CLEAR, [fill]), RenderPass("frame", 8, 6, CLEAR, [point])]
    ).rgba
    blocks = texels.reshape(6, 2, 8, 2, 4).transpose(0, 2, 1, 3, 4).reshape(6, 8, 4, 4)
    assert all(
        any((picked[r, c] == blocks[r, c, k]).all() for k in range(4))
        for r in range(6)
        for c in range(8)
    )


@pytest.mark.parametrize("near_first", [True, False])
@pytest.mark.parametrize("target", ["frame", "rt"])
def test_depth_test_across_draws_of_a_pass(engine: VKEngine, near_first: bool, target: str) -> None:
    near = make_draw([quad(-1, -1, 0.5, 1, 0.25, (0, 0, 1, 1))], tex([[RED]]))
    far = make_draw([quad(-0.5, -1, 1, 1, 0.75, (0, 0, 1, 1))], tex([[GREEN]]))
    # Behind both (drawn last): only shows where neither is, which is nowhere.
    behind = make_draw([quad(-1, -1, 1, 1, 0.9, (0, 0, 1, 1))], tex([[BLUE]]))
    draws = [near, far] if near_first else [far, near]
    for d in (near, far, behind):
        d.width, d.height, d.clear_color = 3, 3, (1.0, 1.0, 1.0, 1.0)  # all ignored
    passes = [RenderPass(target, 16, 8, SKY, [*draws, behind])]
    if target != "frame":
        passes.append(RenderPass("frame", 16, 8, CLEAR, [make_draw([FULL], rt(target))]))
    frame = engine.render_passes(passes).rgba
    assert frame.shape == (8, 16, 4)
    cols = frame[4]
    assert (cols[0:4] == RED).all()  # near only
    assert (cols[4:12] == RED).all()  # overlap: nearer wins whatever the order
    assert (cols[12:16] == GREEN).all()  # far only
    # Without "behind", the pass's own clear colour (not the draws') shows at the edges.
    passes[0] = RenderPass(
        target, 16, 8, SKY, [make_draw([quad(-1, -1, 0, 1, 0.5, (0, 0, 1, 1))], tex([[RED]]))]
    )
    frame = engine.render_passes(passes).rgba
    assert (frame[:, :8] == RED).all() and (frame[:, 8:] == SKY8).all()


def _ping_pong(texels: np.ndarray, linear: bool) -> list[RenderPass]:
    """a <- texels, b <- a mirrored left-right, a <- b mirrored top-bottom, frame <- a."""
    h, w = texels.shape[:2]
    state: dict[str, object] = (
        {"min_filter": "linear", "mag_filter": "linear", "address_u": "mirror"} if linear else {}
    )
    world = np.eye(4)
    if linear:  # a small rotation and tint so that filtering really mixes texels
        c, s = np.cos(0.2), np.sin(0.2)
        world[:2, :2] = [[c, s], [-s, c]]
    blob = globals_blob(world=world, tint=(0.9, 1.0, 0.8, 1.0)) if linear else None
    mirror_u = quad(-1, -1, 1, 1, 0.5, (1, 0, 0, 1))
    mirror_v = quad(-1, -1, 1, 1, 0.5, (0, 1, 1, 0))
    return [
        RenderPass("a", w, h, CLEAR, [make_draw([FULL], tex(texels))]),
        RenderPass("b", w, h, SKY, [make_draw([mirror_u], rt("a", **state), blob=blob)]),
        RenderPass("a", w, h, SKY, [make_draw([mirror_v], rt("b", **state), blob=blob)]),
        RenderPass("frame", w, h, CLEAR, [make_draw([FULL], rt("a"))]),
    ]


def test_ping_pong_chain_exact_and_bit_identical(engine: VKEngine) -> None:
    rng = np.random.default_rng(5)
    texels = rng.integers(0, 256, (10, 14, 4), dtype=np.uint8)
    # Point sampling at texel centres: two mirrors are a 180 degree turn, exactly.  The
    # third pass re-targets "a" while sampling the "a" of the first (no feedback loop).
    frame = engine.render_passes(_ping_pong(texels, linear=False)).rgba
    assert np.array_equal(frame, texels[::-1, ::-1])
    first = engine.render_passes(_ping_pong(texels, linear=True)).rgba
    second = engine.render_passes(_ping_pong(texels, linear=True)).rgba
    assert np.array_equal(first, second)
    assert len(np.unique(first.reshape(-1, 4), axis=0)) > 100  # filtered, not copied
    assert (first == SKY8).all(axis=2).any()  # the rotation uncovers the clear colour


def test_render_is_the_single_pass_job(engine: VKEngine) -> None:
    draw = make_draw([TOP_LEFT], tex([[RED, GREEN], [BLUE, RED]]), (9, 7))
    draw.clear_color = SKY
    assert np.array_equal(engine.render(draw).rgba, engine.render_passes(single_pass(draw)).rgba)


def test_render_passes_errors(engine: VKEngine) -> None:
    fill = make_draw([FULL], tex([[RED]]))
    use = make_draw([FULL], rt("rt"))
    with pytest.raises(ValueError, match="unknown render target 'rt': no pass makes it"):
        engine.render_passes([RenderPass("frame", 4, 4, CLEAR, [use])])
    with pytest.raises(ValueError, match="unknown render target 'rt': it is first made by pass 1"):
        engine.render_passes(
            [
                RenderPass("other", 4, 4, CLEAR, [use]),
                RenderPass("rt", 4, 4, CLEAR, [fill]),
                RenderPass("frame", 4, 4, CLEAR, [use]),
            ]
        )
    with pytest.raises(ValueError, match="feedback loop"):  # samples itself
        engine.render_passes(
            [RenderPass("rt", 4, 4, CLEAR, [use]), RenderPass("frame", 4, 4, CLEAR, [use])]
        )
    with pytest.raises(ValueError, match="the last pass must target 'frame', not 'rt'"):
        engine.render_passes([RenderPass("rt", 4, 4, CLEAR, [fill])])
    with pytest.raises(ValueError, match="no passes"):
        engine.render_passes([])
    with pytest.raises(ValueError, match="only the last pass may target 'frame'"):
        engine.render_passes(
            [RenderPass("frame", 4, 4, CLEAR, [fill]), RenderPass("frame", 4, 4, CLEAR, [fill])]
        )
    with pytest.raises(ValueError, match="render target 'frame'"):  # not sampleable
        engine.render_passes(
            [
                RenderPass("rt", 4, 4, CLEAR, [fill]),
                RenderPass("frame", 4, 4, CLEAR, [make_draw([FULL], rt("frame"))]),
            ]
        )
    with pytest.raises(ValueError, match="bad size 0x4"):
        engine.render_passes([RenderPass("frame", 0, 4, CLEAR, [fill])])
    # A pass with no draws is just its clear colour; the engine still works after errors.
    frame = engine.render_passes(
        [RenderPass("rt", 4, 4, SKY, []), RenderPass("frame", 4, 4, CLEAR, [use])]
    ).rgba
    assert (frame == SKY8).all()


def test_engine_info(engine: VKEngine) -> None:
    info = engine.open()  # already open: returns the same info
    assert info.engine == "vk"
    assert info.renderer and info.version
    for key in (
        "apiVersion",
        "subPixelPrecisionBits",
        "subTexelPrecisionBits",
        "mipmapPrecisionBits",
        "viewportSubPixelBits",
    ):
        assert key in info.details, key
    assert int(info.details["subPixelPrecisionBits"]) > 0
    assert info.details["apiVersion"].startswith("1.")
    if "llvmpipe" in info.renderer:
        assert "llvm" in info.details and "Mesa" in info.details["driver"]


def test_lifecycle(engine: VKEngine) -> None:
    fresh = VKEngine()
    with pytest.raises(RuntimeError):
        fresh.render(make_draw([FULL], tex([[RED]])))
    fresh.close()  # never opened: harmless
    with pytest.raises(EngineUnavailable, match="no Vulkan device matching"):
        VKEngine(device="no-such-device-anywhere").open()
    assert engine.info is not None
    other = VKEngine(device=engine.info.renderer.split()[0].upper())  # case-insensitive
    other.open()
    frame = other.render(make_draw([FULL], tex([[BLUE]]), (4, 4)))
    assert (frame.rgba == BLUE).all()
    other.close()
    other.close()  # idempotent


def test_no_driver_is_engine_unavailable() -> None:
    # The real loader with no ICD to load: open() must say what to install, not trace back.
    code = (
        "from toolchain.engines.vk import VKEngine\n"
        "from toolchain.engines.base import EngineUnavailable\n"
        "try:\n    VKEngine().open()\nexcept EngineUnavailable as exc:\n    print('EU', exc)\n"
    )
    env = dict(os.environ, VK_DRIVER_FILES="/nonexistent/icd.json")
    env["VK_ICD_FILENAMES"] = env["VK_DRIVER_FILES"]
    out = subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        cwd=Path(__file__).parent.parent,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("EU ") and "mesa-vulkan-drivers" in out.stdout
