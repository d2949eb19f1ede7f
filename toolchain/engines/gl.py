"""The ``gl`` engine: renders a DrawCall with OpenGL through moderngl on Mesa.

GL-specific conventions (see base.py for the shared contract):

* Readback flip.  glReadPixels returns the bottom row first (window y grows
  upwards), so the image is flipped once after readback; ``Frame.rgba`` row 0
  is then clip-space y = +1, as the contract demands.  Nothing else flips.
* Texture rows.  ``Texture.rgba`` is uploaded as-is: GL puts the first row
  of client memory at t = 0, which is D3D's v = 0, i.e. row 0 = top.  The
  readback flip above and this are independent, so no flip happens here.
* Depth.  D3D clip-space z is in [0, w]; GL's is [-w, w].  spirv-cross's
  ``--fixup-clipspace`` already appends ``gl_Position.z = 2z - w`` to the
  vertex shader, so this engine does no remap: it uses GL's default depth
  range [0, 1], which turns the remapped z back into the D3D depth value.
* Profiles.  Dialect "330" (and any GLSL >= 140) runs on a core 3.3+
  context, "120" (GLSL < 140) on a compatibility context, as real drivers
  that ship such shaders would.  Both contexts are made at ``open()``.
* Contexts.  This module only draws; the contexts come from
  :mod:`toolchain.engines.osmesa` (``context="osmesa"``: ctypes, no glcontext
  backend exists) and :mod:`toolchain.engines.egl` (``"egl"``: glcontext's EGL
  backend, what ``moderngl`` ``backend="egl"`` runs, for the core profile and
  a small ctypes EGL context for the compatibility profile, because
  glcontext only ever asks EGL for core profiles).  ``"auto"`` prefers
  OSMesa and falls back to EGL, recording why in ``details["context_reason"]``.
  Every GL call happens between make-current and release (``with ctx:``):
  OSMesa and Mesa's EGL share one libglapi "current context" slot.
* Multi-pass jobs (``render_passes``; the contract is base.py's).  A job
  runs in one context, so all its draws must need the same profile (330 and
  450 may mix; 330 and 120 may not: the two contexts share no objects).  A
  pass's depth buffer is a DEPTH_COMPONENT24 renderbuffer; a render texture
  is a ``ctx.texture`` and the "frame" target an RGBA8 renderbuffer that is
  read back.  Every draw samples through sampler objects of its own, so one
  render texture can be sampled with different filter/address settings by
  different draws.
* Render-texture orientation.  GL's window origin is the bottom-left
  corner: drawn normally, clip y = +1 lands in the texture's last row,
  i.e. at t = 1, so sampling it at D3D's v = 0 would fetch the bottom of the
  picture (upside down relative to D3D and to the Vulkan engine).  The
  frame pass hides this with its readback flip; a render texture is never
  read back, so the flip must happen while drawing.  Render-texture passes
  therefore run under ``glClipControl(GL_UPPER_LEFT, GL_NEGATIVE_ONE_TO_ONE)``
  (GL 4.5 / ARB_clip_control): the window-space y mapping is mirrored, clip
  y = +1 goes to row 0 (t = 0 = v 0) and the shaders stay untouched; the
  depth mode is GL's default, so the z fix-up above still holds.  The frame
  pass restores ``GL_LOWER_LEFT`` (and keeps readback + flip), and the state
  is put back to ``GL_LOWER_LEFT`` after every job, failed ones included.
  Side effects of UPPER_LEFT: the y flip would reverse the winding, but
  glClipControl negates the polygon-area sign with it, so front faces stay
  the picture's (``base.CULL_MAPPING``); and ``gl_FragCoord.y`` counts from
  the top in render-texture passes (as D3D's VPOS does) but from the bottom
  in the frame pass.  When clip control is missing, jobs with a
  render-texture pass raise RuntimeError (single-pass jobs still run).
  ``GLEngine(render_target_origin="lower_left")`` skips clip control on
  purpose: render textures come out upside down, the translation bug the
  validator's own tests must be able to catch.  The default is correct.
  (An even number of render-texture hops cancels that flip out, so a test
  of it needs an odd number.)  ``EngineInfo.details`` records
  ``clip_control_core``/``clip_control_compat`` and ``render_target_origin``.
* Texture kinds (base.py).  "2d" is ``ctx.texture``, "cube" ``ctx.texture_cube``
  (the six faces uploaded in ``rgba`` order, which is GL's
  ``GL_TEXTURE_CUBE_MAP_POSITIVE_X + i`` order, each face row 0 first = t 0),
  "3d" ``ctx.texture3d`` (slice 0 first = r 0).  moderngl has no 1-D textures,
  and the GLSL declares ``sampler1D``, which only a ``GL_TEXTURE_1D`` completes,
  so "1d" is made with raw GL calls (glTexImage1D, RGBA8, one level) and bound
  to its unit's ``GL_TEXTURE_1D`` target.  Every kind is sampled through the
  draw's sampler object (filters, WRAP_S/T/R from address_u/v/w, border).
  A texture whose kind differs from its sampler uniform's type (sampler2D,
  samplerCube, ...) is a ValueError before the draw.
  ``GL_TEXTURE_CUBE_MAP_SEAMLESS`` is enabled for every pass: Vulkan's cube
  sampling is seamless (and the reference models that), GL's is not by default
  (moderngl 5.x happens to enable it when it makes a context; the engine does
  not rely on that).
* Render state (``DrawCall.state``, base.py) is set before each draw:
  GL_BLEND with glBlendFuncSeparate / glBlendEquationSeparate and
  glBlendColor (raw: moderngl has no blend colour), the framebuffer's colour
  and depth masks, GL_DEPTH_TEST with glDepthFunc, and GL_CULL_FACE with
  glFrontFace(GL_CW) and glCullFace as ``base.CULL_MAPPING`` derives.  Each
  pass starts from the contract's default again (its clear needs both masks on).
* Integer vertex inputs.  ``in ivec4``/``uvec4`` (HLSL ``int4 : BLENDINDICES``)
  must be fed with glVertexAttribIPointer and integer data; moderngl picks the
  I-pointer from the attribute's type but takes the component type from the
  buffer format, so a float stream given as ``"4f"`` made it call
  glVertexAttribIPointer(GL_FLOAT): GL_INVALID_ENUM at the draw.  Such
  streams are converted here to int32/uint32 (truncation toward zero, as the
  HLSL float -> int conversion and the reference do; NaN -> 0; clamped to the
  type's range) and given as ``"Ni"``/``"Nu"``.  GLSL 120 has only float
  attributes, so nothing changes there.
* OpenGL ES (``GLESEngine``, engine name "gles").  Dialects "300es" and "100es"
  run on one OpenGL ES 3.0+ context (``egl.EGLESContext``: EGL_OPENGL_ES_API;
  Mesa's llvmpipe gives ES 3.2), drawn by exactly this module's code: same y
  flip, RGBA8 targets, DEPTH_COMPONENT24, render states.  What differs: "300es"
  binds ``Globals`` as a std140 block like "330"; "100es" (``--flatten-ubo``)
  uploads ``uniform vec4 Globals[N]`` like "120" and binds attributes by name.
  Render textures use ``glClipControlEXT`` (GL_EXT_clip_control, same enums
  and semantics as glClipControl; Mesa's GLES has it).  ES cube maps are always
  seamless (no GL_TEXTURE_CUBE_MAP_SEAMLESS enum), and ES has no 1-D textures
  (a "1d" Texture is a ValueError).  OSMesa cannot make ES contexts, so GLES is
  EGL only.
"""

