"""Finding and running the external tools.

Each tool runs with a timeout (``LANTERN_TOOL_TIMEOUT`` seconds, default
60) in a process group of its own; a crash (killed by a signal, or a wrapper
script exiting 128 + a fatal signal) or a hang is reported as such, never as
a shader error.  ``LANTERN_GLSLANGVALIDATOR``, ``LANTERN_SPIRV_VAL`` and
``LANTERN_SPIRV_CROSS`` name a tool's executable instead of ``PATH``.  Tool versions go into the
manifest and into every effect's cache key; they are cached per binary
(path, size, mtime) so a no-op ``lantern check`` starts no process at all.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import threading
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from toolchain.diagnostics import EnvironmentProblem

DEFAULT_TIMEOUT_S = 60.0


def timeout_s() -> float:
    """Seconds a tool may run: ``LANTERN_TOOL_TIMEOUT``, default 60."""
    text = os.environ.get("LANTERN_TOOL_TIMEOUT", "").strip()
    if not text:
        return DEFAULT_TIMEOUT_S
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not value > 0 or value == float("inf"):
        raise EnvironmentProblem(
            f"LANTERN_TOOL_TIMEOUT={text}: expected a positive number of seconds", "FX9000"
        )
    return value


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
    variable = f"LANTERN_{tool.upper().replace('-', '_')}"
    package = TOOLS[tool][0]
    override = os.environ.get(variable)
    if override:
        if not (os.path.isfile(override) and os.access(override, os.X_OK)):
            raise EnvironmentProblem(
                f"{variable}={override}: no such executable; unset it, or install the Debian "
                f"package {package} (apt-get install {package}) and point it at {tool}",
                "FX9001",
            )
        return os.path.abspath(override)  # tools run in a temporary working directory
    path = shutil.which(tool)
    if not path:
        raise EnvironmentProblem(
            f"{tool} not found on PATH; install the Debian package {package} "
            f"(apt-get install {package}) or run the README's set-up command",
            "FX9001",
        )
    return os.path.abspath(path)


_FATAL = {
    int(sig)
    for sig in (
        signal.SIGSEGV,
        signal.SIGABRT,
        signal.SIGBUS,
        signal.SIGILL,
        signal.SIGFPE,
        signal.SIGKILL,
    )
}


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


_slots: threading.BoundedSemaphore | None = None


def set_parallelism(jobs: int) -> None:
    """At most ``jobs`` tool processes at once in this process, however many
    threads the build uses (a build parallelises effects, passes and dialects)."""
    global _slots
    _slots = threading.BoundedSemaphore(max(1, jobs))


def run(
    tool: str, args: list[str], cwd: Path | None = None, stdin: bytes | None = None
) -> ToolResult:
    if _slots is None:
        return _run(tool, args, cwd, stdin)
    with _slots:
        return _run(tool, args, cwd, stdin)


def _run(tool: str, args: list[str], cwd: Path | None, stdin: bytes | None) -> ToolResult:
    exe = find(tool)
    limit = timeout_s()
    try:
        # A session of its own, so a timeout stops the tool and anything it started.
        proc = subprocess.Popen(
            [exe, *args],
            cwd=cwd,
            stdin=subprocess.PIPE if stdin is not None else subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            start_new_session=True,
        )
    except OSError as exc:
        raise EnvironmentProblem(f"cannot run {exe}: {exc.strerror}", "FX9002") from None
    try:
        out, err = proc.communicate(stdin, timeout=limit)
    except subprocess.TimeoutExpired:
        _kill(proc)
        raise ToolFailure(f"{tool} did not finish within {limit:g} s and was stopped") from None
    except BaseException:
        _kill(proc)
        raise
    if proc.returncode < 0:
        raise ToolFailure(f"{tool} crashed ({_signal_name(-proc.returncode)})")
    if proc.returncode - 128 in _FATAL:
        # A shell wrapper reports its child's fatal signal as 128 + N.
        raise ToolFailure(f"{tool} crashed ({_signal_name(proc.returncode - 128)})")
    return ToolResult(
        proc.returncode, out.decode("utf-8", "replace"), err.decode("utf-8", "replace")
    )


def _kill(proc: subprocess.Popen[bytes]) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except OSError:
        proc.kill()
    proc.communicate()


def _cache_file() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "lantern" / "tool-versions.json"


def version_of(tool: str) -> str:
    """The tool's version line, asked now (``versions`` caches all three)."""
    return _ask_version(tool)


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
    timeout_s()  # a bad LANTERN_TOOL_TIMEOUT is reported by every build, not just some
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
        try:
            out[tool] = _ask_version(tool)
        except ToolFailure as exc:
            # Not fatal here: the compile that needs the tool reports the
            # failure against the pass it was compiling.  Never cached.
            out[tool] = f"unknown ({exc})"
            continue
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
