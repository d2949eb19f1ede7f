"""Reading source files: the checks that run before any lexing.

A source file must contain no NUL bytes and be at most ``MAX_BYTES`` long;
each failure is one diagnostic at the first offending position, so binary
garbage never reaches the lexer.

The encoding rule: UTF-8 first (a BOM is allowed).  fxc itself reads effects
in the ANSI code page, and real effects written on Windows carry
Windows-1252 bytes in their comments (a ``\x93quoted\x94`` word, a ``\xa9``), so a
file that is not valid UTF-8 is decoded as Windows-1252 with a warning
(FX1006) at the first byte that is not UTF-8, never an error.  The five
bytes Windows-1252 leaves undefined (0x81, 0x8D, 0x8F, 0x90, 0x9D) decode to
the C1 control of the same value, as Windows' own conversion does, so every
byte sequence decodes.
"""

from __future__ import annotations

import codecs
import os
from dataclasses import dataclass
from pathlib import Path

from toolchain.diagnostics import Coord, Diagnostic, LanternError

MAX_BYTES = 8 * 1024 * 1024  # no real effect comes close; bounds the work on hostile input


@dataclass(frozen=True)
class SourceFile:
    path: Path  # absolute, resolved
    name: str  # relative to the source root, '/'-separated: used in #line markers
    display: str  # how diagnostics name it (relative to the working directory)
    text: str
    warnings: tuple[Diagnostic, ...] = ()


def display_path(path: Path) -> str:
    """The path as a user in the current directory would type it."""
    try:
        rel = os.path.relpath(path, Path.cwd())
    except ValueError:
        return str(path)
    return str(path) if rel.startswith("..") else rel


def read_source(path: Path, name: str) -> SourceFile:
    display = display_path(path)
    start = Coord(display, 1, 1)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise LanternError.at(start, "no such file", "FX1001") from None
    except IsADirectoryError:
        raise LanternError.at(start, "is a directory, not a file", "FX1001") from None
    except OSError as exc:
        raise LanternError.at(start, f"cannot read: {exc.strerror}", "FX1001") from None
    if len(data) > MAX_BYTES:
        raise LanternError.at(
            start,
            f"file is {len(data) / 2**20:.1f} MiB; the limit is {MAX_BYTES // 2**20} MiB",
            "FX1005",
        )
    nul = data.find(b"\0")
    if nul >= 0:
        raise LanternError.at(
            _coord_of(data, nul, display), "binary data (NUL byte): not a text file", "FX1003"
        )
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        return SourceFile(path, name, display, data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        warning = Diagnostic(
            _coord_of(data, exc.start, display),
            f"not UTF-8 (byte 0x{data[exc.start]:02x}): read as Windows-1252, as fxc reads "
            "the ANSI code page; save the file as UTF-8 to silence this",
            "FX1006",
            "warning",
        )
    return SourceFile(path, name, display, decode_windows_1252(data), (warning,))


def decode_windows_1252(data: bytes) -> str:
    """Windows-1252 with its five undefined bytes kept as the C1 controls they number."""
    return data.decode("cp1252", errors="windows_1252_c1")


def _c1(exc: UnicodeError) -> tuple[str, int]:
    assert isinstance(exc, UnicodeDecodeError)
    return "".join(chr(b) for b in exc.object[exc.start : exc.end]), exc.end


codecs.register_error("windows_1252_c1", _c1)


def _coord_of(data: bytes, offset: int, display: str) -> Coord:
    line = data.count(b"\n", 0, offset) + 1
    col = offset - (data.rfind(b"\n", 0, offset) + 1) + 1
    return Coord(display, line, col)