from __future__ import annotations

import ctypes
import re
from dataclasses import dataclass
from typing import Any, Literal, Protocol

import moderngl
import numpy as np

from toolchain.compile.conventions import UPPER_LEFT_UNIFORM
from toolchain.engines import mips
from toolchain.engines.base import (
    CULL_MAPPING,
    FRAME,
    DrawCall,
    EngineInfo,
    EngineUnavailable,
    Frame,
    RenderPass,
    RenderState,
    Texture,
    check_passes,
    integer_stream,
    single_pass,
    texture_shape,
)

Profile = Literal["core", "compat", "es"]
Origin = Literal["upper_left", "lower_left"]

GL_NO_ERROR = "GL_NO_ERROR"

# Raw GL enums for state moderngl does not expose.
GL_DITHER = 0x0BD0
GL_DEPTH_TEST = 0x0B71
GL_BLEND = 0x0BE2
GL_CULL_FACE = 0x0B44
GL_COLOR_BUFFER_BIT = 0x4000
GL_DEPTH_BUFFER_BIT = 0x0100
GL_TEXTURE_MAG_FILTER = 0x2800
GL_TEXTURE_MIN_FILTER = 0x2801
GL_TEXTURE_WRAP_S = 0x2802
GL_TEXTURE_WRAP_T = 0x2803
GL_TEXTURE_BORDER_COLOR = 0x1004
GL_NEAREST = 0x2600
GL_LINEAR = 0x2601
GL_REPEAT = 0x2901
GL_CLAMP_TO_EDGE = 0x812F
GL_CLAMP_TO_BORDER = 0x812D
GL_MIRRORED_REPEAT = 0x8370
GL_FRAMEBUFFER = 0x8D40
GL_DEPTH_ATTACHMENT = 0x8D00
GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE = 0x8216
GL_LOWER_LEFT = 0x8CA1
GL_UPPER_LEFT = 0x8CA2
GL_NEGATIVE_ONE_TO_ONE = 0x935E
GL_TEXTURE_WRAP_R = 0x8072
GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F
GL_TEXTURE_1D = 0x0DE0
GL_TEXTURE0 = 0x84C0
GL_TEXTURE_BASE_LEVEL = 0x813C
GL_TEXTURE_2D = 0x0DE1
GL_TEXTURE_MIN_LOD = 0x813A
GL_TEXTURE_MAX_LOD = 0x813B
GL_TEXTURE_LOD_BIAS = 0x8501
GL_NEAREST_MIPMAP_NEAREST = 0x2700
GL_LINEAR_MIPMAP_NEAREST = 0x2701
GL_NEAREST_MIPMAP_LINEAR = 0x2702
GL_LINEAR_MIPMAP_LINEAR = 0x2703
GL_TEXTURE_MAX_LEVEL = 0x813D
GL_RGBA = 0x1908
GL_RGBA8 = 0x8058
GL_UNSIGNED_BYTE = 0x1401
GL_UNPACK_ALIGNMENT = 0x0CF5
GL_PIXEL_UNPACK_BUFFER = 0x88EC
GL_PIXEL_PACK_BUFFER = 0x88EB
GL_PACK_ALIGNMENT = 0x0D05
GL_INT = 0x1404
GL_UNSIGNED_INT = 0x1405
# Blending (RenderState names -> GL enums).
_GL_BLEND_FACTORS = {
    "zero": 0x0000,
    "one": 0x0001,
    "src_color": 0x0300,
    "inv_src_color": 0x0301,
    "src_alpha": 0x0302,
    "inv_src_alpha": 0x0303,
    "dest_alpha": 0x0304,
    "inv_dest_alpha": 0x0305,
    "dest_color": 0x0306,
    "inv_dest_color": 0x0307,
    "src_alpha_sat": 0x0308,  # GL_SRC_ALPHA_SATURATE
    "blend_factor": 0x8001,  # GL_CONSTANT_COLOR
    "inv_blend_factor": 0x8002,  # GL_ONE_MINUS_CONSTANT_COLOR
}
_GL_BLEND_OPS = {
    "add": 0x8006,  # GL_FUNC_ADD
    "subtract": 0x800A,
    "rev_subtract": 0x800B,
    "min": 0x8007,
    "max": 0x8008,
}
# moderngl's depth_func strings.
_GL_DEPTH_FUNCS = {
    "never": "0",
    "less": "<",
    "equal": "==",
    "less_equal": "<=",
    "greater": ">",
    "not_equal": "!=",
    "greater_equal": ">=",
    "always": "1",
}
# Sampler uniform types -> the Texture.kind they take (others are not checked).
_SAMPLER_KINDS = {
    0x8B5D: "1d",  # GL_SAMPLER_1D
    0x8B5E: "2d",  # GL_SAMPLER_2D
    0x8B5F: "3d",  # GL_SAMPLER_3D
    0x8B60: "cube",  # GL_SAMPLER_CUBE
    0x8B61: "1d",  # GL_SAMPLER_1D_SHADOW
    0x8B62: "2d",  # GL_SAMPLER_2D_SHADOW
    0x8DC5: "cube",  # GL_SAMPLER_CUBE_SHADOW
}

