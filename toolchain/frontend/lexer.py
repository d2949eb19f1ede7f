"""Tokens with coordinates.

One compiled regular expression scans a whole file.  Comments and whitespace
are dropped; newlines are kept as ``NEWLINE`` tokens because the preprocessor
works on logical lines (a backslash-newline joins two physical lines).
"""

from __future__ import annotations

import re

from toolchain.diagnostics import Coord, LanternError

IDENT = "id"
NUMBER = "num"
STRING = "str"
PUNCT = "punct"
NEWLINE = "nl"
EOF = "eof"

_PUNCT = (
    r"<<=|>>=|\.\.\.|->|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||\+=|-=|\*=|/=|%=|&=|\|=|\^=|##|::"
    r"|[{}\[\]();,.<>+\-*/%=!~?:&|^#]"
)
_TOKEN = re.compile(
    r"(?P<ws>[ \t\r\f\v]+)"
    r"|(?P<nl>\n)"
    r"|(?P<cont>\\[ \t]*\r?\n)"
    r"|(?P<lc>//[^\n]*)"
    r"|(?P<bc>/\*(?:[^*]|\*(?!/))*\*/)"
    r"|(?P<ubc>/\*)"
    r"|(?P<num>0[xX][0-9a-fA-F]+[uUlL]*|(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?[fFhHlLuU]*)"
    r"|(?P<id>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<str>\"(?:[^\"\\\n]|\\.)*\")"
    r"|(?P<ustr>\")"
    r"|(?P<punct>" + _PUNCT + r")"
    r"|(?P<bad>.)",
    re.DOTALL,
)


# C's binary operator precedence (higher binds tighter): #if expressions and
# effect initialisers share it.
BINARY_PRECEDENCE = {
    "||": 1, "&&": 2, "|": 3, "^": 4, "&": 5, "==": 6, "!=": 6,
    "<": 7, ">": 7, "<=": 7, ">=": 7, "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10, "%": 10,
}  # fmt: skip


class Token:
    __slots__ = ("kind", "text", "coord", "bol", "hide")

    def __init__(
        self,
        kind: str,
        text: str,
        coord: Coord,
        bol: bool = False,
        hide: frozenset[str] = frozenset(),
    ) -> None:
        self.kind = kind
        self.text = text
        self.coord = coord
        self.bol = bol  # first token of a logical line
        self.hide = hide  # macros that must not expand this token again

    def __repr__(self) -> str:
        return f"Token({self.kind}, {self.text!r}, {self.coord})"

    def copy(self, coord: Coord | None = None, hide: frozenset[str] | None = None) -> Token:
        return Token(
            self.kind,
            self.text,
            coord or self.coord,
            self.bol,
            self.hide if hide is None else hide,
        )


def tokenize(text: str, file: str) -> list[Token]:
    """All tokens of ``text``; every logical line ends with a NEWLINE token."""
    out: list[Token] = []
    line = 1
    line_start = 0
    bol = True
    for m in _TOKEN.finditer(text):
        kind = m.lastgroup
        start = m.start()
        if kind == "ws" or kind == "lc":
            continue
        if kind == "nl":
            out.append(Token(NEWLINE, "\n", Coord(file, line, start - line_start + 1)))
            line += 1
            line_start = m.end()
            bol = True
            continue
        if kind == "cont" or kind == "bc":
            n = m.group().count("\n")
            if n:
                line += n
                line_start = start + m.group().rfind("\n") + 1
            continue
        coord = Coord(file, line, start - line_start + 1)
        if kind == "ubc":
            raise LanternError.at(coord, "unterminated comment", "FX1010")
        if kind == "ustr":
            raise LanternError.at(coord, "unterminated string", "FX1011")
        if kind == "bad":
            raise LanternError.at(coord, f"unexpected character {m.group()!r}", "FX1012")
        assert kind is not None
        out.append(Token(kind, m.group(), coord, bol))
        bol = False
    if out and out[-1].kind != NEWLINE:
        out.append(Token(NEWLINE, "\n", Coord(file, line, len(text) - line_start + 1)))
    return out
