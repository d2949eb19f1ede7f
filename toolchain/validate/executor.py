"""Run each backend in its own child process.

An engine that crashes (a driver segfault), hangs or cannot start takes only
its own process down: the parent reports that backend ``unavailable`` (or
its cases failed) with the reason, and the other backend still runs.  The
child is forked before any GL or Vulkan state exists in the parent, renders
every job twice (determinism is part of the verdict) and sends the frames
back through a pipe, with the wall time of each case's first render
(``BackendRun.times``, for the report).

Backend cases (``CASES``), one child per backend:

* gl: ``gl330`` (GLSL 330, core context), ``gl120`` (GLSL 120, compatibility
  context), on OSMesa or EGL;
* gles: ``es300`` (GLSL ES 300) and ``es100`` (GLSL ES 100), on one EGL OpenGL
  ES 3.0+ context (``gl.GLESEngine``);
* vk: ``vk`` (the build's SPIR-V) and ``vk450`` (the build's GLSL 450 compiled
  by ``glslangValidator -V --target-env vulkan1.1``: ``spirv_from_glsl``), on
  lavapipe.

A case gives its engine copies of the jobs whose ``DrawCall.dialect`` is the
case's (``with_dialect``; for vk450 with the compiled SPIR-V in place of the
build's); the caller's DrawCalls are never changed.  A job with a draw whose
dialect the build did not make (not a target) or the compiler skipped
(``DrawCall.glsl[d] == {"skipped": why}``, ES 100) is not rendered in that case:
``BackendRun.skipped`` says why, and the report marks the case unavailable.
"""

from __future__ import annotations

import hashlib
import multiprocessing as mp
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from toolchain.engines.base import Engine, EngineInfo, EngineUnavailable, RenderPass

# backend -> [(case, dialect)]; "spirv" is the build's SPIR-V itself.
CASES = {
    "gl": [("gl330", "330"), ("gl120", "120")],
    "gles": [("es300", "300es"), ("es100", "100es")],
    "vk": [("vk", "spirv"), ("vk450", "450")],
}
SPIRV = "spirv"
# The GLSL dialects the vk engine renders after compiling them to SPIR-V.
VK_GLSL = ("450",)
TIMEOUT_S = 600.0


@dataclass
class BackendRun:
    backend: str
    info: EngineInfo | None = None
    unavailable: str | None = None
    # (scene, case) -> (frame, second frame) or an error message
    frames: dict[tuple[str, str], Any] = field(default_factory=dict)
    errors: dict[tuple[str, str], str] = field(default_factory=dict)
    # (scene, case) -> why the case was not rendered (a dialect not built or skipped)
    skipped: dict[tuple[str, str], str] = field(default_factory=dict)
    # (scene, case) -> seconds the first render took (the second may hit warm caches)
    times: dict[tuple[str, str], float] = field(default_factory=dict)


def make_engine(backend: str, *, gl_context: str = "auto", vk_device: str | None = None) -> Engine:
    """An unopened engine: "gl" (``gl_context``: "auto" | "osmesa" | "egl"), "vk"
    (``vk_device``: a device-name substring, default the CPU rasteriser) or "ref"."""
    if backend == "gl":
        from toolchain.engines.gl import GLEngine

        return GLEngine(gl_context)
    if backend == "gles":
        from toolchain.engines.gl import GLESEngine

        return GLESEngine()
    if backend == "vk":
        from toolchain.engines.vk import VKEngine

        return VKEngine(vk_device)
    if backend == "ref":
        from toolchain.engines.ref import RefEngine

        return RefEngine()
    raise ValueError(f"unknown backend {backend}")


def with_dialect(job: list[RenderPass], dialect: str) -> list[RenderPass]:
    """A copy of ``job`` whose DrawCalls run ``dialect`` (see ``DrawCall.dialect``).
    Shallow: the copies share the vertex, texture and uniform data with ``job``,
    whose own DrawCalls are left as they are."""
    return [replace(rp, draws=[replace(d, dialect=dialect) for d in rp.draws]) for rp in job]


def missing_dialect(job: list[RenderPass], dialect: str) -> str | None:
    """Why ``job`` cannot run ``dialect`` (a draw lacks its GLSL), or None."""
    if dialect == SPIRV:
        return None
    for rp in job:
        for d in rp.draws:
            sources = d.glsl.get(dialect)
            if sources is None:
                return f"the build has no GLSL {dialect} (not among the project's targets)"
            if "skipped" in sources:
                return f"the compiler skipped GLSL {dialect}: {sources['skipped']}"
    return None


_CACHE_ENV = "LANTERN_SPIRV_CACHE"