_FILTERS = {"point": GL_NEAREST, "linear": GL_LINEAR}
# (min filter, mip filter) -> GL_TEXTURE_MIN_FILTER for a texture with a mip
# chain (engines/mips.py); mip "none" is the plain filter on a one-level texture.
_MIP_FILTERS = {
    ("point", "point"): GL_NEAREST_MIPMAP_NEAREST,
    ("linear", "point"): GL_LINEAR_MIPMAP_NEAREST,
    ("point", "linear"): GL_NEAREST_MIPMAP_LINEAR,
    ("linear", "linear"): GL_LINEAR_MIPMAP_LINEAR,
}
_ADDRESS = {
    "wrap": GL_REPEAT,
    "clamp": GL_CLAMP_TO_EDGE,
    "mirror": GL_MIRRORED_REPEAT,
    "border": GL_CLAMP_TO_BORDER,
}

# moderngl wants GL 3.3 entry points (VAOs, UBOs, sampler objects) in both profiles;
# OpenGL ES 3.0 has them all.
_GL_MAJOR, _GL_MINOR = 3, 3
_ES_MAJOR, _ES_MINOR = 3, 0


class Loader(Protocol):
    """What moderngl's ``create_context(context=...)`` needs from a context provider."""

    def load_opengl_function(self, name: str) -> int: ...

    def release(self) -> None: ...

    def __enter__(self) -> Any: ...

    def __exit__(self, *args: Any) -> Any: ...


def profile_for_dialect(dialect: str) -> Profile:
    """GLSL ES ("300es", "100es") runs on an ES context; GLSL < 140 needs the
    compatibility profile; everything newer runs on core."""
    digits = re.fullmatch(r"(\d+)(es)?", dialect)
    if digits is None:
        raise ValueError(f"not a GLSL version: {dialect!r}")
    if digits.group(2):
        return "es"
    return "compat" if int(digits.group(1)) < 140 else "core"


def explicit_locations(dialect: str) -> bool:
    """Whether the dialect's vertex inputs carry ``layout(location = N)`` (GLSL 330+,
    ES 300+); older ones are bound by name."""
    digits = re.match(r"\d+", dialect)
    return digits is not None and int(digits.group()) >= (300 if dialect.endswith("es") else 330)


def parse_mesa_version(version: str) -> str:
    """'4.5 (Core Profile) Mesa 22.3.6' -> '22.3.6' ('' when not Mesa)."""
    found = re.search(r"Mesa (\d+\.\d+(?:\.\d+)?(?:-\w+)?)", version)
    return found.group(1) if found else ""


def parse_llvm_version(renderer: str) -> str:
    """'llvmpipe (LLVM 15.0.6, 256 bits)' -> '15.0.6' ('' when absent)."""
    found = re.search(r"LLVM (\d+(?:\.\d+)*)", renderer)
    return found.group(1) if found else ""


_int = ctypes.c_int32
_uint = ctypes.c_uint32


# -- raw GL entry points moderngl lacks ------------------------------------


class _RawGL:
    """The few GL functions called directly (mirrored wrap, border colour, dither,
    clip control).  ``clip_control`` is None where the context lacks it."""

    def enable_only(self, ctx: Any, flags: int) -> None:
        """``ctx.enable_only(flags)`` for DEPTH_TEST, BLEND and CULL_FACE.  On ES it
        is done raw: moderngl's also toggles GL_PROGRAM_POINT_SIZE, which ES lacks
        (GL_INVALID_ENUM)."""
        if not self.es:
            ctx.enable_only(flags)
            return
        for flag, cap in (
            (moderngl.DEPTH_TEST, GL_DEPTH_TEST),
            (moderngl.BLEND, GL_BLEND),
            (moderngl.CULL_FACE, GL_CULL_FACE),
        ):
            (self.enable if flags & flag else self.disable)(cap)

    def clear(self, fbo: Any, rgba: tuple[float, float, float, float], depth: float) -> None:
        """``fbo.clear(*rgba, depth=depth)`` of the bound ``fbo``.  On ES it is done
        raw: moderngl's calls glClearDepth, which ES lacks (it has glClearDepthf)."""
        if not self.es:
            fbo.clear(*rgba, depth=depth)
            return
        self.clear_color(*(float(v) for v in rgba))
        self.clear_depthf(float(depth))
        self.clear_buffers(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)

    def read(self, fbo: Any, width: int, height: int) -> bytes:
        """The bound ``fbo``'s RGBA8 pixels, bottom row first (``fbo.read``).  On ES
        it is done raw: moderngl's read calls a desktop-only function there."""
        if not self.es:
            return bytes(fbo.read(components=4, alignment=1, dtype="f1"))
        self.bind_buffer(GL_PIXEL_PACK_BUFFER, 0)
        self.pixel_storei(GL_PACK_ALIGNMENT, 1)
        out = ctypes.create_string_buffer(width * height * 4)
        self.read_pixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, out)
        return out.raw

    def __init__(self, loader: Loader, clip_control: str | None, es: bool = False) -> None:
        def fn(name: str, restype: Any, *argtypes: Any) -> Any:
            address = loader.load_opengl_function(name)
            if not address:
                raise EngineUnavailable(f"GL entry point {name} not found")
            return ctypes.CFUNCTYPE(restype, *argtypes)(address)

        # GetProcAddress hands out stubs for anything, so the version or the
        # extension decides, not the address.
        # ``clip_control`` names glClipControl or ES's glClipControlEXT.
        self.clip_control: Any = (
            fn(clip_control, None, _uint, _uint) if clip_control is not None else None
        )

        self.blend_color = fn("glBlendColor", None, *(ctypes.c_float,) * 4)
        # moderngl applies a framebuffer's masks only when it binds it.
        self.color_mask = fn("glColorMask", None, *(ctypes.c_ubyte,) * 4)
        self.depth_mask = fn("glDepthMask", None, ctypes.c_ubyte)
        self.disable = fn("glDisable", None, _uint)
        self.enable = fn("glEnable", None, _uint)
        self.es = es
        self.clear_color = fn("glClearColor", None, *(ctypes.c_float,) * 4)
        self.clear_depthf = fn("glClearDepthf", None, ctypes.c_float)
        self.clear_buffers = fn("glClear", None, _uint)
        self.read_pixels = fn(
            "glReadPixels", None, _int, _int, _int, _int, _uint, _uint, ctypes.c_void_p
        )
        # 1-D textures (moderngl has none).
        self.gen_textures = fn("glGenTextures", None, _int, ctypes.POINTER(_uint))
        self.delete_textures = fn("glDeleteTextures", None, _int, ctypes.POINTER(_uint))
        self.bind_texture = fn("glBindTexture", None, _uint, _uint)
        self.active_texture = fn("glActiveTexture", None, _uint)
        self.bind_buffer = fn("glBindBuffer", None, _uint, _uint)
        self.pixel_storei = fn("glPixelStorei", None, _uint, _int)
        self.tex_parameteri = fn("glTexParameteri", None, _uint, _uint, _int)
        # OpenGL ES has no 1-D textures.
        self.tex_image_1d: Any = (
            None
            if es
            else fn(
                "glTexImage1D", None, _uint, _int, _int, _int, _int, _uint, _uint, ctypes.c_void_p
            )
        )
        self.tex_image_2d = fn(
            "glTexImage2D", None, _uint, _int, _int, _int, _int, _int, _uint, _uint, ctypes.c_void_p
        )
        self.sampler_parameteri = fn("glSamplerParameteri", None, _uint, _uint, _int)
        self.sampler_parameterfv = fn(
            "glSamplerParameterfv", None, _uint, _uint, ctypes.POINTER(ctypes.c_float)
        )
        self.get_framebuffer_attachment_parameteriv = fn(
            "glGetFramebufferAttachmentParameteriv", None, _uint, _uint, _uint, ctypes.POINTER(_int)
        )


