"""How the HTML page says things: the jinja2 filters that turn report values into
text (no Python repr reaches the page), and the facts the page adds to the
report document (links, the reference-suspect hint, technique coverage)."""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

MISSING = "—"  # a number the case does not have (not rendered, not applicable)
NBSP = "\u00a0"  # keeps a number and its unit on one line


def show(value: Any) -> str:
    """Any report value as page text: "—" for None, "yes"/"no" for booleans."""
    if value is None:
        return MISSING
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return _number(value)
    return str(value)


def _number(value: float) -> str:
    if math.isinf(value):
        return "∞" if value > 0 else "−∞"
    if math.isnan(value):
        return MISSING
    return f"{value:.6g}"


def num(value: Any, unit: str = "", missing: str = MISSING) -> str:
    """A number with its unit ("2.977 LSB"); ``missing`` when there is none."""
    if value is None or isinstance(value, bool):
        return missing if value is None else show(value)
    text = _number(float(value)) if isinstance(value, float) else str(value)
    return f"{text}{NBSP}{unit}" if unit else text


def duration(seconds: float | None) -> str:
    """Seconds as "12 ms" (report.json keeps milliseconds) or "2.31 s"."""
    if seconds is None:
        return MISSING
    if seconds < 0.0005:
        return f"<1{NBSP}ms"
    if seconds < 0.9995:  # else it would read "1000 ms"
        return f"{seconds * 1000:.0f}{NBSP}ms"
    return f"{seconds:.2f}{NBSP}s"


def percent(fraction: float | None) -> str:
    """A fraction as a percentage; "100 %" only when it is exactly 1."""
    if fraction is None:
        return MISSING
    if fraction == 1:
        return f"100{NBSP}%"
    return f"{min(fraction * 100, 99.99):.2f}{NBSP}%"


FILTERS = {"show": show, "num": num, "duration": duration, "percent": percent}


def link(path: Path, folder: Path, line: int | None = None) -> dict[str, str]:
    """A relative link from the report ``folder`` to ``path``; its text is the path
    as the rest of lantern shows it (relative to the working directory when under it)."""
    from toolchain.frontend.source import display_path

    text = display_path(path) + (f":{line}" if line is not None else "")
    return {"text": text, "href": Path(os.path.relpath(path, folder)).as_posix()}


SUSPECT = (
    "all backends agree with each other but not with the reference: "
    "the reference model or scene is suspect"
)


def suspect_reference(cases: list[dict[str, Any]], crosses: list[dict[str, Any]]) -> bool:
    """Every judged backend case of a scene fails, yet the backends match one another
    (each cross comparison passes): a shared mistranslation is possible, but the
    likelier culprit is the reference model or the scene itself."""
    judged = [c for c in cases if c["status"] != "unavailable"]
    if len(judged) < 2 or not crosses:
        return False
    if any(c["status"] != "fail" or not c.get("metrics") for c in judged):
        return False  # a render error is no evidence of agreement
    return all(x["status"] == "pass" or x["bit_identical_fraction"] == 1 for x in crosses)


def uncovered(
    techniques: Iterable[tuple[str, str]], drawn: set[tuple[str, str]]
) -> list[dict[str, str]]:
    """The (effect, technique) pairs no scene draws, in build order, each once."""
    out = []
    for effect, technique in dict.fromkeys(techniques):
        if (effect, technique) not in drawn:
            out.append({"effect": effect, "technique": technique})
    return out


def worst(cases: list[dict[str, Any]]) -> str:
    """A scene's status for the filter and the summary: the worst of its cases."""
    order = ("fail", "unavailable", "warn", "pass")
    found = {c["status"] for c in cases}
    return next((s for s in order if s in found), "pass")
