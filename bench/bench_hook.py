"""Time the pre-commit hook path: ``lantern hook fx-check`` and the CLI's start.

One run, from the repository root::

    .venv/bin/python bench/bench_hook.py [--repeat 7] [--keep]

What it does, in a temporary project (a copy of ``hlsl/`` with its own
``pyproject.toml``; the repository's ``hlsl/`` and ``generated/`` are never
touched):

1. Builds it once (untimed), warming a private tool-version cache
   (``XDG_CACHE_HOME`` in the temporary folder).
2. **One changed effect.**  Each round appends a comment to one effect (which
   changes its input hash, so it compiles again) and times ``lantern hook
   fx-check hlsl/<effect>.fx`` as a subprocess, interpreter start included;
   then does the same change again and times ``lantern build`` for comparison.
   Bare ``python -c pass`` and ``lantern --version`` are timed in the same
   rounds, as the baselines.
3. **Nothing relevant changed.**  With ``LANTERN_GLSLANGVALIDATOR``,
   ``LANTERN_SPIRV_VAL`` and ``LANTERN_SPIRV_CROSS`` pointing at wrapper
   scripts that log each start (their own warmed version cache), it counts the
   processes started by ``fx-check README.md`` (an unrelated file),
   ``fx-check`` on an unchanged effect and include, and ``fx-render
   README.md``; and times the unrelated-file run.
4. **Imports.**  ``python -X importtime -c "import toolchain.cli"`` (sum of the
   self times) and the same for the whole fx-check path, which must import no
   numpy, moderngl or vulkan.

Targets (2 cores): fx-check on one changed effect <= 1 s wall; 0 compiler
processes when nothing relevant changed; no numpy / moderngl / vulkan on the
fx-check path.  Exit status 0 unless something crashed; a missed target
prints MISS.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TOOLS = ("glslangValidator", "spirv-val", "spirv-cross")
HEAVY = ("numpy", "moderngl", "vulkan", "glcontext", "PIL", "flip_evaluator")
CHECK_TARGET_S = 1.0

WRAPPER = """#!/bin/sh
# lantern bench: log this {tool} start, then run the real tool.
echo "{tool} $*" >> "$LANTERN_BENCH_LOG"
exec '{real}' "$@"
"""


def env_var(tool: str) -> str:
    return f"LANTERN_{tool.upper().replace('-', '_')}"


def lantern_cmd() -> list[str]:
    script = Path(sys.executable).parent / "lantern"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "toolchain"]


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def timed(
    argv: list[str], cwd: Path, env: dict[str, str]
) -> tuple[float, subprocess.CompletedProcess[str]]:
    t0 = time.perf_counter()
    proc = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, check=False)
    return time.perf_counter() - t0, proc


def import_times(stderr: str) -> dict[str, tuple[int, int]]:
    """module -> (self us, cumulative us) from ``-X importtime`` output."""
    out = {}
    for line in stderr.splitlines():
        m = re.match(r"import time:\s+(\d+) \|\s+(\d+) \| (\s*)(\S+)", line)
        if m:
            out[m.group(4)] = (int(m.group(1)), int(m.group(2)))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7, help="measurements per figure (>= 3)")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = ap.parse_args()
    repeat = max(3, args.repeat)

    tmp = Path(tempfile.mkdtemp(prefix="lantern-bench-hook-"))
    try:
        project = tmp / "project"
        shutil.copytree(ROOT / "hlsl", project / "hlsl")
        (project / "pyproject.toml").write_text(
            '[tool.lantern]\nsource = "hlsl"\noutput = "generated"\n', encoding="utf-8"
        )
        (project / "README.md").write_text("unrelated\n", encoding="utf-8")
        effects = sorted(p for p in (project / "hlsl").iterdir() if p.suffix.lower() == ".fx")
        if not effects:
            raise SystemExit("bench_hook: hlsl/ has no effect to time")
        effect = next((p for p in effects if p.name == "lamp.fx"), effects[0])
        rel = f"hlsl/{effect.name}"
        includes = sorted(str(p.relative_to(project)) for p in (project / "hlsl").rglob("*.fxh"))

        env = {k: v for k, v in os.environ.items() if not k.startswith("LANTERN_")}
        env["XDG_CACHE_HOME"] = str(tmp / "cache-real")
        real = {}
        for tool in TOOLS:
            path = shutil.which(tool)
            if not path:
                raise SystemExit(f"bench_hook: {tool} not found on PATH")
            real[tool] = os.path.realpath(path)
        log = tmp / "starts.log"
        wrapped = {**env, "XDG_CACHE_HOME": str(tmp / "cache-wrap"), "LANTERN_BENCH_LOG": str(log)}
        (tmp / "wrappers").mkdir()
        for tool in TOOLS:
            w = tmp / "wrappers" / tool
            w.write_text(WRAPPER.format(tool=tool, real=real[tool]))
            w.chmod(0o755)
            wrapped[env_var(tool)] = str(w)

        lantern = lantern_cmd()
        print(f"bench_hook: temporary project {project}")
        print(
            f"  cores: {os.cpu_count()}, python {sys.version.split()[0]}, lantern: {' '.join(lantern)}"
        )
        print(f"  effects: {len(effects)} ({', '.join(p.name for p in effects)}); changed: {rel}")
        _, proc = timed([*lantern, "build"], project, env)
        if proc.returncode != 0:
            sys.stderr.write(proc.stderr)
            raise SystemExit("bench_hook: the project's effects do not build; nothing to time")

        base_text = effect.read_text(encoding="utf-8")
        counter = 0

        def change() -> None:
            nonlocal counter
            counter += 1
            effect.write_text(base_text + f"\n// bench_hook edit {counter}\n", encoding="utf-8")

        check_t, build_t, bare_t, version_t, odd = [], [], [], [], []
        print(f"\nmeasuring ({repeat} rounds, interleaved) ...", flush=True)
        for i in range(repeat):
            t, _ = timed([sys.executable, "-c", "pass"], project, env)
            bare_t.append(t)
            t, _ = timed([*lantern, "--version"], project, env)
            version_t.append(t)
            change()
            t, proc = timed([*lantern, "hook", "fx-check", rel], project, env)
            if proc.returncode != 1 or "1 effect(s) compiled" not in proc.stderr:
                odd.append(
                    f"round {i + 1}: fx-check rc {proc.returncode}: {proc.stderr.strip()[:300]}"
                )
            check_t.append(t)
            change()
            t, proc = timed([*lantern, "build"], project, env)
            if proc.returncode != 0 or " 1 compiled" not in proc.stderr:
                odd.append(
                    f"round {i + 1}: build rc {proc.returncode}: {proc.stderr.strip()[:300]}"
                )
            build_t.append(t)
            print(
                f"  round {i + 1}: fx-check {check_t[-1]:.3f} s, build {build_t[-1]:.3f} s, "
                f"python -c pass {bare_t[-1]:.3f} s, lantern --version {version_t[-1]:.3f} s",
                flush=True,
            )
        for line in odd:
            print(f"  WARNING {line}")
        effect.write_text(base_text, encoding="utf-8")
        timed([*lantern, "build"], project, env)

        # Nothing relevant changed: count the tool starts.
        timed([*lantern, "check"], project, wrapped)  # warms the wrappers' version cache
        counts = {}
        noop_t = []
        runs = {
            "fx-check README.md": ["fx-check", "README.md"],
            f"fx-check {rel} {' '.join(includes)} (unchanged)".replace("  ", " "): [
                "fx-check",
                rel,
                *includes,
            ],
            "fx-render README.md": ["fx-render", "README.md"],
        }
        for label, argv in runs.items():
            log.unlink(missing_ok=True)
            _, proc = timed([*lantern, "hook", *argv], project, wrapped)
            if proc.returncode != 0:
                print(f"  WARNING {label}: rc {proc.returncode}: {proc.stderr.strip()[:300]}")
            counts[label] = len(log.read_text().splitlines()) if log.exists() else 0
        log.unlink(missing_ok=True)
        for _ in range(repeat):
            t, _ = timed([*lantern, "hook", "fx-check", "README.md"], project, wrapped)
            noop_t.append(t)
        noop_starts = len(log.read_text().splitlines()) if log.exists() else 0

        # Imports.
        _, proc = timed(
            [sys.executable, "-X", "importtime", "-c", "import toolchain.cli"], project, env
        )
        cli_imports = import_times(proc.stderr)
        script = f"from toolchain.cli import main; main(['hook', 'fx-check', {rel!r}])"
        change()
        _, proc = timed([sys.executable, "-X", "importtime", "-c", script], project, env)
        path_imports = import_times(proc.stderr)
        effect.write_text(base_text, encoding="utf-8")
        heavy = sorted({m.split(".")[0] for m in path_imports} & set(HEAVY))

        med = statistics.median
        m_check, m_build, m_bare, m_version = (
            med(x) for x in (check_t, build_t, bare_t, version_t)
        )
        m_noop = med(noop_t)
        cli_total = sum(s for s, _ in cli_imports.values()) / 1e6
        path_total = sum(s for s, _ in path_imports.values()) / 1e6
        cli_own = cli_imports.get("toolchain.cli", (0, 0))[1] / 1e6
        print("\nmedians (seconds; min in brackets)")
        print(f"  fx-check, one changed effect    {m_check:7.3f}  [{min(check_t):.3f}]")
        print(f"  lantern build, same change      {m_build:7.3f}  [{min(build_t):.3f}]")
        print(f"  fx-check, unrelated file        {m_noop:7.3f}  [{min(noop_t):.3f}]")
        print(f"  lantern --version               {m_version:7.3f}  [{min(version_t):.3f}]")
        print(f"  python -c pass                  {m_bare:7.3f}  [{min(bare_t):.3f}]")
        print("imports (python -X importtime, sum of self times)")
        print(
            f"  import toolchain.cli            {cli_total:7.3f}  (toolchain.cli cumulative {cli_own:.3f})"
        )
        print(f"  fx-check path, compiling        {path_total:7.3f}  ({len(path_imports)} modules)")
        print("tool processes started, nothing relevant changed")
        for label, n in counts.items():
            print(f"  {label:<44} {n}")
        print(f"  fx-check README.md x{repeat} (timed runs)        {noop_starts}")

        all_zero = not any(counts.values()) and noop_starts == 0
        print("\nratios and targets")
        print(
            f"  fx-check, one changed effect    {m_check:6.3f} s  target <= {CHECK_TARGET_S:g} s  "
            f"{verdict(m_check <= CHECK_TARGET_S)}"
        )
        print(f"  fx-check / python -c pass       {m_check / m_bare:6.1f}x  (information)")
        print(f"  fx-check / lantern --version    {m_check / m_version:6.1f}x  (information)")
        print(
            f"  fx-check / lantern build        {m_check / m_build:6.2f}x  (information; ~1 expected)"
        )
        print(f"  unrelated fx-check / --version  {m_noop / m_version:6.2f}x  (information)")
        print(f"  lantern --version / python      {m_version / m_bare:6.1f}x  (information)")
        print(
            f"  tool processes on a no-op       {sum(counts.values()) + noop_starts}  target 0  "
            f"{verdict(all_zero)}"
        )
        print(
            f"  heavy imports on fx-check path  {', '.join(heavy) or 'none'}  target none  "
            f"{verdict(not heavy)}"
        )
        return 0
    finally:
        if args.keep:
            print(f"\nkept {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