@dataclass
class _Context:
    profile: Profile
    loader: Loader
    mgl: Any  # moderngl.Context
    raw: _RawGL
    # A 1x1 framebuffer that lives as long as the context.  moderngl rebinds
    # "the current framebuffer" after creating another; if that one had been
    # deleted, core profiles raise GL_INVALID_OPERATION.  So every render
    # binds this one again before deleting its own.
    home: Any = None

    def release(self) -> None:
        # moderngl's release calls loader.release(), which destroys the GL
        # context (glcontext's is not idempotent, so it is not called again).
        # moderngl deletes its own objects first, so the context must be current.
        with self.loader:
            self.mgl.release()


def _make_loader(kind: Literal["osmesa", "egl"], profile: Profile) -> Loader:
    if profile == "es":
        if kind != "egl":
            raise EngineUnavailable("OpenGL ES contexts come from EGL only (OSMesa has none)")
        from toolchain.engines import egl

        return egl.EGLESContext(_ES_MAJOR, _ES_MINOR)
    if kind == "osmesa":
        from toolchain.engines.osmesa import OSMesaContext

        return OSMesaContext(profile, _GL_MAJOR, _GL_MINOR)
    from toolchain.engines import egl

    if profile == "compat":
        return egl.EGLCompatContext(_GL_MAJOR, _GL_MINOR)
    loader: Loader = egl.core_context(_GL_MAJOR, _GL_MINOR)
    return loader


def _open_context(kind: Literal["osmesa", "egl"], profile: Profile) -> _Context:
    loader = _make_loader(kind, profile)
    try:
        # The stub types **settings as dicts; moderngl really forwards a loader object.
        create: Any = moderngl.create_context
        es = profile == "es"
        major, minor = (_ES_MAJOR, _ES_MINOR) if es else (_GL_MAJOR, _GL_MINOR)
        with loader:
            ctx = create(require=major * 100 + minor * 10, standalone=True, context=loader)
            if es:
                # moderngl sets desktop-only state when it makes a context
                # (GL_INVALID_ENUM on ES); drain those errors.
                _drain_errors(ctx)
            home = ctx.simple_framebuffer((1, 1), components=4)
            home.use()
            clip_control: str | None = None
            if es:
                clip_control = (
                    "glClipControlEXT" if "GL_EXT_clip_control" in ctx.extensions else None
                )
            elif ctx.version_code >= 450 or "GL_ARB_clip_control" in ctx.extensions:
                clip_control = "glClipControl"
            raw = _RawGL(loader, clip_control, es)
        return _Context(profile, loader, ctx, raw, home)
    except EngineUnavailable:
        loader.release()
        raise
    except Exception as exc:
        loader.release()
        raise EngineUnavailable(
            f"moderngl could not use the {kind} {profile} context: {exc}"
        ) from exc


