"""The ``lantern`` command line.

Exit status: 0 success; 1 shader errors, stale outputs or failed validation;
2 usage or environment problems (a missing tool or driver, a bad option).
Heavy modules (numpy, the engines) are imported only by the commands that
need them, so ``lantern check`` starts fast.
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from types import FrameType
from typing import NoReturn

from toolchain import __version__
from toolchain.diagnostics import EnvironmentProblem, LanternError, emit
from toolchain.options import PIXEL_OFFSETS, BuildOptions
from toolchain.validate.options import add_render_arguments


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        sys.stderr.write(f"lantern: error: {message}\n")
        raise SystemExit(2)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--format", choices=("text", "github", "json"), default="text", help="diagnostics format"
    )
    p.add_argument(
        "--sarif", metavar="FILE", type=Path, help="also write the diagnostics as SARIF 2.1.0"
    )


def _defines(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--define",
        "-D",
        action="append",
        default=[],
        metavar="NAME[=VALUE]",
        help="predefine a macro, as fxc /D does (repeatable)",
    )


def _options(args: argparse.Namespace, base: BuildOptions) -> BuildOptions:
    from toolchain.options import parse_define

    try:
        extra = dict(parse_define(d) for d in args.define)
    except ValueError as exc:
        raise EnvironmentProblem(f"--define: {exc}", "FX9000") from None
    return base.with_defines(extra)


def make_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="lantern",
        description="Compile SM2/SM3 HLSL effects to SPIR-V and GLSL, and prove the "
        "translation by rendering. Folders come from [tool.lantern] in the nearest "
        "pyproject.toml (source: default hlsl/, output: default generated/).",
    )
    parser.add_argument("--version", action="version", version=f"lantern {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    b = sub.add_parser("build", help="compile the source folder's effects into the output folder")
    b.add_argument(
        "--jobs", "-j", type=int, default=None, help="parallel tool processes (default: cores)"
    )
    _defines(b)
    _common(b)
    c = sub.add_parser(
        "check", help="exit 1 if the output folder differs from what build would write"
    )
    c.add_argument("--jobs", "-j", type=int, default=None)
    _defines(c)
    _common(c)
    k = sub.add_parser("compile", help="compile one effect from anywhere into DIR")
    k.add_argument("file", type=Path)
    k.add_argument("--out", required=True, type=Path)
    k.add_argument("--jobs", "-j", type=int, default=None)
    k.add_argument(
        "--pixel-offset",
        choices=PIXEL_OFFSETS,
        default="d3d9",
        help="emulate Direct3D 9's pixel centres in the vertex stages (default d3d9)",
    )
    _defines(k)
    _common(k)
    v = sub.add_parser(
        "validate",
        help="render the scenes on gl, gles and vk, judge them against the reference, write the report",
    )
    v.add_argument("scenes", nargs="*", metavar="SCENE")
    v.add_argument("--scene-file", action="append", type=Path, default=[])
    v.add_argument(
        "--effect",
        action="append",
        type=Path,
        default=[],
        metavar="FILE.fx",
        help="validate an effect from anywhere: compiled into a temporary folder, one "
        "automatic scene per technique, judged by the automatic reference",
    )
    v.add_argument(
        "--write-scene",
        type=Path,
        metavar="DIR",
        help="write the automatic scenes as scene files into DIR",
    )
    v.add_argument("--generated", type=Path, help="render the files in DIR as they are")
    add_render_arguments(v)
    v.add_argument(
        "--reference",
        choices=("auto", "model"),
        help="judge every scene by the automatic reference (auto) or by the models the "
        "scenes name (model); default: what each scene says",
    )
    v.add_argument("--repeat", type=int, default=1, help=argparse.SUPPRESS)
    _common(v)
    sub.add_parser("scenes", help="list the validation scenes, name first")
    g = sub.add_parser(
        "guide",
        help="how to draw the outputs in an engine (Markdown); with EFFECT, its layout",
    )
    g.add_argument("effect", nargs="?", metavar="EFFECT", help="a manifest key, e.g. lamp")
    g.add_argument("--generated", type=Path, help="the output folder (default: [tool.lantern])")
    g.add_argument("--scenes", action="store_true", help="print the scene file schema instead")
    sub.add_parser("doctor", help="list the tools and drivers found; exit 1 if one is missing")
    h = sub.add_parser("hook", help="the pre-commit hooks: fx-check FILES..., fx-render FILES...")
    from toolchain.hooks import add_parsers

    add_parsers(h.add_subparsers(dest="hook", required=True, parser_class=_Parser), _common)
    return parser


def _on_interrupt(signum: int, frame: FrameType | None) -> None:
    """Ctrl-C as KeyboardInterrupt, but not inside a weakref callback: Python runs
    those during garbage collection, only prints an exception raised there
    ("Exception ignored in ... weakref.py", a traceback on the terminal) and goes
    on. Such an interrupt is raised 10 ms later, outside it (SIGALRM)."""
    if frame is not None and Path(frame.f_code.co_filename).name in _FINALIZERS:
        signal.setitimer(signal.ITIMER_REAL, 0.01)
        return
    raise KeyboardInterrupt


_FINALIZERS = ("weakref.py", "_weakrefset.py")


@contextmanager
def _interrupts() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers belong to the main thread
        return
    before = {s: signal.signal(s, _on_interrupt) for s in (signal.SIGINT, signal.SIGALRM)}
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        for s, handler in before.items():
            signal.signal(s, handler)


def main(argv: list[str] | None = None) -> int:
    args = make_parser().parse_args(argv)
    try:
        with _interrupts():
            return _dispatch(args)
    except LanternError as exc:
        emit(exc.diagnostics, getattr(args, "format", "text"), getattr(args, "sarif", None))
        return 1
    except EnvironmentProblem as exc:
        sys.stderr.write(f"lantern: error: {exc} [{exc.code}]\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("lantern: interrupted\n")
        return 130


def _dispatch(args: argparse.Namespace) -> int:
    from toolchain.config import load_config

    if args.command == "compile":
        return _compile(args)
    if args.command == "doctor":
        from toolchain import doctor

        return doctor.run()
    config = load_config()
    if args.command in ("build", "check"):
        return _build_or_check(args, config.source, config.output, _options(args, config.build))
    if args.command == "scenes":
        from toolchain.scenes.loader import list_scenes

        for line in list_scenes(config):
            print(line)
        return 0
    if args.command == "guide":
        return _guide(args, config.output)
    if args.command == "validate":
        from toolchain.validate.options import from_args
        from toolchain.validate.run import run_validate

        return run_validate(from_args(args), config)
    if args.command == "hook":
        from toolchain import hooks

        return hooks.run(args, config, lambda diags: emit(diags, args.format, args.sarif))
    raise EnvironmentProblem(f"unknown command {args.command}", "FX9000")


def _build_or_check(
    args: argparse.Namespace, source: Path, output: Path, options: BuildOptions
) -> int:
    from toolchain.build import builder
    from toolchain.frontend.source import display_path

    if args.jobs is not None and args.jobs < 1:
        raise EnvironmentProblem("--jobs must be at least 1", "FX9000")
    if not source.is_dir():
        raise EnvironmentProblem(f"source folder {display_path(source)} does not exist", "FX9011")
    if args.command == "build":
        plan, changed = builder.build(source, output, args.jobs, options)
        if plan.diagnostics:
            raise LanternError(plan.diagnostics)
        emit(plan.warnings, args.format, args.sarif)
        if args.format != "json":
            out = display_path(output)
            n = len(plan.sources)
            what = f"{len(changed)} file(s) written" if changed else "up to date"
            print(
                f"lantern: {n} effect(s), {len(plan.compiled)} compiled, {out}/ {what}",
                file=sys.stderr,
            )
            for rel in changed:
                print(f"  {out}/{rel}", file=sys.stderr)
        return 0
    plan, diff = builder.check(source, output, args.jobs, options)
    if plan.diagnostics:
        raise LanternError(plan.diagnostics)
    out = display_path(output)
    problems = builder.stale_diagnostics(plan, diff, source, output, "run `lantern build`")
    emit(plan.warnings + problems, args.format, args.sarif)
    if args.format != "json" and not problems:
        print(f"lantern: {out}/ is up to date", file=sys.stderr)
    return 1 if problems else 0


def _guide(args: argparse.Namespace, output: Path) -> int:
    from toolchain import guide

    if args.scenes or args.effect is None:
        if args.scenes and args.effect is not None:
            raise EnvironmentProblem("guide: give an EFFECT or --scenes, not both", "FX9000")
        sys.stdout.write(guide.scene_schema() if args.scenes else guide.general())
        return 0
    from toolchain.build.model import read_manifest
    from toolchain.frontend.source import display_path

    folder: Path = args.generated or output
    manifest = read_manifest(folder)
    path = folder / "manifest.json"
    if args.effect not in manifest.effects:
        known = ", ".join(sorted(manifest.effects)) or "none"
        raise EnvironmentProblem(
            f"{display_path(path)} has no effect {args.effect!r} (it has: {known})", "FX9011"
        )
    sys.stdout.write(guide.effect(manifest, args.effect))
    return 0


def _compile(args: argparse.Namespace) -> int:
    from toolchain.build import builder

    path: Path = args.file
    if not path.is_file():
        raise EnvironmentProblem(f"{path}: no such file", "FX9011")
    options = replace(_options(args, BuildOptions()), pixel_offset=args.pixel_offset)
    plan, changed = builder.build_one(path.resolve(), args.out.resolve(), args.jobs, options)
    if plan.diagnostics:
        raise LanternError(plan.diagnostics)
    emit(plan.warnings, args.format, args.sarif)
    print(
        f"lantern: {path} compiled into {args.out}/ ({len(changed)} file(s) written)",
        file=sys.stderr,
    )
    return 0
