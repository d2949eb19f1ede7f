"""Time ``lantern build`` / ``lantern check`` against the bare tool invocations.

One run, from the repository root::

    .venv/bin/python bench/bench_build.py [--repeat 5] [--no-corpus] [--jobs N] [--keep]

What it does:

1. Copies ``hlsl/`` (and, unless ``--no-corpus``, the compiler test corpus
   ``tests/corpus/*.fx`` that compiles today) into a temporary project with its
   own ``pyproject.toml``.  The repository's ``hlsl/`` and ``generated/`` are
   never touched.
2. Records one clean build through logging wrappers (``LANTERN_GLSLANGVALIDATOR``,
   ``LANTERN_SPIRV_VAL``, ``LANTERN_SPIRV_CROSS`` point at small ``sh`` scripts
   that save argv and a copy of their working folder, then ``exec`` the real
   tool).  That gives the exact glslangValidator / spirv-val / SPIRV-Cross
   invocations a clean build makes, with their inputs.
3. Repeats, interleaved: the recorded invocations replayed bare in a serial
   loop (``subprocess.run`` each, same argv and cwd), a clean build (fresh
   output folder, ``lantern build`` as a subprocess, interpreter start
   included), a no-op build and a no-op ``lantern check``.  These runs use the
   real tools: the wrappers are not in place while anything is timed.
4. Counts the processes the wrappers see during a no-op build and a no-op
   check (separate, untimed runs).

Targets (2 cores): clean build <= 0.8 x bare serial tool time; no-op check
<= 5 % of a clean build; zero compiler processes in a no-op build or check.

Both the timed runs and the wrapper runs use a private, pre-warmed tool-version
cache (``XDG_CACHE_HOME`` in the temporary folder), as a user's warm
``~/.cache/lantern`` would be; separate caches because the cache is keyed on
the binary's path and the wrappers are different binaries.
Exit status 0 unless something crashed; a missed target prints MISS.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TOOLS = ("glslangValidator", "spirv-val", "spirv-cross")
VERSION_ARGS = (["--version"], ["--revision"])  # toolchain.compile.tools.TOOLS
CLEAN_TARGET = 0.8
NOOP_TARGET = 0.05

WRAPPER = """#!/bin/sh
# lantern bench: log this {tool} invocation, then run the real tool.
d=$(mktemp -d "$LANTERN_BENCH_LOG/XXXXXXXXXX") || exit 97
date +%s%N > "$d/t"
printf '%s' '{tool}' > "$d/tool"
printf '%s' "$PWD" > "$d/cwd"
printf '%s\\0' "$@" > "$d/argv"
if [ -n "$LANTERN_BENCH_SNAPSHOT" ]; then cp -a . "$d/files"; fi
'{real}' "$@"
rc=$?
printf '%s' "$rc" > "$d/rc"
exit $rc
"""


def env_var(tool: str) -> str:
    return f"LANTERN_{tool.upper().replace('-', '_')}"


def real_tools() -> dict[str, str]:
    found = {}
    for tool in TOOLS:
        path = os.environ.get(env_var(tool)) or shutil.which(tool)
        if not path:
            raise SystemExit(f"bench_build: {tool} not found on PATH")
        found[tool] = os.path.realpath(path)
    return found


def lantern_cmd() -> list[str]:
    script = Path(sys.executable).parent / "lantern"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "toolchain"]


@dataclass
class Invocation:
    tool: str
    args: list[str]
    cwd: Path  # the replay copy of the tool's working folder
    t: int
    rc: int = 0  # its exit status in the recording (an optional dialect may fail)


@dataclass
class Bench:
    tmp: Path
    project: Path
    output: Path
    tools: dict[str, str]
    wrappers: dict[str, str]
    jobs: int | None

    def env(self, *, wrapped: bool, log: Path | None = None, snapshot: bool = False) -> dict:
        env = dict(os.environ)
        chosen = self.wrappers if wrapped else self.tools
        for tool in TOOLS:
            env[env_var(tool)] = chosen[tool]
        env["XDG_CACHE_HOME"] = str(self.tmp / ("cache-wrap" if wrapped else "cache-real"))
        env.pop("LANTERN_BENCH_SNAPSHOT", None)
        if log is not None:
            env["LANTERN_BENCH_LOG"] = str(log)
        if snapshot:
            env["LANTERN_BENCH_SNAPSHOT"] = "1"
        return env

    def lantern(
        self, command: str, env: dict, extra: list[str] | None = None
    ) -> tuple[float, subprocess.CompletedProcess[str]]:
        argv = [*lantern_cmd(), command, *(extra or [])]
        if self.jobs is not None and command in ("build", "check"):
            argv += ["--jobs", str(self.jobs)]
        t0 = time.perf_counter()
        proc = subprocess.run(argv, cwd=self.project, env=env, capture_output=True, text=True)
        return time.perf_counter() - t0, proc


def make_project(tmp: Path, corpus: bool) -> tuple[Path, list[str]]:
    project = tmp / "project"
    source = project / "hlsl"
    shutil.copytree(ROOT / "hlsl", source)
    (project / "pyproject.toml").write_text(
        '[tool.lantern]\nsource = "hlsl"\noutput = "generated"\n', encoding="utf-8"
    )
    added: list[str] = []
    corpus_dir = ROOT / "tests" / "corpus"
    if corpus and corpus_dir.is_dir():
        stems = {p.stem for p in source.iterdir() if p.suffix.lower() == ".fx"}
        for p in sorted(corpus_dir.iterdir()):
            target = source / p.name
            if target.exists():
                continue
            if p.is_dir():
                shutil.copytree(p, target)  # include folders
            elif p.suffix.lower() == ".fx" and p.stem not in stems:
                shutil.copy2(p, target)
                stems.add(p.stem)
                added.append(p.name)
    return project, added


def drop_failing(b: Bench, added: list[str]) -> tuple[list[str], list[str]]:
    """Build once with the real tools; remove corpus effects that do not compile."""
    source = b.project / "hlsl"
    dropped: list[str] = []
    env = b.env(wrapped=False)
    for _ in range(4):
        _, proc = b.lantern("build", env, ["--format", "json"])
        if proc.returncode == 0:
            return added, dropped
        try:
            diags = json.loads(proc.stdout or "[]")
        except ValueError:
            diags = []
        bad = {Path(d.get("file", "")).name for d in diags} & set(added)
        if not bad:  # an error in an include, or no JSON: probe each corpus effect alone
            for name in list(added):
                out = b.tmp / "probe" / name
                _, p = b.lantern("compile", env, [str(source / name), "--out", str(out)])
                if p.returncode != 0:
                    bad.add(name)
        if not bad:
            break
        for name in sorted(bad):
            (source / name).unlink()
            added.remove(name)
            dropped.append(name)
    _, proc = b.lantern("build", env)
    if proc.returncode != 0:
        sys.stderr.write(proc.stderr)
        raise SystemExit("bench_build: the project's own effects do not build; nothing to time")
    return added, dropped


def read_log(log: Path) -> list[tuple[str, list[str], Path, int]]:
    entries = []
    for d in sorted(log.iterdir()):
        raw = (d / "argv").read_bytes()
        args = [a.decode() for a in raw.split(b"\0")[:-1]] if raw else []
        entries.append(((d / "tool").read_text(), args, d, int((d / "t").read_text())))
    entries.sort(key=lambda e: e[3])
    return entries


def record(b: Bench) -> tuple[list[Invocation], int]:
    log = b.tmp / "record"
    log.mkdir()
    shutil.rmtree(b.output, ignore_errors=True)
    _, proc = b.lantern("build", b.env(wrapped=True, log=log, snapshot=True))
    if proc.returncode != 0:
        sys.stderr.write(proc.stderr)
        raise SystemExit("bench_build: the recording build failed")
    calls, versions = [], 0
    for tool, args, d, t in read_log(log):
        if args in VERSION_ARGS:
            versions += 1  # version queries: cached, not part of a clean build
            continue
        rc_file = d / "rc"
        rc = int(rc_file.read_text()) if rc_file.is_file() else 0
        calls.append(Invocation(tool, args, d / "files", t, rc))
    return calls, versions


def replay(b: Bench, calls: list[Invocation]) -> tuple[float, dict[str, float]]:
    per_tool = dict.fromkeys(TOOLS, 0.0)
    t_all = time.perf_counter()
    for c in calls:
        t0 = time.perf_counter()
        proc = subprocess.run([b.tools[c.tool], *c.args], cwd=c.cwd, capture_output=True)
        per_tool[c.tool] += time.perf_counter() - t0
        if proc.returncode != c.rc:
            raise SystemExit(
                f"bench_build: replay of {c.tool} {' '.join(c.args)} in {c.cwd} exited "
                f"{proc.returncode}, not {c.rc} as recorded:\n"
                + (proc.stdout + proc.stderr).decode(errors="replace")
            )
    return time.perf_counter() - t_all, per_tool


def expect(proc: subprocess.CompletedProcess[str], what: str, needle: str) -> None:
    if proc.returncode != 0 or needle not in proc.stderr:
        raise SystemExit(
            f"bench_build: {what} did not behave (rc {proc.returncode}, wanted {needle!r}):\n"
            + proc.stderr
        )


def count_processes(b: Bench, command: str) -> int:
    log = b.tmp / f"count-{command}"
    shutil.rmtree(log, ignore_errors=True)
    log.mkdir()
    # Bring the outputs up to date first (a no-op unless the toolchain changed mid-run).
    b.lantern("build", b.env(wrapped=False))
    _, proc = b.lantern(command, b.env(wrapped=True, log=log))
    if proc.returncode not in (0, 1):
        raise SystemExit(f"bench_build: wrapped no-op {command} failed:\n{proc.stderr}")
    if proc.returncode == 1:
        print(f"  WARNING wrapped no-op {command} exited 1: {proc.stderr.strip()[:200]}")
    return len(list(log.iterdir()))


def loadavg() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="measurements per figure (>= 3)")
    ap.add_argument("--no-corpus", action="store_true", help="only hlsl/, not tests/corpus")
    ap.add_argument("--jobs", type=int, default=None, help="passed to lantern build/check")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = ap.parse_args()
    repeat = max(3, args.repeat)

    tmp = Path(tempfile.mkdtemp(prefix="lantern-bench-build-"))
    try:
        tools = real_tools()
        wrap_dir = tmp / "wrappers"
        wrap_dir.mkdir()
        wrappers = {}
        for tool in TOOLS:
            w = wrap_dir / tool
            w.write_text(WRAPPER.format(tool=tool, real=tools[tool]))
            w.chmod(0o755)
            wrappers[tool] = str(w)
        project, added = make_project(tmp, not args.no_corpus)
        b = Bench(tmp, project, project / "generated", tools, wrappers, args.jobs)

        load0 = loadavg()
        print(f"bench_build: temporary project {project}")
        print(f"  cores: {os.cpu_count()}, lantern build --jobs {args.jobs or 'default'}")
        for tool in TOOLS:
            print(f"  {tool}: {tools[tool]}")
        added, dropped = drop_failing(b, added)  # also warms the real-tool version cache
        effects = sorted(p.name for p in (project / "hlsl").iterdir() if p.suffix.lower() == ".fx")
        print(f"  effects: {len(effects)} ({', '.join(effects)})")
        if dropped:
            print(f"  corpus effects left out (do not compile today): {', '.join(dropped)}")

        calls, versions = record(b)
        by_tool = {t: sum(c.tool == t for c in calls) for t in TOOLS}
        print(
            f"  recorded clean build: {len(calls)} tool invocations "
            + ", ".join(f"{t} {n}" for t, n in by_tool.items())
            + f" (+{versions} version queries, excluded: cached in a normal build)"
        )
        n_effects = len(effects)
        t0 = time.perf_counter()
        subprocess.run([*lantern_cmd(), "--version"], capture_output=True, check=True)
        startup = time.perf_counter() - t0

        bare, clean, noop_build, noop_check = [], [], [], []
        per_tool_runs: list[dict[str, float]] = []
        env = b.env(wrapped=False)

        odd: list[str] = []

        def run_builds() -> None:
            shutil.rmtree(b.output, ignore_errors=True)
            t, proc = b.lantern("build", env)
            expect(proc, "clean build", f"{n_effects} compiled")
            clean.append(t)
            t, proc = b.lantern("build", env)
            if proc.returncode != 0:
                expect(proc, "no-op build", " 0 compiled")  # raises
            if " 0 compiled" not in proc.stderr:
                # Either a real cache miss or the toolchain's code changed mid-run
                # (its fingerprint is part of every input hash).
                odd.append(f"round {len(clean)}: no-op build: {proc.stderr.splitlines()[0]}")
            noop_build.append(t)
            t, proc = b.lantern("check", env)
            if proc.returncode not in (0, 1):
                expect(proc, "no-op check", "up to date")  # raises
            if proc.returncode != 0:
                odd.append(f"round {len(clean)}: no-op check found differences (exit 1)")
            noop_check.append(t)

        def run_bare() -> None:
            total, per = replay(b, calls)
            bare.append(total)
            per_tool_runs.append(per)

        print(f"\nmeasuring ({repeat} rounds, bare loop and builds interleaved) ...", flush=True)
        for i in range(repeat):
            if i % 2 == 0:
                run_bare()
                run_builds()
            else:
                run_builds()
                run_bare()
            print(
                f"  round {i + 1}: bare serial {bare[-1]:.3f} s, clean build {clean[-1]:.3f} s, "
                f"no-op build {noop_build[-1]:.3f} s, no-op check {noop_check[-1]:.3f} s",
                flush=True,
            )

        for line in odd:
            print(f"  WARNING {line}")
        procs_build = count_processes(b, "build")
        procs_check = count_processes(b, "check")

        med = statistics.median
        m_bare, m_clean = med(bare), med(clean)
        m_nb, m_nc = med(noop_build), med(noop_check)
        per_tool = {t: med(r[t] for r in per_tool_runs) for t in TOOLS}
        print("\nmedians (seconds; min in brackets)")
        print(
            f"  bare serial tool loop  {m_bare:8.3f}  [{min(bare):.3f}]  ({len(calls)} processes)"
        )
        for t in TOOLS:
            n = by_tool[t]
            each = per_tool[t] / n * 1000 if n else 0.0
            print(f"    {t:<20} {per_tool[t]:8.3f}  ({n} calls, {each:.1f} ms each)")
        print(f"  clean build            {m_clean:8.3f}  [{min(clean):.3f}]")
        print(f"  no-op build            {m_nb:8.3f}  [{min(noop_build):.3f}]")
        print(f"  no-op check            {m_nc:8.3f}  [{min(noop_check):.3f}]")
        print(f"  `lantern --version`    {startup:8.3f}  (interpreter start, for scale)")
        print(f"  load average: {load0} at the start, {loadavg()} at the end")

        r_clean = m_clean / m_bare
        r_check = m_nc / m_clean
        r_build = m_nb / m_clean
        # Paired: each round's own ratio (its runs were adjacent in time), then the median;
        # steadier than the ratio of medians when the machine's load drifts.
        p_clean = med(c / b_ for c, b_ in zip(clean, bare, strict=True))
        p_check = med(k / c for k, c in zip(noop_check, clean, strict=True))
        ok_procs = procs_build == 0 and procs_check == 0
        print("\nratios vs targets")
        print(
            f"  clean build / bare serial tools  {r_clean:6.3f}  target <= {CLEAN_TARGET}  "
            f"{verdict(r_clean <= CLEAN_TARGET)}   (ideal on {os.cpu_count()} cores: "
            f"{1 / (os.cpu_count() or 1):.2f}; per-round median {p_clean:.3f})"
        )
        print(
            f"  no-op check / clean build        {r_check:6.3f}  target <= {NOOP_TARGET}  "
            f"{verdict(r_check <= NOOP_TARGET)}   (per-round median {p_check:.3f})"
        )
        print(f"  no-op build / clean build        {r_build:6.3f}  (information)")
        print(
            f"  compiler processes in no-op      build {procs_build}, check {procs_check}  "
            f"target 0  {verdict(ok_procs)}"
        )
        return 0
    finally:
        if args.keep:
            print(f"\nkept {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