class GLEngine:
    """OpenGL engine on Mesa.  ``context`` is "osmesa", "egl" or "auto".

    ``render_target_origin`` is "upper_left" (the default and the contract:
    render textures drawn under glClipControl(GL_UPPER_LEFT), row 0 = top) or
    "lower_left" (no clip control: render textures upside down, on purpose,
    so that tests can prove the validator catches the bug).
    """

    name = "gl"
    # The contexts open() makes, and how the dialects map onto them (for the report).
    profiles: tuple[Profile, ...] = ("core", "compat")
    profile_note = "330=core,120=compat"

    def __init__(self, context: str = "auto", render_target_origin: str = "upper_left") -> None:
        if context not in ("osmesa", "egl", "auto"):
            raise ValueError(f"context must be 'osmesa', 'egl' or 'auto', not {context!r}")
        if render_target_origin not in ("upper_left", "lower_left"):
            raise ValueError(
                "render_target_origin must be 'upper_left' or 'lower_left', "
                f"not {render_target_origin!r}"
            )
        self.context: str = context
        self.render_target_origin: Origin = (
            "upper_left" if render_target_origin == "upper_left" else "lower_left"
        )
        self._contexts: dict[Profile, _Context] = {}
        self._kind: str = ""  # the context actually opened: "osmesa" or "egl"
        self._info: EngineInfo | None = None

    # -- lifecycle -------------------------------------------------------

    def open(self) -> EngineInfo:
        if self._info is not None:
            return self._info
        if self.context == "auto":
            reason = self._open_auto()
        else:
            reason = f"requested {self.context}"
            self._open_all("osmesa" if self.context == "osmesa" else "egl")
        try:
            self._info = self._describe(reason)
        except BaseException:
            self._close_contexts()
            raise
        return self._info

    def close(self) -> None:
        self._close_contexts()
        self._info = None

    def __enter__(self) -> GLEngine:
        self.open()
        return self

    def __exit__(self, *args: object) -> None:
        self.close()

    def _open_auto(self) -> str:
        """OSMesa if it loads and works, else EGL; returns why (nothing is printed)."""
        from toolchain.engines import osmesa

        ok, why = osmesa.available()
        if ok:
            try:
                self._open_all("osmesa")
                return f"auto: OSMesa ({why})"
            except EngineUnavailable as exc:
                why = f"OSMesa failed ({exc})"
        try:
            self._open_all("egl")
        except EngineUnavailable as exc:
            raise EngineUnavailable(f"no GL context: {why}; EGL failed ({exc})") from exc
        return f"auto: {why}; using EGL"

    def _open_all(self, kind: Literal["osmesa", "egl"]) -> None:
        try:
            for profile in self.profiles:
                self._contexts[profile] = _open_context(kind, profile)
        except BaseException:
            self._close_contexts()
            raise
        self._kind = kind

    def _close_contexts(self) -> None:
        contexts, self._contexts = self._contexts, {}
        for c in contexts.values():
            c.release()

    def _describe(self, reason: str) -> EngineInfo:
        details: dict[str, str] = {"context": self._kind, "context_reason": reason}
        infos: dict[Profile, dict[str, Any]] = {}
        for profile, c in self._contexts.items():
            with c.mgl:
                infos[profile] = dict(c.mgl.info)
                if profile == "es":
                    _drain_errors(c.mgl)  # moderngl's info queries desktop-only limits too
                details[f"depth_bits_{profile}"] = str(self._depth_bits(c))
                details[f"clip_control_{profile}"] = "yes" if c.raw.clip_control else "no"
                _check_error(c.mgl, f"while opening the {profile} context")
            details[f"GL_VERSION_{profile}"] = str(infos[profile]["GL_VERSION"])
            details[f"GL_RENDERER_{profile}"] = str(infos[profile]["GL_RENDERER"])
        info = infos[self.profiles[0]]
        renderer, version = str(info["GL_RENDERER"]), str(info["GL_VERSION"])
        details.update(
            {
                "profiles": self.profile_note,
                "GL_VENDOR": str(info["GL_VENDOR"]),
                "mesa": parse_mesa_version(version),
                "llvm": parse_llvm_version(renderer),
                "GL_SUBPIXEL_BITS": str(info["GL_SUBPIXEL_BITS"]),
                "GL_MAX_TEXTURE_SIZE": str(info["GL_MAX_TEXTURE_SIZE"]),
                "render_target_origin": self.render_target_origin,
            }
        )
        return EngineInfo(engine=self.name, renderer=renderer, version=version, details=details)

    @staticmethod
    def _depth_bits(c: _Context) -> int:
        """Depth bits of the FBO setup render() uses (the contract asks for 24)."""
        color = c.mgl.renderbuffer((1, 1), 4, dtype="f1")
        depth = c.mgl.depth_renderbuffer((1, 1))
        fbo = c.mgl.framebuffer([color], depth)
        try:
            fbo.use()
            bits = _int(0)
            c.raw.get_framebuffer_attachment_parameteriv(
                GL_FRAMEBUFFER,
                GL_DEPTH_ATTACHMENT,
                GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE,
                ctypes.byref(bits),
            )
            return int(bits.value)
        finally:
            c.home.use()
            fbo.release()
            depth.release()
            color.release()

    # -- rendering ---------------------------------------------------------

    def link(self, dialect: str, vertex: str, fragment: str) -> None:
        """Compile and link one program in the context ``dialect`` runs on (330: core,
        120: compatibility); raises RuntimeError with the driver's log if it fails."""
        if self._info is None:
            raise RuntimeError("GLEngine.link() called before open()")
        c = self._context(profile_for_dialect(dialect), dialect)
        with c.mgl:
            _check_error(c.mgl, "before link")
            try:
                program = c.mgl.program(vertex_shader=vertex, fragment_shader=fragment)
            except moderngl.Error as exc:
                raise RuntimeError(
                    f"GLSL {dialect} program failed to compile/link:\n{exc}"
                ) from exc
            program.release()
            _check_error(c.mgl, "after link")

    def render(self, draw: DrawCall) -> Frame:
        """The one-pass job: ``render_passes(single_pass(draw))``."""
        if self._info is None:
            raise RuntimeError("GLEngine.render() called before open()")
        return self.render_passes(single_pass(draw))

    def render_passes(self, passes: list[RenderPass]) -> Frame:
        """Run a multi-pass job (see the module comment); returns the "frame" pass."""
        if self._info is None:
            raise RuntimeError("GLEngine.render_passes() called before open()")
        profile = _validate_passes(passes, self.profiles[0])
        c = self._context(profile, passes[0].draws[0].dialect if passes[0].draws else profile)
        upper_left = self.render_target_origin == "upper_left"
        if upper_left and c.raw.clip_control is None and any(p.target != FRAME for p in passes):
            raise RuntimeError(
                f"render-texture passes need glClipControl (GL 4.5 or GL_ARB_clip_control), "
                f"which the {profile} context lacks ({c.mgl.info['GL_VERSION']}); "
                "without it render textures would be upside down"
            )
        with c.mgl:
            return self._run_passes(c, passes, upper_left)

    def _context(self, profile: Profile, dialect: str) -> _Context:
        try:
            return self._contexts[profile]
        except KeyError:
            other = "the gles engine (GLESEngine)" if profile == "es" else "the gl engine"
            raise ValueError(
                f"the {self.name} engine does not run GLSL {dialect!r}; {other} does"
            ) from None

    def _run_passes(self, c: _Context, passes: list[RenderPass], upper_left: bool) -> Frame:
        ctx = c.mgl
        _check_error(ctx, "before render")
        owned: list[Any] = []  # render textures and their attachments, released last
        targets: dict[str, Any] = {}  # name -> newest moderngl.Texture of that name
        data = b""
        width = height = 0
        try:
            for render_pass in passes:
                width, height = int(render_pass.width), int(render_pass.height)
                to_frame = render_pass.target == FRAME
                color: Any
                if to_frame:
                    color = ctx.renderbuffer((width, height), 4, dtype="f1")  # RGBA8
                else:
                    color = ctx.texture((width, height), 4, dtype="f1")  # RGBA8, no mips
                owned.append(color)
                depth = ctx.depth_renderbuffer((width, height))  # DEPTH_COMPONENT24
                owned.append(depth)
                fbo = ctx.framebuffer([color], depth)
                owned.append(fbo)
                fbo.use()
                if c.raw.clip_control is not None:
                    # Render textures: row 0 = clip y +1 (module comment).  The
                    # frame, and every pass under render_target_origin="lower_left",
                    # keeps GL's default origin; the frame is flipped on readback.
                    origin = GL_UPPER_LEFT if upper_left and not to_frame else GL_LOWER_LEFT
                    c.raw.clip_control(origin, GL_NEGATIVE_ONE_TO_ONE)
                ctx.viewport = (0, 0, width, height)
                ctx.scissor = None
                c.raw.enable_only(ctx, moderngl.DEPTH_TEST)  # also: no blending, no culling
                ctx.depth_func = "<"
                # Dithering is on by default in GL; it must not perturb exact values.
                c.raw.disable(GL_DITHER)
                # Seamless cube filtering, as Vulkan's (module comment); always so on ES.
                if c.profile != "es":
                    c.raw.enable(GL_TEXTURE_CUBE_MAP_SEAMLESS)
                fbo.depth_mask = True
                fbo.color_mask = (True, True, True, True)
                c.raw.color_mask(1, 1, 1, 1)
                c.raw.depth_mask(1)
                c.raw.clear(fbo, render_pass.clear_color, 1.0)
                drawn_upper_left = c.raw.clip_control is not None and upper_left and not to_frame
                for draw in render_pass.draws:
                    _apply_state(ctx, c.raw, fbo, draw.state)
                    self._draw(c, draw, targets, drawn_upper_left)
                if to_frame:
                    data = c.raw.read(fbo, width, height)
                else:
                    targets[render_pass.target] = color
            _check_error(ctx, "after render")
        finally:
            if c.raw.clip_control is not None:
                c.raw.clip_control(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE)
            c.home.use()
            for obj in reversed(owned):
                obj.release()
        rows = np.frombuffer(data, dtype=np.uint8).reshape(height, width, 4)
        return Frame(rgba=np.ascontiguousarray(rows[::-1]))  # GL reads bottom row first

    def _draw(self, c: _Context, draw: DrawCall, targets: dict[str, Any], upper_left: bool) -> None:
        """One DrawCall into the bound framebuffer; its own objects die with it.
        ``upper_left``: the pass is drawn with an upper-left origin, which the GL
        dialects' ``ddy`` is told through ``lantern_upper_left`` (compile.pipeline)."""
        ctx = c.mgl
        sources = draw.glsl[draw.dialect]
        owned: list[Any] = []  # every GL object made here, released in reverse
        try:
            try:
                program = ctx.program(
                    vertex_shader=sources["vert"], fragment_shader=sources["frag"]
                )
            except moderngl.Error as exc:
                raise RuntimeError(
                    f"GLSL {draw.dialect} program failed to compile/link:\n{exc}"
                ) from exc
            owned.append(program)
            content = self._vertex_buffers(ctx, program, draw, owned)
            self._uniforms(ctx, program, draw.uniform_block, owned)
            origin = program.get(UPPER_LEFT_UNIFORM, None)
            if isinstance(origin, moderngl.Uniform):
                origin.value = 1.0 if upper_left else 0.0
            for texture in draw.textures:
                self._texture(c, program, texture, targets, owned)
            indices = np.ascontiguousarray(draw.indices, dtype=np.uint32).reshape(-1)
            if indices.size:
                ibo = ctx.buffer(indices.tobytes())
                owned.append(ibo)
                vao = ctx.vertex_array(program, content, ibo, index_element_size=4)
                owned.append(vao)
                vao.render(moderngl.TRIANGLES, vertices=int(indices.size))
            _check_error(ctx, "after draw")
        finally:
            for obj in reversed(owned):
                obj.release()

    @staticmethod
    def _vertex_buffers(
        ctx: Any, program: Any, draw: DrawCall, owned: list[Any]
    ) -> list[tuple[Any, str, str]]:
        content: list[tuple[Any, str, str]] = []
        for attr in draw.attributes:
            member = program.get(attr.name, None)
            if not isinstance(member, moderngl.Attribute):
                continue  # not in the shader, or the linker optimised it away
            if explicit_locations(draw.dialect) and member.location != attr.location:
                # GLSL 330 / ES 300 carry explicit locations; a mismatch means the GLSL
                # and the SPIR-V the manifest reflects disagree.
                raise RuntimeError(
                    f"{attr.name} is at location {member.location} in the GLSL, "
                    f"{attr.location} in the manifest"
                )
            try:
                values = draw.vertices[attr.semantic]
            except KeyError:
                raise ValueError(f"no vertex data for {attr.semantic}") from None
            array = np.ascontiguousarray(values, dtype=np.float32)
            array = array.reshape(array.shape[0], -1)
            if array.shape[1] != attr.components:
                raise ValueError(
                    f"{attr.semantic}: {array.shape[1]} components, manifest says {attr.components}"
                )
            # Integer inputs (ivec/uvec, GLSL 330 only) need integer data: see
            # the module comment.
            kind = "f"
            scalar = int(getattr(member, "scalar_type", 0) or 0)
            if scalar in (GL_INT, GL_UNSIGNED_INT):
                kind = "i" if scalar == GL_INT else "u"
                array = integer_stream(array, signed=scalar == GL_INT)
            buffer = ctx.buffer(array.tobytes())
            owned.append(buffer)
            content.append((buffer, f"{attr.components}{kind}", attr.name))
        return content

    @staticmethod
    def _uniforms(ctx: Any, program: Any, blob: bytes, owned: list[Any]) -> None:
        member = program.get("Globals", None)
        if isinstance(member, moderngl.UniformBlock):
            # GLSL 330 / ES 300: a std140 block, bound here: the files carry no
            # layout(binding) (compile/dialects.py).
            size = max(int(member.size), len(blob))
            size = -(-size // 16) * 16
            ubo = ctx.buffer(blob.ljust(size, b"\0"))
            owned.append(ubo)
            member.binding = 0
            ubo.bind_to_uniform_block(0)
        elif isinstance(member, moderngl.Uniform):
            # GLSL 120: uniform vec4 Globals[N].  The linker may trim unused
            # trailing elements, so write exactly what is still there.
            size = int(member.array_length) * 16
            member.write(blob[:size].ljust(size, b"\0"))
        # Absent: the shaders read no uniforms (or all were optimised away).

    @staticmethod
    def _texture(
        c: _Context, program: Any, texture: Texture, targets: dict[str, Any], owned: list[Any]
    ) -> None:
        ctx, raw = c.mgl, c.raw
        member = program.get(texture.sampler, None)
        if isinstance(member, moderngl.Uniform):
            # A texture of another kind than the sampler leaves the unit
            # incomplete (or fails the draw): say so before drawing.
            declared = _SAMPLER_KINDS.get(int(getattr(member, "gl_type", 0) or 0))
            # GLSL ES has no 1-D samplers: SPIRV-Cross writes a sampler2D read at
            # (u, 0.0), which a 2-D texture one row high answers exactly.
            flat = texture.kind == "1d" and declared == "2d" and raw.tex_image_1d is None
            if declared is not None and declared != texture.kind and not flat:
                raise ValueError(
                    f"texture {texture.sampler!r} is a {texture.kind} texture, but the "
                    f"GLSL declares a {declared} sampler"
                )
        tex: Any
        if texture.render_target is not None:
            # Made by an earlier pass (checked up front), owned by the job.
            texture_shape(texture)  # a render target is "2d"
            tex = targets[texture.render_target]
        else:
            size = texture_shape(texture)  # checks the kind and rgba's shape
            rgba = np.ascontiguousarray(texture.rgba, dtype=np.uint8)
            data = rgba.tobytes()
            # Row 0 first, unflipped: GL's t = 0 is the first row, i.e. D3D's v = 0
            # (each cube face and each 3-D slice alike; slice 0 is r = 0).
            if texture.kind == "2d":
                height, width = size
                tex = ctx.texture((width, height), 4, data=data, alignment=1, dtype="f1")
                chain = mips.levels(texture)
                if len(chain) > 1:
                    _upload_levels(raw, int(tex.glo), chain)
            elif texture.kind == "1d" and raw.tex_image_1d is None:  # ES: one row (above)
                tex = ctx.texture((size[0], 1), 4, data=data, alignment=1, dtype="f1")
            elif texture.kind == "cube":
                # Faces in rgba order = GL_TEXTURE_CUBE_MAP_POSITIVE_X + i.
                tex = ctx.texture_cube((size[0], size[0]), 4, data=data, alignment=1, dtype="f1")
            elif texture.kind == "3d":
                depth, height, width = size
                tex = ctx.texture3d((width, height, depth), 4, data=data, alignment=1, dtype="f1")
            elif raw.tex_image_1d is None:
                raise ValueError(f"texture {texture.sampler!r}: OpenGL ES has no 1-D textures")
            else:
                tex = _Texture1D(raw, size[0], data)
            owned.append(tex)
        try:
            min_filter = _FILTERS[texture.min_filter]
            if mips.has_mips(texture):
                min_filter = _MIP_FILTERS[texture.min_filter, texture.mip_filter]
            params = (
                (GL_TEXTURE_MIN_FILTER, min_filter),
                (GL_TEXTURE_MAG_FILTER, _FILTERS[texture.mag_filter]),
                (GL_TEXTURE_WRAP_S, _ADDRESS[texture.address_u]),
                (GL_TEXTURE_WRAP_T, _ADDRESS[texture.address_v]),
                (GL_TEXTURE_WRAP_R, _ADDRESS[texture.address_w]),
            )
        except KeyError as exc:
            raise ValueError(f"{texture.sampler}: unknown filter/address mode {exc}") from None
        # A sampler object overrides the texture's own state (so a render
        # texture sampled by several draws keeps no settings between them);
        # moderngl's Sampler knows no MIRRORED_REPEAT, so its parameters are set raw.
        sampler = ctx.sampler()
        owned.append(sampler)
        # moderngl 5.13's Sampler lacks the public ``glo`` its other objects have.
        name = int(getattr(sampler, "glo", None) or sampler._glo)
        for pname, value in params:
            raw.sampler_parameteri(name, pname, value)
        border = (ctypes.c_float * 4)(*texture.border_color)
        raw.sampler_parameterfv(name, GL_TEXTURE_BORDER_COLOR, border)
        # MaxMipLevel is GL's MIN_LOD (the LOD still measured on level 0, as
        # D3D9 does; engines/mips.py); MipMapLodBias is the sampler's LOD bias.
        lods = (
            [(GL_TEXTURE_MIN_LOD, float(texture.max_mip_level))] if mips.has_mips(texture) else []
        )
        if texture.mip_lod_bias:
            if raw.es:
                raise ValueError(
                    f"texture {texture.sampler!r}: OpenGL ES has no sampler LOD bias "
                    f"(MipMapLodBias = {texture.mip_lod_bias:g})"
                )
            lods.append((GL_TEXTURE_LOD_BIAS, float(texture.mip_lod_bias)))
        for pname, amount in lods:
            raw.sampler_parameterfv(name, pname, (ctypes.c_float * 1)(amount))
        tex.use(location=texture.binding)
        sampler.use(location=texture.binding)
        if isinstance(member, moderngl.Uniform):
            member.value = texture.binding


class GLESEngine(GLEngine):
    """OpenGL ES engine on Mesa (module comment): dialects "300es" and "100es" on one
    EGL OpenGL ES 3.0+ context, drawn exactly as ``GLEngine`` draws.  ``context`` is
    "egl" or "auto" (the same: OSMesa makes no ES contexts)."""

    name = "gles"
    profiles: tuple[Profile, ...] = ("es",)
    profile_note = "300es=es,100es=es"

    def __init__(self, context: str = "auto", render_target_origin: str = "upper_left") -> None:
        if context not in ("egl", "auto"):
            raise ValueError(f"the gles engine's context is 'egl' or 'auto', not {context!r}")
        super().__init__("egl", render_target_origin)

    def __enter__(self) -> GLESEngine:
        self.open()
        return self


def _upload_levels(raw: _RawGL, glo: int, chain: list[Any]) -> None:
    """Levels 1.. of a 2-D texture whose level 0 is uploaded: the chain every
    engine uses (engines/mips.py), not glGenerateMipmap's, so GL samples the
    reference's texels."""
    raw.bind_buffer(GL_PIXEL_UNPACK_BUFFER, 0)  # read the levels from client memory
    raw.bind_texture(GL_TEXTURE_2D, glo)
    raw.pixel_storei(GL_UNPACK_ALIGNMENT, 1)
    for k, level in enumerate(chain[1:], start=1):
        h, w = level.shape[:2]
        data = np.ascontiguousarray(level, dtype=np.uint8).tobytes()
        buffer = ctypes.create_string_buffer(data, len(data))
        raw.tex_image_2d(GL_TEXTURE_2D, k, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, buffer)
    raw.tex_parameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0)
    raw.tex_parameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, len(chain) - 1)


