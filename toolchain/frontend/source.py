"""Reading source files: the checks that run before any lexing.

A source file must be UTF-8 text (a BOM is allowed), contain no NUL bytes and
be at most ``MAX_BYTES`` long; each failure is one diagnostic at the first
offending position, so binary garbage never reaches the lexer.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from toolchain.diagnostics import Coord, LanternError

MAX_BYTES = 8 * 1024 * 1024  # no real effect comes close; bounds the work on hostile input


@dataclass(frozen=True)
class SourceFile:
    path: Path  # absolute, resolved
    name: str  # relative to the source root, '/'-separated: used in #line markers
    display: str  # how diagnostics name it (relative to the working directory)
    text: str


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
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise LanternError.at(
            _coord_of(data, exc.start, display),
            f"invalid UTF-8 (byte 0x{data[exc.start]:02x}); effects must be UTF-8 text",
            "FX1004",
        ) from None
    return SourceFile(path, name, display, text)


def _coord_of(data: bytes, offset: int, display: str) -> Coord:
    line = data.count(b"\n", 0, offset) + 1
    col = offset - (data.rfind(b"\n", 0, offset) + 1) + 1
    return Coord(display, line, col)
