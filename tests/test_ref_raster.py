"""Rasteriser, reference models and the ref engine, against analytic answers."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pytest

from toolchain.engines.base import DrawCall, Texture
from toolchain.engines.ref import RefEngine, get_model, rasterize
from toolchain.engines.ref.raster import coverage, to_window

# --- helpers -------------------------------------------------------------------


def _quad_clip(z: float = 0.5) -> np.ndarray:
    # Full screen, counter-clockwise in clip space (+y up).
    return np.array([[-1, -1, z, 1], [1, -1, z, 1], [1, 1, z, 1], [-1, 1, z, 1]], dtype=float)


_QUAD = np.array([[0, 1, 2], [0, 2, 3]])


def _look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    # XNA Matrix.CreateLookAt (right-handed, row vectors).
    z = eye - target
    z = z / np.linalg.norm(z)
    x = np.cross(up, z)
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = x, y, z
    m[3, :3] = [-x @ eye, -y @ eye, -z @ eye]
    return m


def _perspective(fov: float, aspect: float, near: float, far: float) -> np.ndarray:
    # XNA Matrix.CreatePerspectiveFieldOfView (z_ndc in [0, 1]).
    ys = 1.0 / np.tan(fov / 2)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = ys / aspect, ys
    m[2, 2], m[2, 3] = far / (near - far), -1.0
    m[3, 2] = near * far / (near - far)
    return m


def _cube() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    pos: list[np.ndarray] = []
    uv: list[list[int]] = []
    tris: list[list[int]] = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            a, b = [(axis + 1) % 3, (axis + 2) % 3]
            base = len(pos)
            for du, dv in [(0, 0), (1, 0), (1, 1), (0, 1)]:
                p = np.zeros(3)
                p[axis] = sign
                p[a], p[b] = 2 * du - 1, 2 * dv - 1
                pos.append(p)
                uv.append([du, dv])
            tris += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    return np.array(pos), np.array(uv), np.array(tris)


def _lamp_uniforms(aspect: float = 1.0) -> dict[str, Any]:
    eye = np.array([2.4, 2.0, 3.2])
    view = _look_at(eye, np.zeros(3), np.array([0.0, 1.0, 0.0]))
    proj = _perspective(np.pi / 4, aspect, 0.1, 100.0)
    return {
        "world": np.eye(4),
        "viewProjection": view @ proj,
        "worldLightPos": np.array([0.0, 0.2, 0.0]),
        "cameraPos": eye,
        "lightPower": 1.5,
        "lightBrightness": 0.1,
        "lightColor": np.array([1.0, 0.8, 0.5, 1.0]),
        "lampColor": np.array([0.9, 0.6, 0.3, 1.0]),
    }


def _draw(
    reference: str,
    vertices: dict[str, np.ndarray],
    indices: np.ndarray,
    uniforms: dict[str, Any],
    textures: list[Texture],
    size: tuple[int, int],
) -> DrawCall:
    return DrawCall(
        width=size[0],
        height=size[1],
        spirv={},
        glsl={},
        attributes=[],
        vertices={k: v.astype(np.float32) for k, v in vertices.items()},
        indices=indices.astype(np.uint32),
        uniform_block=b"",
        textures=textures,
        clear_color=(0.1, 0.2, 0.3, 1.0),
        reference=reference,
        uniforms=uniforms,
    )


# --- coverage: the top-left rule ------------------------------------------------


@pytest.mark.parametrize("size", [(8, 8), (7, 5), (16, 3)])
def test_full_screen_quad_covers_every_pixel_once(size: tuple[int, int]) -> None:
    w, h = size
    win = to_window(_quad_clip(), w, h)[:, :2]
    count = sum(coverage(win[t], w, h).astype(int) for t in _QUAD)
    np.testing.assert_array_equal(count, 1)
    r = rasterize(_quad_clip(), {}, _QUAD, w, h)
    assert r.coverage.all()
    # On the square the diagonal passes through pixel centres: each has one owner.
    if w == h:
        assert set(r.primitive[np.arange(h), np.arange(w)]) <= {0, 1}


# Vertices on pixel centres (window space, y down); expected masks by (row, col).
_TL = [(0.5, 0.5), (4.5, 0.5), (0.5, 4.5)]  # top edge, left edge, right hypotenuse
_TR = [(4.5, 0.5), (0.5, 0.5), (4.5, 4.5)]  # top edge, right edge, left hypotenuse
_BL = [(0.5, 0.5), (4.5, 4.5), (0.5, 4.5)]  # left edge, bottom edge, right diagonal


@pytest.mark.parametrize(
    ("tri", "expected"),
    [
        (_TL, lambda r, c: r + c <= 3),  # hypotenuse and the x=4.5 vertex excluded
        (_TR, lambda r, c: (r <= c) & (c <= 3)),  # right edge x=4.5 excluded
        (_BL, lambda r, c: (c < r) & (r <= 3)),  # bottom edge and diagonal excluded
    ],
)
def test_top_left_rule_on_pixel_centres(tri: list[tuple[float, float]], expected: Any) -> None:
    rr, cc = np.mgrid[0:6, 0:6]
    want = expected(rr, cc)
    for order in ([0, 1, 2], [2, 1, 0], [1, 2, 0], [0, 2, 1]):  # both windings
        got = coverage(np.array(tri)[order], 6, 6)
        np.testing.assert_array_equal(got, want, err_msg=str(order))


def test_fan_around_a_pixel_centre_covers_once() -> None:
    ring = np.array(
        [(2.5, 8.5), (4.5, 2.5), (8.5, 1.5), (13.5, 3.5), (14.5, 8.5), (12.5, 14.5), (8.5, 15.5)]
    )
    centre = np.array([8.5, 8.5])
    count = np.zeros((17, 17), dtype=int)
    for k in range(len(ring)):
        tri = np.array([centre, ring[k], ring[(k + 1) % len(ring)]])
        if k % 2:
            tri = tri[::-1]  # mixed windings
        count += coverage(tri, 17, 17)
    assert count.max() == 1
    assert count[8, 8] == 1
    # Same polygon fanned from a ring vertex: identical union.
    other = np.zeros((17, 17), dtype=int)
    for k in range(1, len(ring) - 1):
        other += coverage(np.array([ring[0], ring[k], ring[k + 1]]), 17, 17)
    np.testing.assert_array_equal(other, count)


def test_orientation_clip_y_up_is_top_rows() -> None:
    clip = np.array([[-1, 0, 0.5, 1], [1, 0, 0.5, 1], [-1, 1, 0.5, 1], [1, 1, 0.5, 1]], float)
    r = rasterize(clip, {}, np.array([[0, 1, 2], [1, 3, 2]]), 4, 6)
    assert r.coverage[:3].all() and not r.coverage[3:].any()
    # +x is to the right.
    r = rasterize(
        np.array([[0, -1, 0.5, 1], [1, -1, 0.5, 1], [1, 1, 0.5, 1.0]]), {}, [[0, 1, 2]], 4, 4
    )
    assert not r.coverage[:, :2].any() and r.coverage[:, 2:].any()


# --- interpolation and depth ----------------------------------------------------


def test_perspective_correct_interpolation() -> None:
    # Interpolating the clip position itself must reproduce each pixel centre:
    # attributes are linear in clip space, so v.xy / v.w == NDC of the centre.
    clip = np.array([[-2.0, -2.0, 0.5, 2.0], [4.0, -4.0, 2.0, 4.0], [0.0, 0.9, 0.1, 1.0]])
    w, h = 32, 24
    r = rasterize(clip, {"P": clip}, [[0, 1, 2]], w, h, subpixel_bits=None)
    assert r.rows.size > 100
    v = r.varyings["P"]
    x_ndc = (r.cols + 0.5) / w * 2 - 1
    y_ndc = 1 - (r.rows + 0.5) / h * 2
    np.testing.assert_allclose(v[:, 0] / v[:, 3], x_ndc, atol=1e-12)
    np.testing.assert_allclose(v[:, 1] / v[:, 3], y_ndc, atol=1e-12)
    # Depth is z/w interpolated linearly in screen space: z_clip/w_clip.
    np.testing.assert_allclose(r.fragment_depth, v[:, 2] / v[:, 3], atol=1e-12)
    # And screen-linear interpolation would have been visibly wrong.
    win = to_window(clip, w, h)
    lam = np.linalg.solve(
        np.vstack([win[:, :2].T, np.ones(3)]),
        np.vstack([r.cols + 0.5, r.rows + 0.5, np.ones(r.rows.size)]),
    ).T
    assert np.abs(lam @ clip[:, 3] - v[:, 3]).max() > 0.3


def test_near_and_far_clipping_match_homogeneous_solution() -> None:
    proj = _perspective(np.pi / 3, 1.0, 1.0, 10.0)
    view = np.eye(4)
    # Ground plane from behind the camera (w < 0) to beyond the far plane.
    world = np.array([[-3.0, -1.0, -5.0], [3.0, -1.0, -5.0], [0.0, -1.0, 2.0], [0.0, -1.0, -30.0]])
    clip = np.c_[world, np.ones(4)] @ view @ proj
    assert clip[2, 3] < 0 and clip[3, 2] > clip[3, 3]
    tris = np.array([[0, 1, 2], [1, 0, 3]])
    w = h = 40
    r = rasterize(clip, {}, tris, w, h, subpixel_bits=None)
    cols, rows = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    xn, yn = cols / w * 2 - 1, 1 - rows / h * 2
    for t, tri in enumerate(tris):
        c = clip[tri]
        # Point of the triangle's plane seen through each pixel (Olano-Greer).
        m = np.stack(
            [
                np.broadcast_to(c[:, 0], (h, w, 3)) - xn[..., None] * c[:, 3],
                np.broadcast_to(c[:, 1], (h, w, 3)) - yn[..., None] * c[:, 3],
                np.ones((h, w, 3)),
            ],
            axis=-2,
        )
        b = np.linalg.solve(m, np.broadcast_to([0.0, 0.0, 1.0], (h, w, 3))[..., None])[..., 0]
        z, ww = b @ c[:, 2], b @ c[:, 3]
        margin = np.minimum(b.min(axis=-1), np.minimum(z, ww - z) / np.abs(ww))
        inside = margin > 1e-9
        outside = margin < -1e-9
        mine = r.primitive == t
        assert inside.sum() > 50
        assert mine[inside].all() and not mine[outside].any()
        np.testing.assert_allclose(r.barycentric[mine[r.rows, r.cols]], b[mine], atol=1e-9)
    assert (r.depth[r.coverage] >= 0).all() and (r.depth[r.coverage] < 1).all()


def test_depth_less_first_drawn_wins_ties() -> None:
    near, far = _quad_clip(0.25), _quad_clip(0.75)
    both = np.vstack([near, far])
    near_tris, far_tris = _QUAD, _QUAD + 4
    r = rasterize(both, {}, np.vstack([near_tris, far_tris]), 8, 8)
    assert set(np.unique(r.primitive)) == {0, 1}
    r = rasterize(both, {}, np.vstack([far_tris, near_tris]), 8, 8)
    assert set(np.unique(r.primitive)) == {2, 3}
    np.testing.assert_allclose(r.depth, 0.25)
    same = np.vstack([_quad_clip(0.5), _quad_clip(0.5)])
    r = rasterize(same, {}, np.vstack([_QUAD, _QUAD + 4]), 8, 8)
    assert set(np.unique(r.primitive)) == {0, 1}
    # z_ndc == 1 fails LESS against the cleared 1.0.
    r = rasterize(_quad_clip(1.0), {}, _QUAD, 8, 8)
    assert not r.coverage.any() and (r.primitive == -1).all()


def test_degenerate_projection_raises() -> None:
    clip = np.array([[0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.5, 1.0], [0.0, 1.0, 0.5, 1.0]])
    with pytest.raises(ValueError, match="w <= 0"):
        rasterize(clip, {}, [[0, 1, 2]], 4, 4)


# --- models and the engine -----------------------------------------------------


def test_get_model_lists_known_names() -> None:
    with pytest.raises(KeyError, match="fixture_tint.*lamp"):
        get_model("nope")


def test_lamp_pixel_hand_computed() -> None:
    paper = np.array([[0.5, 0.25, 1.0, 1.0]])
    u = {
        "worldLightPos": np.array([0.0, 0.0, 0.0]),
        "lightPower": 2.0,
        "lightBrightness": 0.05,
        "lightColor": np.array([1.0, 0.5, 0.25, 1.0]),
        "lampColor": np.array([0.2, 0.4, 0.6, 1.0]),
    }
    varyings = {
        "TEXCOORD0": np.array([[0.3, 0.7]]),
        "TEXCOORD1": np.array([[1.0, 2.0, 2.0]]),  # |delta| = 3, pow 2 -> 9, * .05 = .45
        "TEXCOORD2": np.array([[0.0, 0.0, 2.0]]),  # unnormalised: dot = 4/3
    }
    seen = []

    def sample(name: str, uv: np.ndarray) -> np.ndarray:
        seen.append((name, uv.copy()))
        return paper

    out = get_model("lamp").pixel(varyings, u, sample)
    # 4/3 * 0.55 * paper * lightColor + 0.5 * lampColor * paper
    np.testing.assert_allclose(out, [[5 / 12, 17 / 120, 29 / 60, 37 / 30]], rtol=1e-14)
    assert seen[0][0] == "smp0"
    np.testing.assert_array_equal(seen[0][1], [[0.3, 0.7]])


def test_lamp_vertex() -> None:
    u = _lamp_uniforms()
    u["world"] = np.diag([2.0, 2.0, 2.0, 2.0])  # w = 2, divided back out
    pos = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    clip, v = get_model("lamp").vertex({"POSITION0": pos, "TEXCOORD0": np.zeros((2, 2))}, u)
    np.testing.assert_allclose(v["TEXCOORD1"], pos)
    np.testing.assert_allclose(clip, np.c_[pos, np.ones(2)] @ u["viewProjection"])
    d = u["cameraPos"] - pos
    np.testing.assert_allclose(v["TEXCOORD2"], d / np.linalg.norm(d, axis=1, keepdims=True))


def test_engine_fixture_tint() -> None:
    rgba = np.zeros((2, 2, 4), dtype=np.uint8)
    rgba[..., 0] = [[255, 0], [0, 255]]
    rgba[..., 3] = 255
    tex = Texture("smp0", 1, rgba, min_filter="point", mag_filter="point")
    # Quad covering the left half; world scales x by 0.5 and shifts left.
    world = np.diag([0.5, 1.0, 1.0, 1.0])
    world[3, 0] = -0.5
    verts = {
        "POSITION0": np.array([[-1, -1, 0.5], [1, -1, 0.5], [1, 1, 0.5], [-1, 1, 0.5]], float),
        "TEXCOORD0": np.array([[0, 1], [1, 1], [1, 0], [0, 0]], float),
    }
    u = {
        "world": world,
        "viewProjection": np.eye(4),
        "tint": np.array([1.0, 0.5, 0.5, 1.0]),
        "gain": 2.0,
    }
    engine = RefEngine()
    info = engine.open()
    assert info.engine == "ref" and info.version == np.__version__
    frame = engine.render(_draw("fixture_tint", verts, _QUAD, u, [tex], (8, 4)))
    engine.close()
    assert frame.rgba.shape == (4, 8, 4) and frame.rgba.dtype == np.float64
    assert frame.coverage is not None and frame.primitive is not None
    assert frame.coverage[:, :4].all() and not frame.coverage[:, 4:].any()
    assert frame.primitive.dtype == np.int32 and (frame.primitive[:, 4:] == -1).all()
    np.testing.assert_array_equal(
        frame.rgba[:, 4:], np.broadcast_to([0.1, 0.2, 0.3, 1.0], (4, 4, 4))
    )
    # Top-left texel (v = 0 at the top row) is red: 1 * 1 * 2 = 2, unclamped.
    np.testing.assert_allclose(frame.rgba[0, 0], [2.0, 0.0, 0.0, 2.0])
    np.testing.assert_allclose(frame.rgba[0, 3], [0.0, 0.0, 0.0, 2.0])
    np.testing.assert_allclose(frame.rgba[3, 3], [2.0, 0.0, 0.0, 2.0])


def test_cube_render_is_fast() -> None:
    from toolchain.scenes.paper import paper_texture

    pos, uv, tris = _cube()
    tex = Texture("smp0", 1, paper_texture(64))
    draw = _draw(
        "lamp", {"POSITION0": pos, "TEXCOORD0": uv}, tris, _lamp_uniforms(), [tex], (1024, 1024)
    )
    engine = RefEngine()
    engine.open()
    start = time.perf_counter()
    frame = engine.render(draw)
    elapsed = time.perf_counter() - start
    assert frame.coverage is not None
    assert 0.3 < frame.coverage.mean() < 0.7  # about half the screen
    assert np.isfinite(frame.rgba).all()
    assert elapsed < 3.0  # typically ~0.3 s; generous against a loaded machine
