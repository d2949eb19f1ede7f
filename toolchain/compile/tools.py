"""Finding and running the external tools.

Each tool runs with a timeout; a crash (killed by a signal) or a hang is
reported as such, never as a shader error.  Tool versions go into the
manifest and into every effect's cache key; they are cached per binary
(path, size, mtime) so a no-op ``lantern check`` starts no process at all.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from toolchain.diagnostics import EnvironmentProblem

TIMEOUT_S = float(os.environ.get("LANTERN_TOOL_TIMEOUT", "60"))

# tool -> (Debian package, how to ask its version)
TOOLS = {
    "glslangValidator": ("glslang-tools", ["--version"]),
    "spirv-val": ("spirv-tools", ["--version"]),
    "spirv-cross": ("spirv-cross", ["--revision"]),
}


@dataclass(frozen=True)
class ToolResult:
    returncode: int
    stdout: str
    stderr: str


class ToolFailure(Exception):
    """The tool crashed or hung (not: it reported an error in its input)."""


@cache
def find(tool: str) -> str:
    override = os.environ.get(f"LANTERN_{tool.upper().replace('-', '_')}")
    path = override or shutil.which(tool)
    if not path:
        package = TOOLS[tool][0]
        raise EnvironmentProblem(
            f"{tool} not found on PATH; install the Debian package {package} "
            f"(apt-get install {package}) or run the README's set-up command",
            "FX9001",
        )
    return path


def run(
    tool: str, args: list[str], cwd: Path | None = None, stdin: bytes | None = None
) -> ToolResult:
    exe = find(tool)
    try:
        proc = subprocess.run(
            [exe, *args],
            cwd=cwd,
            input=stdin,
            capture_output=True,
            timeout=TIMEOUT_S,
            check=False,
        )
    except subprocess.TimeoutExpired:
        raise ToolFailure(f"{tool} did not finish within {TIMEOUT_S:g} s and was stopped") from None
    except OSError as exc:
        raise EnvironmentProblem(f"cannot run {exe}: {exc.strerror}", "FX9002") from None
    if proc.returncode < 0:
        try:
            name = signal.Signals(-proc.returncode).name
        except ValueError:
            name = f"signal {-proc.returncode}"
        raise ToolFailure(f"{tool} crashed ({name})")
    return ToolResult(
        proc.returncode,
        proc.stdout.decode("utf-8", "replace"),
        proc.stderr.decode("utf-8", "replace"),
    )


def _cache_file() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "lantern" / "tool-versions.json"


def _ask_version(tool: str) -> str:
    result = run(tool, TOOLS[tool][1])
    text = (result.stdout + result.stderr).strip().splitlines()
    first = text[0].strip() if text else ""
    if tool == "spirv-cross" and ("Debian" in first or not first):
        # The Debian build prints no revision; the package version identifies it.
        dpkg = shutil.which("dpkg-query")
        if dpkg:
            proc = subprocess.run(
                [dpkg, "-W", "-f", "${Version}", "spirv-cross"], capture_output=True, check=False
            )
            if proc.returncode == 0 and proc.stdout:
                return f"spirv-cross {proc.stdout.decode().strip()} (Debian package)"
        return "spirv-cross (unknown revision)"
    return first


@cache
def versions() -> dict[str, str]:
    """Version line of each tool; cached on disk per binary identity."""
    cache_path = _cache_file()
    try:
        stored = json.loads(cache_path.read_text())
    except (OSError, ValueError):
        stored = {}
    out: dict[str, str] = {}
    changed = False
    for tool in TOOLS:
        path = os.path.realpath(find(tool))
        st = os.stat(path)
        key = f"{path}:{st.st_size}:{st.st_mtime_ns}"
        entry = stored.get(tool)
        if (
            isinstance(entry, dict)
            and entry.get("key") == key
            and isinstance(entry.get("version"), str)
        ):
            out[tool] = entry["version"]
            continue
        out[tool] = _ask_version(tool)
        stored[tool] = {"key": key, "version": out[tool]}
        changed = True
    if changed:
        try:
            cache_path.parent.mkdir(parents=True, exist_ok=True)
            tmp = cache_path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(json.dumps(stored, indent=1, sort_keys=True))
            os.replace(tmp, cache_path)
        except OSError:
            pass  # a read-only home only costs the version queries next time
    return out