class _Texture1D:
    """A GL_TEXTURE_1D (RGBA8, one level) made with raw GL; ``use``/``release``
    like a moderngl texture.  Its own state is nearest and one level, so it is
    complete on its own; the draw's sampler object overrides the filters."""

    def __init__(self, raw: _RawGL, width: int, data: bytes) -> None:
        self._raw = raw
        name = _uint(0)
        raw.gen_textures(1, ctypes.byref(name))
        self.glo = int(name.value)
        raw.bind_buffer(GL_PIXEL_UNPACK_BUFFER, 0)  # read ``data`` from client memory
        raw.bind_texture(GL_TEXTURE_1D, self.glo)
        for pname, value in (
            (GL_TEXTURE_BASE_LEVEL, 0),
            (GL_TEXTURE_MAX_LEVEL, 0),
            (GL_TEXTURE_MIN_FILTER, GL_NEAREST),
            (GL_TEXTURE_MAG_FILTER, GL_NEAREST),
        ):
            raw.tex_parameteri(GL_TEXTURE_1D, pname, value)
        raw.pixel_storei(GL_UNPACK_ALIGNMENT, 1)
        buffer = ctypes.create_string_buffer(data, len(data))
        raw.tex_image_1d(GL_TEXTURE_1D, 0, GL_RGBA8, width, 0, GL_RGBA, GL_UNSIGNED_BYTE, buffer)

    def use(self, location: int) -> None:
        self._raw.active_texture(GL_TEXTURE0 + location)
        self._raw.bind_texture(GL_TEXTURE_1D, self.glo)

    def release(self) -> None:
        if self.glo:
            name = _uint(self.glo)
            self._raw.delete_textures(1, ctypes.byref(name))
            self.glo = 0