def _cache_dir() -> Path:
    folder = Path(os.environ.get(_CACHE_ENV) or Path(tempfile.gettempdir()) / "lantern-spirv")
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def compile_glsl(source: str, stage: str) -> bytes:
    """``source`` (Vulkan GLSL) as SPIR-V, by ``glslangValidator -V --target-env
    vulkan1.1 -S stage``; cached by the sha256 of the tool's arguments and the source.
    Raises RuntimeError with glslang's log when it fails."""
    tool = shutil.which("glslangValidator")
    if tool is None:
        raise RuntimeError("glslangValidator is not installed (vk450 compiles GLSL 450 with it)")
    args = ["-V", "--target-env", "vulkan1.1", "-S", stage]
    key = hashlib.sha256("\0".join([*args, source]).encode()).hexdigest()
    folder = _cache_dir()
    cached = folder / f"{key}.spv"
    if cached.is_file():
        return cached.read_bytes()
    with tempfile.TemporaryDirectory(prefix="lantern-glsl-") as tmp:
        src = Path(tmp) / f"shader.{stage}.glsl"
        out = Path(tmp) / "shader.spv"
        src.write_text(source)
        done = subprocess.run(
            [tool, *args, "-o", str(out), str(src)], capture_output=True, text=True, check=False
        )
        if done.returncode != 0 or not out.is_file():
            log = (done.stdout + done.stderr).strip()
            raise RuntimeError(f"glslangValidator rejects the GLSL {stage} shader:\n{log}")
        words = out.read_bytes()
    part = folder / f"{key}.{os.getpid()}.part"
    part.write_bytes(words)
    part.replace(cached)  # atomic: concurrent runs never read half a file
    return words


def spirv_from_glsl(job: list[RenderPass], dialect: str) -> list[RenderPass]:
    """A copy of ``job`` whose DrawCalls carry their ``dialect`` GLSL compiled to
    SPIR-V (``compile_glsl``) as ``spirv``, for the vk engine."""
    return [
        replace(
            rp,
            draws=[
                replace(d, spirv={st: compile_glsl(d.glsl[dialect][st], st) for st in d.spirv})
                for d in rp.draws
            ],
        )
        for rp in job
    ]


def case_job(backend: str, job: list[RenderPass], dialect: str) -> list[RenderPass]:
    """What ``backend`` renders for a case of ``dialect`` (module comment)."""
    out = with_dialect(job, dialect)
    if backend == "vk" and dialect in VK_GLSL:
        out = spirv_from_glsl(out, dialect)
    return out


def ignore_interrupts() -> None:
    """In a forked child: Ctrl-C reaches the whole process group, and the parent alone
    answers it (``lantern: interrupted``, exit 130), so no child prints a traceback."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _child(
    backend: str,
    jobs: dict[str, list[RenderPass]],
    conn: Any,
    gl_context: str = "auto",
    vk_device: str | None = None,
) -> None:
    ignore_interrupts()
    try:
        engine = make_engine(backend, gl_context=gl_context, vk_device=vk_device)
        info = engine.open()
    except EngineUnavailable as exc:
        conn.send(("unavailable", str(exc)))
        return
    except Exception as exc:  # a broken driver stack: report it, do not crash the run
        conn.send(("unavailable", f"{type(exc).__name__}: {exc}"))
        return
    frames: dict[tuple[str, str], Any] = {}
    errors: dict[tuple[str, str], str] = {}
    skipped: dict[tuple[str, str], str] = {}
    times: dict[tuple[str, str], float] = {}
    for name, job in jobs.items():
        for case, dialect in CASES[backend]:
            why = missing_dialect(job, dialect)
            if why is not None:
                skipped[(name, case)] = why
                continue
            try:
                todo = case_job(backend, job, dialect)
                t0 = time.perf_counter()
                first = engine.render_passes(todo).rgba
                times[(name, case)] = time.perf_counter() - t0
                second = engine.render_passes(todo).rgba
                frames[(name, case)] = (first, second)
            except Exception as exc:
                lines = traceback.format_exception_only(type(exc), exc)
                errors[(name, case)] = "".join(lines).strip()
    engine.close()
    conn.send(("ok", info, frames, errors, skipped, times))


def start(
    backend: str,
    jobs: dict[str, list[RenderPass]],
    *,
    gl_context: str = "auto",
    vk_device: str | None = None,
) -> tuple[Any, Any]:
    """Fork the child that renders ``jobs`` on ``backend`` (engine options as for
    ``make_engine``); returns (process, connection) for ``collect``."""
    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(
        target=_child,
        args=(backend, jobs, child, gl_context, vk_device),
        daemon=True,
    )
    proc.start()
    child.close()
    return proc, parent


def collect(backend: str, proc: Any, conn: Any, timeout: float = TIMEOUT_S) -> BackendRun:
    run = BackendRun(backend)
    try:
        if not conn.poll(timeout):
            proc.kill()
            run.unavailable = (
                f"{backend} engine did not finish within {timeout:g} s and was stopped"
            )
            return run
        message = conn.recv()
    except (EOFError, OSError):
        proc.join(10)
        code = proc.exitcode
        if code is not None and code < 0:
            try:
                why = f"crashed ({signal.Signals(-code).name})"
            except ValueError:
                why = f"crashed (signal {-code})"
        else:
            why = f"exited with status {code}"
        run.unavailable = f"{backend} engine process {why}"
        return run
    proc.join(10)
    if message[0] == "unavailable":
        run.unavailable = message[1]
    else:
        _, run.info, run.frames, run.errors, run.skipped, run.times = message
    return run


def progress(text: str) -> None:
    print(f"lantern: {text}", file=sys.stderr, flush=True)
