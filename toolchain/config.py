"""Project settings: ``[tool.lantern]`` in the nearest ``pyproject.toml``.

Keys (all optional): ``source`` (default ``hlsl``), ``output`` (default
``generated``), ``scenes`` (default ``<source>/scenes``), ``report``
(default ``build/report``).  Paths are relative to the pyproject's folder.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from toolchain.diagnostics import EnvironmentProblem


@dataclass(frozen=True)
class Config:
    root: Path  # the project folder
    source: Path
    output: Path
    scenes: Path
    report: Path


def find_project(start: Path) -> Path:
    for folder in [start, *start.parents]:
        if (folder / "pyproject.toml").is_file():
            return folder
    return start


def load_config(start: Path | None = None) -> Config:
    root = find_project((start or Path.cwd()).resolve())
    settings: dict[str, object] = {}
    pyproject = root / "pyproject.toml"
    if pyproject.is_file():
        try:
            data = tomllib.loads(pyproject.read_text(encoding="utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise EnvironmentProblem(
                f"{pyproject}: cannot read [tool.lantern]: {exc}", "FX9010"
            ) from None
        tool = data.get("tool", {})
        section = tool.get("lantern", {}) if isinstance(tool, dict) else {}
        if not isinstance(section, dict):
            raise EnvironmentProblem(f"{pyproject}: [tool.lantern] must be a table", "FX9010")
        settings = section
    for key, value in settings.items():
        if key not in ("source", "output", "scenes", "report"):
            raise EnvironmentProblem(f"{pyproject}: unknown key tool.lantern.{key}", "FX9010")
        if not isinstance(value, str):
            raise EnvironmentProblem(f"{pyproject}: tool.lantern.{key} must be a string", "FX9010")
    source = root / str(settings.get("source", "hlsl"))
    return Config(
        root=root,
        source=source,
        output=root / str(settings.get("output", "generated")),
        scenes=root
        / str(settings.get("scenes", Path(str(settings.get("source", "hlsl"))) / "scenes")),
        report=root / str(settings.get("report", "build/report")),
    )