def _apply_state(ctx: Any, raw: _RawGL, fbo: Any, state: RenderState) -> None:
    """``state`` as GL state for the next draw into ``fbo`` (module comment)."""
    flags = 0
    if state.depth_test:
        flags |= moderngl.DEPTH_TEST
    if state.blend:
        flags |= moderngl.BLEND
    cull, front = CULL_MAPPING[state.cull]["gl"]
    if cull is not None:
        flags |= moderngl.CULL_FACE
        ctx.cull_face = cull
    ctx.front_face = front
    raw.enable_only(ctx, flags)
    ctx.depth_func = _GL_DEPTH_FUNCS[state.depth_func]
    src_a, dst_a, op_a = state.alpha_blend()
    ctx.blend_func = (
        _GL_BLEND_FACTORS[state.src_blend],
        _GL_BLEND_FACTORS[state.dest_blend],
        _GL_BLEND_FACTORS[src_a],
        _GL_BLEND_FACTORS[dst_a],
    )
    ctx.blend_equation = (_GL_BLEND_OPS[state.blend_op], _GL_BLEND_OPS[op_a])
    raw.blend_color(*(float(v) for v in state.blend_factor))
    fbo.color_mask = tuple(bool(v) for v in state.color_write)
    # (Without the test GL writes no depth either, as D3D9 and Vulkan.)
    fbo.depth_mask = bool(state.depth_write)
    raw.color_mask(*(int(bool(v)) for v in state.color_write))
    raw.depth_mask(int(bool(state.depth_write)))


