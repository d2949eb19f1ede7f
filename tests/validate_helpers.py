"""Shared helpers for the validator tests: run the real CLI, read its report."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
LANTERN = [sys.executable, "-m", "toolchain"]


def run_lantern(
    *args: str, cwd: Path = ROOT, env: dict[str, str] | None = None, timeout: float = 300
) -> subprocess.CompletedProcess[str]:
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run(
        [*LANTERN, *args],
        cwd=cwd,
        env=full_env,
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def validate(
    report: Path, *args: str, env: dict[str, str] | None = None
) -> tuple[subprocess.CompletedProcess[str], dict[str, Any]]:
    proc = run_lantern("validate", "--report", str(report), *args, env=env)
    assert "Traceback" not in proc.stderr, proc.stderr
    data = (
        json.loads((report / "report.json").read_text())
        if (report / "report.json").exists()
        else {}
    )
    return proc, data


def statuses(doc: dict[str, Any]) -> dict[tuple[str, str], str]:
    return {(c["scene"], c["backend"]): c["status"] for c in doc["cases"]}


def copy_generated(dst: Path) -> Path:
    shutil.copytree(ROOT / "generated", dst)
    return dst
