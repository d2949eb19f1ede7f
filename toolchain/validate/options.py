"""What a validation run is asked to do: ``ValidateOptions``, and the command-line
options that make it, shared by ``lantern validate`` and the ``fx-render`` hook.

argparse stops here: ``from_args`` turns a parsed namespace into the frozen
options, and the executor (``validate.run``) reads only the options.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

from toolchain.diagnostics import EnvironmentProblem

# gles (EGL OpenGL ES) runs wherever the gl engine runs on EGL: Mesa's libEGL, which
# Debian's libegl1 depends on.
BACKENDS = ("gl", "gles", "vk")


@dataclass(frozen=True)
class ValidateOptions:
    scenes: tuple[str, ...] = ()  # scene names (default: every scene)
    scene_files: tuple[Path, ...] = ()  # scene files from anywhere
    effects: tuple[Path, ...] = ()  # --effect: effects from anywhere, automatic scenes
    generated: Path | None = None  # render these files as they are
    backends: tuple[str, ...] = BACKENDS
    gl_context: str = "auto"  # auto | osmesa | egl
    vk_device: str | None = None  # a Vulkan device name (default: the first)
    report: Path | None = None  # the report folder (default: the project's)
    allow_missing: tuple[str, ...] = ()  # backends that may fail to start
    reference: str | None = None  # auto | model: override every scene's
    write_scene: Path | None = None  # write the automatic scenes here
    format: str = "text"  # text | github | json: how verdicts are printed
    sarif: Path | None = None
    # The fx-render hook: exactly ``scenes`` (maybe none) plus the automatic scenes of
    # these effect sources (the changed effects no scene file renders).
    chosen: bool = False
    auto_for: tuple[str, ...] = ()


def add_render_arguments(p: argparse.ArgumentParser) -> None:
    """The options ``validate`` and ``fx-render`` share."""
    p.add_argument(
        "--backends", default=",".join(BACKENDS), help=f"comma-separated: {', '.join(BACKENDS)}"
    )
    p.add_argument("--gl-context", choices=("auto", "osmesa", "egl"), default="auto")
    p.add_argument(
        "--report",
        type=Path,
        help="report folder (default: [tool.lantern] report, else build/report)",
    )
    p.add_argument(
        "--allow-missing",
        action="append",
        default=[],
        choices=BACKENDS,
        help="a backend that cannot start does not fail the run",
    )


def backends(text: str) -> tuple[str, ...]:
    chosen = tuple(b.strip() for b in text.split(",") if b.strip())
    for b in chosen:
        if b not in BACKENDS:
            raise EnvironmentProblem(
                f"--backends: unknown backend {b!r} ({', '.join(BACKENDS)})", "FX9000"
            )
    return chosen


def from_args(args: argparse.Namespace) -> ValidateOptions:
    """The options of a parsed ``lantern validate`` or ``lantern hook fx-render``."""
    return ValidateOptions(
        scenes=tuple(getattr(args, "scenes", ()) or ()),
        scene_files=tuple(getattr(args, "scene_file", ()) or ()),
        effects=tuple(getattr(args, "effect", ()) or ()),
        generated=getattr(args, "generated", None),
        backends=backends(args.backends),
        gl_context=args.gl_context,
        report=args.report,
        allow_missing=tuple(args.allow_missing),
        reference=getattr(args, "reference", None),
        write_scene=getattr(args, "write_scene", None),
        format=args.format,
        sarif=args.sarif,
    )
