"""Fixtures shared by the test modules.

Compiler tests (``test_compiler_*.py``) use:

``lantern_cli``
    Runs the real ``lantern`` command line (the venv's entry point) in a given
    folder and returns the finished process.
``lantern_project``
    A fresh project folder per test: ``pyproject.toml`` with ``[tool.lantern]``
    ``source = "shaders"``, ``output = "out"``, and one good effect
    (``shaders/good.fx``) already built into ``out/``.  The template is built
    once per session (per xdist worker) and copied.

Validator tests may share one run of the default suite:

``default_report``
    ``lantern validate`` of this repository's default scenes on every backend,
    run once per test session and shared by the xdist workers (the first to ask
    runs it under a file lock, the others wait and read it): its exit status,
    stderr, ``report.json`` and report folder.  Read-only.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import subprocess
import sys
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import pytest

TESTS = Path(__file__).resolve().parent
REPO = TESTS.parent
CORPUS = TESTS / "corpus"

PROJECT_TOML = """\
[project]
name = "lantern-test-project"
version = "0"

[tool.lantern]
source = "shaders"
output = "out"
"""
GOOD_EFFECT = CORPUS / "out_params.fx"

RunLantern = Callable[..., "subprocess.CompletedProcess[str]"]


E = TypeVar("E", bound=Any)


def opened(engine: E) -> Iterator[E]:
    """``engine`` opened, for a fixture to ``yield from``: the test is skipped with
    the reason when the engine cannot start, and the engine is closed after."""
    from toolchain.engines.base import EngineUnavailable

    try:
        engine.open()
    except EngineUnavailable as exc:
        pytest.skip(f"{engine.name} engine unavailable: {exc}")
    yield engine
    engine.close()


def lantern_command() -> list[str]:
    """The installed console script next to this interpreter, else ``python -m toolchain``."""
    script = Path(sys.executable).with_name("lantern")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "toolchain"]


def clean_env(extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """The environment without a developer's LANTERN_* settings, plus ``extra``."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("LANTERN_")}
    env.update(extra or {})
    return env


def run_cli(
    args: list[str],
    cwd: Path,
    env: Mapping[str, str] | None = None,
    timeout: float = 120,
) -> subprocess.CompletedProcess[str]:
    """The one way tests run the real CLI: the venv's ``lantern``, without a
    developer's LANTERN_* settings (``env`` adds to that), text output."""
    return subprocess.run(
        [*lantern_command(), *args],
        cwd=cwd,
        env=clean_env(env),
        capture_output=True,
        text=True,
        errors="replace",
        timeout=timeout,
        check=False,
    )


@pytest.fixture(scope="session")
def lantern_cli() -> RunLantern:
    return run_cli


@pytest.fixture(scope="session")
def _project_template(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("project-template")
    (root / "pyproject.toml").write_text(PROJECT_TOML)
    (root / "shaders").mkdir()
    shutil.copyfile(GOOD_EFFECT, root / "shaders" / "good.fx")
    result = run_cli(["build"], root)
    assert result.returncode == 0, result.stderr
    return root


@pytest.fixture
def lantern_project(_project_template: Path, tmp_path: Path) -> Path:
    project = tmp_path / "project"
    shutil.copytree(_project_template, project)
    return project


def shared_temp(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A temporary folder every xdist worker of this session sees (the session's own
    temporary folder without workers)."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@dataclass(frozen=True)
class DefaultReport:
    returncode: int
    stderr: str
    doc: dict[str, Any]
    folder: Path  # index.html, report.json, junit.xml, images/


@pytest.fixture(scope="session")
def default_report(tmp_path_factory: pytest.TempPathFactory) -> DefaultReport:
    shared = shared_temp(tmp_path_factory)
    folder = shared / "default-report"
    record = shared / "default-report.json"
    with (shared / "default-report.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        if not record.exists():
            proc = run_cli(["validate", "--report", str(folder)], REPO, timeout=600)
            record.write_text(json.dumps({"returncode": proc.returncode, "stderr": proc.stderr}))
    result = json.loads(record.read_text())
    report = folder / "report.json"
    doc = json.loads(report.read_text()) if report.exists() else {}
    return DefaultReport(result["returncode"], result["stderr"], doc, folder)
