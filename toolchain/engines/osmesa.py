"""A ctypes OSMesa context provider that moderngl can drive.

glcontext (moderngl's context library) has no OSMesa backend, so this module
creates the context itself and hands moderngl a *loader*: any object with
``load_opengl_function(name) -> int``, ``__enter__``/``__exit__`` (make
current / release) and ``release()``.  ``moderngl.create_context(
standalone=True, context=loader)`` accepts it.

This module deliberately imports neither moderngl nor numpy: probing whether
OSMesa exists must stay cheap and side-effect free.

Notes on OSMesa worth knowing:

* Mesa 25.1 removed OSMesa; Debian 12 ships it (libosmesa6, Mesa 22.3) as
  ``libOSMesa.so.8``.  ``load_library`` raises ``EngineUnavailable`` with
  that explanation when it is missing.
* OSMesa always needs a client-memory colour buffer to be current, even when
  all drawing goes to framebuffer objects; we give it a tiny one.
* The context and the GL entry points live in the same libglapi that Mesa's
  EGL driver uses, so two APIs in one process share one "current context"
  slot.  Callers must make a context current (``with loader:``) around every
  use and release it afterwards; ``__exit__`` unbinds for that reason.
"""

from __future__ import annotations

import ctypes
import os
from typing import Literal

from toolchain.engines.base import EngineUnavailable

# Tried in order: the Mesa 22.x soname first, then older and unversioned ones.
LIBRARY_NAMES = ("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so")

# From GL/osmesa.h (not shipped by Debian's runtime package).
OSMESA_RGBA = 0x1908  # == GL_RGBA
OSMESA_FORMAT = 0x22
OSMESA_DEPTH_BITS = 0x30
OSMESA_STENCIL_BITS = 0x31
OSMESA_ACCUM_BITS = 0x32
OSMESA_PROFILE = 0x33
OSMESA_CORE_PROFILE = 0x34
OSMESA_COMPAT_PROFILE = 0x35
OSMESA_CONTEXT_MAJOR_VERSION = 0x36
OSMESA_CONTEXT_MINOR_VERSION = 0x37
GL_UNSIGNED_BYTE = 0x1401

Profile = Literal["core", "compat"]

# Size of the dummy default framebuffer; rendering happens in FBOs.
_DUMMY_SIZE = 4

# Set to a path or soname to try only that library (e.g. a self-built OSMesa).
LIBRARY_ENV = "LANTERN_OSMESA_LIBRARY"

# Per candidate list: the loaded library or why none loaded (probing is silent).
_cache: dict[tuple[str, ...], ctypes.CDLL | str] = {}


def _bind(lib: ctypes.CDLL) -> None:
    """Declare the prototypes we use; ctypes' int default would truncate pointers."""
    lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
    lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
    lib.OSMesaMakeCurrent.restype = ctypes.c_ubyte
    lib.OSMesaMakeCurrent.argtypes = [
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_uint,
        ctypes.c_int,
        ctypes.c_int,
    ]
    lib.OSMesaDestroyContext.restype = None
    lib.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
    lib.OSMesaGetCurrentContext.restype = ctypes.c_void_p
    lib.OSMesaGetCurrentContext.argtypes = []
    lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
    lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]


def candidates() -> tuple[str, ...]:
    override = os.environ.get(LIBRARY_ENV, "")
    return (override,) if override else LIBRARY_NAMES


def load_library() -> ctypes.CDLL:
    """Load libOSMesa; raise EngineUnavailable (never print) when it is missing."""
    names = candidates()
    cached = _cache.get(names)
    if cached is None:
        cached = _cache[names] = _load(names)
    if isinstance(cached, str):
        raise EngineUnavailable(cached)
    return cached