def _validate_passes(passes: list[RenderPass], default: Profile) -> Profile:
    """Everything about a job that can be checked without GL; returns the profile
    (context) it runs in, ``default`` (the engine's first) for a job without draws.
    Raises ValueError with what is wrong and where."""
    check_passes(passes)
    profiles: dict[Profile, str] = {}
    for i, render_pass in enumerate(passes):
        where = f"pass {i} (target {render_pass.target!r})"
        for j, draw in enumerate(render_pass.draws):
            if draw.dialect not in draw.glsl:
                raise ValueError(
                    f"DrawCall has no GLSL for dialect {draw.dialect!r} "
                    f"(has {sorted(draw.glsl)}) in {where}, draw {j}"
                )
            profiles.setdefault(profile_for_dialect(draw.dialect), draw.dialect)
            indices = np.asarray(draw.indices)
            n_vertices = _vertex_count(draw)
            if indices.size and int(indices.max()) >= n_vertices:
                # GL does not bounds-check; llvmpipe would read past the buffer.
                raise ValueError(
                    f"index {int(indices.max())} out of range ({n_vertices} vertices) "
                    f"in {where}, draw {j}"
                )
    if len(profiles) > 1:
        raise ValueError(
            "a job runs in one GL context, but its dialects need both the core and the "
            f"compatibility profile ({sorted(profiles.values())})"
        )
    return next(iter(profiles), default)


def _vertex_count(draw: DrawCall) -> int:
    counts = {int(np.asarray(v).shape[0]) for v in draw.vertices.values()}
    if len(counts) > 1:
        raise ValueError(f"vertex streams differ in length: {sorted(counts)}")
    return counts.pop() if counts else 0


def _drain_errors(ctx: Any) -> None:
    """Clear GL's error flags (each glGetError call returns and clears one)."""
    for _ in range(16):
        if str(ctx.error) == GL_NO_ERROR:
            break


def _check_error(ctx: Any, when: str) -> None:
    error = str(ctx.error)
    if error != GL_NO_ERROR:
        raise RuntimeError(f"GL error {when}: {error}")
