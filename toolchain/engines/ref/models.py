# Spec: HLSL Shader Model 2.0 semantics (row-vector ``mul(v, M)``, ``saturate``,
# ``pow``, ``normalize``, ``tex2D``), evaluated in float64, term by term.
"""Reference models: NumPy ports of the HLSL effects, the ground truth.

A model is a class with two methods::

    vertex(inputs, u) -> (clip (N, 4), varyings {semantic: (N, k)})
    pixel(varyings, u, sample) -> (P, 4)

``inputs`` are the vertex streams by semantic ("POSITION0", "TEXCOORD0"),
float64.  ``u`` are the uniforms by HLSL parameter name, matrices exactly as
HLSL sees them (so ``mul(v, M)`` is ``v @ M``).  ``sample(sampler_name, uv)``
is ``tex2D``.  Varyings are named by their HLSL semantic so they line up with
the translated shaders.  The pixel output is not clamped: the engine reports
the float64 value and the comparison clamps.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Protocol, TypeVar

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
Sampler = Callable[[str, FloatArray], FloatArray]


class ReferenceModel(Protocol):
    def vertex(
        self, inputs: Mapping[str, FloatArray], u: Mapping[str, Any]
    ) -> tuple[FloatArray, dict[str, FloatArray]]: ...

    def pixel(
        self, varyings: Mapping[str, FloatArray], u: Mapping[str, Any], sample: Sampler
    ) -> FloatArray: ...


ModelFactory = Callable[[], ReferenceModel]
F = TypeVar("F", bound=ModelFactory)

_REGISTRY: dict[str, ModelFactory] = {}


def register(name: str) -> Callable[[F], F]:
    """Class decorator: make the model available as ``get_model(name)``."""

    def decorate(cls: F) -> F:
        if name in _REGISTRY:
            raise ValueError(f"reference model {name!r} is already registered")
        _REGISTRY[name] = cls
        return cls

    return decorate


def known_models() -> list[str]:
    return sorted(_REGISTRY)


def get_model(name: str) -> ReferenceModel:
    """A fresh instance of the model registered as ``name``."""
    try:
        factory = _REGISTRY[name]
    except KeyError:
        raise KeyError(
            f"no reference model {name!r}; known: {', '.join(known_models()) or '(none)'}"
        ) from None
    return factory()


# --- helpers: HLSL intrinsics over rows of vectors ------------------------------


def uniform(u: Mapping[str, Any], name: str, size: int | None = None) -> FloatArray:
    """A uniform as float64; ``size`` takes the first components (float3 from a
    float4 register, as HLSL does when a float4 is given for a float3)."""
    try:
        value = np.asarray(u[name], dtype=np.float64)
    except KeyError:
        raise KeyError(f"uniform {name!r} missing; given: {', '.join(sorted(u))}") from None
    if size is not None:
        value = value.reshape(-1)[:size]
    return value


def scalar(u: Mapping[str, Any], name: str) -> float:
    return float(uniform(u, name).reshape(-1)[0])


def matrix(u: Mapping[str, Any], name: str) -> FloatArray:
    m = uniform(u, name)
    if m.shape != (4, 4):
        raise ValueError(f"uniform {name!r} must be a 4x4 matrix, got {m.shape}")
    return m


def homogeneous(p: FloatArray) -> FloatArray:
    """``float4(p, 1)`` for rows of float3."""
    return np.concatenate([p[:, :3], np.ones((p.shape[0], 1))], axis=1)


def length(v: FloatArray) -> FloatArray:
    result: FloatArray = np.sqrt(np.sum(v * v, axis=1, keepdims=True))
    return result


def normalize(v: FloatArray) -> FloatArray:
    # HLSL normalize(v) = v * rsqrt(dot(v, v)): NaN for a zero vector, as here.
    with np.errstate(divide="ignore", invalid="ignore"):
        result: FloatArray = v / length(v)
    return result


def dot(a: FloatArray, b: FloatArray) -> FloatArray:
    result: FloatArray = np.sum(a * b, axis=1, keepdims=True)
    return result


def saturate(x: FloatArray) -> FloatArray:
    return np.clip(x, 0.0, 1.0)


def by_semantic(v: Mapping[str, FloatArray], semantic: str) -> FloatArray:
    try:
        return v[semantic]
    except KeyError:
        raise KeyError(f"input {semantic!r} missing; given: {', '.join(sorted(v))}") from None


# --- models ---------------------------------------------------------------------


@register("fixture_tint")
class FixtureTint:
    """tests/data/engine_fixture: vert.hlsl / frag.hlsl."""

    def vertex(
        self, inputs: Mapping[str, FloatArray], u: Mapping[str, Any]
    ) -> tuple[FloatArray, dict[str, FloatArray]]:
        # float4 wp = mul(float4(a_POSITION0, 1), world);
        wp = homogeneous(by_semantic(inputs, "POSITION0")) @ matrix(u, "world")
        # lantern_position = mul(wp, viewProjection);
        clip = wp @ matrix(u, "viewProjection")
        return (
            clip,
            {
                "TEXCOORD0": by_semantic(inputs, "TEXCOORD0")[:, :2],  # v_TEXCOORD0 = a_TEXCOORD0
                "TEXCOORD1": wp[:, :3],  # v_TEXCOORD1 = wp.xyz
            },
        )

    def pixel(
        self, varyings: Mapping[str, FloatArray], u: Mapping[str, Any], sample: Sampler
    ) -> FloatArray:
        # o_COLOR0 = tex2D(smp0, v_TEXCOORD0) * tint * gain + float4(frac(...) * 0.0, 0);
        # the last term is zero for finite inputs and is left out.
        tex = sample("smp0", by_semantic(varyings, "TEXCOORD0")[:, :2])
        return tex * uniform(u, "tint", 4)[None, :] * scalar(u, "gain")


@register("lamp")
class Lamp:
    """The canonical paper lantern (SM2.0 effect), ported term by term."""

    # sampler smp0 = sampler_state { MinFilter = Linear; MagFilter = Linear;
    #                                MipFilter = None; AddressU = Wrap; AddressV = Wrap; };
    samplers = {
        "smp0": {
            "min_filter": "linear",
            "mag_filter": "linear",
            "mip_filter": "none",
            "address_u": "wrap",
            "address_v": "wrap",
        }
    }

    def vertex(
        self, inputs: Mapping[str, FloatArray], u: Mapping[str, Any]
    ) -> tuple[FloatArray, dict[str, FloatArray]]:
        # float4 worldPos = mul(float4(input.Pos, 1), world);
        world_pos = homogeneous(by_semantic(inputs, "POSITION0")) @ matrix(u, "world")
        # worldPos = worldPos / worldPos.w;
        world_pos = world_pos / world_pos[:, 3:4]
        # output.ViewDir = normalize(cameraPos - worldPos.xyz);
        view_dir = normalize(uniform(u, "cameraPos", 3)[None, :] - world_pos[:, :3])
        # output.Position = mul(worldPos, viewProjection);
        clip = world_pos @ matrix(u, "viewProjection")
        return (
            clip,
            {
                "TEXCOORD0": by_semantic(inputs, "TEXCOORD0")[:, :2],  # output.TexCoord
                "TEXCOORD1": world_pos[:, :3],  # output.WorldPos (only .xyz is read)
                "TEXCOORD2": view_dir,  # output.ViewDir
            },
        )

    def pixel(
        self, varyings: Mapping[str, FloatArray], u: Mapping[str, Any], sample: Sampler
    ) -> FloatArray:
        world_pos = by_semantic(varyings, "TEXCOORD1")[:, :3]
        # Interpolated and deliberately NOT renormalised, as in the HLSL.
        view_dir = by_semantic(varyings, "TEXCOORD2")[:, :3]
        tex_coord = by_semantic(varyings, "TEXCOORD0")[:, :2]
        # float3 lightDelta = input.WorldPos.xyz - worldLightPos;
        light_delta = world_pos - uniform(u, "worldLightPos", 3)[None, :]
        # float lightIntensity =
        #     1 - (saturate(pow(length(lightDelta), lightPower) * lightBrightness));
        # (pow(0, p) = 0 for p > 0 in both HLSL's exp2(p*log2(x)) and numpy)
        light_intensity = 1.0 - saturate(
            np.power(length(light_delta), scalar(u, "lightPower")) * scalar(u, "lightBrightness")
        )
        # float3 worldLightDir = normalize(lightDelta);
        world_light_dir = normalize(light_delta)
        # float4 paper = tex2D(smp0, input.TexCoord);
        paper = sample("smp0", tex_coord)
        light_color = uniform(u, "lightColor", 4)[None, :]
        lamp_color = uniform(u, "lampColor", 4)[None, :]
        # float4 color = (dot(input.ViewDir, worldLightDir) * lightIntensity * paper * lightColor)
        #              + (.5 * lampColor) * paper;
        lit = dot(view_dir, world_light_dir) * light_intensity * paper * light_color
        glow = (0.5 * lamp_color) * paper
        result: FloatArray = lit + glow
        return result