def _load(names: tuple[str, ...]) -> ctypes.CDLL | str:
    tried: list[str] = []
    for name in names:
        try:
            lib = ctypes.CDLL(name)
        except OSError as exc:
            tried.append(str(exc))
            continue
        if not hasattr(lib, "OSMesaCreateContextAttribs"):
            # Before Mesa 11.2 OSMesa could not make core-profile contexts.
            tried.append(f"{name}: no OSMesaCreateContextAttribs (Mesa < 11.2)")
            continue
        _bind(lib)
        return lib
    return (
        "libOSMesa is not loadable (Mesa 25.1 and later removed OSMesa; "
        "use the EGL context instead). Tried: " + "; ".join(tried)
    )


def available() -> tuple[bool, str]:
    """(True, library name) when OSMesa can be loaded, else (False, reason)."""
    try:
        lib = load_library()
    except EngineUnavailable as exc:
        return False, str(exc)
    return True, str(lib._name)


class OSMesaContext:
    """One OSMesa GL context of the given profile, usable as a moderngl loader.

    ``profile="core"`` asks for a core context of at least ``major.minor``;
    ``"compat"`` for a compatibility one (Mesa gives its highest version; the
    minimum still matters because moderngl needs GL 3.3 entry points).
    The context is current when the constructor returns.
    """

    def __init__(self, profile: Profile, major: int = 3, minor: int = 3) -> None:
        self._lib = load_library()
        self.profile: Profile = profile
        attribs = [
            OSMESA_FORMAT,
            OSMESA_RGBA,
            OSMESA_DEPTH_BITS,
            24,
            OSMESA_STENCIL_BITS,
            0,
            OSMESA_ACCUM_BITS,
            0,
            OSMESA_PROFILE,
            OSMESA_CORE_PROFILE if profile == "core" else OSMESA_COMPAT_PROFILE,
            OSMESA_CONTEXT_MAJOR_VERSION,
            major,
            OSMESA_CONTEXT_MINOR_VERSION,
            minor,
            0,
        ]
        array = (ctypes.c_int * len(attribs))(*attribs)
        handle = self._lib.OSMesaCreateContextAttribs(array, None)
        if not handle:
            raise EngineUnavailable(
                f"OSMesaCreateContextAttribs failed for a {profile} {major}.{minor} context"
            )
        self._handle: int | None = handle
        # Must outlive the context: OSMesa writes the default framebuffer here.
        self._buffer = (ctypes.c_ubyte * (_DUMMY_SIZE * _DUMMY_SIZE * 4))()
        self.make_current()

    def make_current(self) -> None:
        if self._handle is None:
            raise RuntimeError("the OSMesa context was released")
        ok = self._lib.OSMesaMakeCurrent(
            self._handle, self._buffer, GL_UNSIGNED_BYTE, _DUMMY_SIZE, _DUMMY_SIZE
        )
        if not ok:
            raise RuntimeError("OSMesaMakeCurrent failed")

    def done_current(self) -> None:
        # OSMesaMakeCurrent(NULL, ...) unbinds whatever context is current.
        self._lib.OSMesaMakeCurrent(None, None, 0, 0, 0)

    # -- the moderngl loader protocol -------------------------------------

    def load_opengl_function(self, name: str) -> int:
        """Address of a GL entry point, 0 when unknown (moderngl tolerates 0)."""
        address = self._lib.OSMesaGetProcAddress(name.encode("ascii"))
        return int(address or 0)

    def load(self, name: str) -> int:
        # Older moderngl releases call ``load`` instead.
        return self.load_opengl_function(name)

    def __enter__(self) -> OSMesaContext:
        self.make_current()
        return self

    def __exit__(self, *args: object) -> None:
        # moderngl calls this with no arguments, so no fixed (type, value, tb).
        self.done_current()

    def release(self) -> None:
        """Destroy the context; idempotent."""
        if self._handle is None:
            return
        if self._lib.OSMesaGetCurrentContext() == self._handle:
            self.done_current()
        self._lib.OSMesaDestroyContext(self._handle)
        self._handle = None
