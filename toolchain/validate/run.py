"""``lantern validate``: the executor.

scenes → DrawCalls (``draw``) → gl and vk in child processes, ref here
(``executor``) → verdicts (``toolchain.compare``) → report
(``toolchain.report``).  Exit 0 when every case passes (warnings included),
1 when any fails, 2 when a backend could not start and ``--allow-missing``
does not name it, or for usage errors.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from toolchain import __version__
from toolchain.build.model import EffectEntry
from toolchain.compare.judge import cross, reference_u8_float
from toolchain.compare.tolerance import Tolerance
from toolchain.config import Config
from toolchain.diagnostics import Coord, Diagnostic, EnvironmentProblem, LanternError, emit
from toolchain.engines.base import RenderPass
from toolchain.engines.ref.hlsl import interpreter
from toolchain.frontend.source import display_path
from toolchain.report.images import heatmap, png_bytes
from toolchain.report.page import link, suspect_reference, uncovered
from toolchain.report.states import state_rows
from toolchain.report.writer import page_from, write_report
from toolchain.scenes.loader import BLOOM_EFFECT, Scene, load_scenes, scene_files
from toolchain.validate import executor
from toolchain.validate.draw import (
    BLOOM_TECHNIQUES,
    Generated,
    build_job,
    load_generated,
    verify_hashes,
)
from toolchain.validate.executor import BackendRun
from toolchain.validate.judging import FULL_SCALE_LSB, JudgeTask, Judging, judge_all
from toolchain.validate.options import ValidateOptions
from toolchain.validate.references import NONE, EffectSource


def select_scenes(args: ValidateOptions, config: Config) -> list[Scene]:
    paths = list(scene_files(config)) if not args.scene_files else []
    # One rule for files named on the command line (as `lantern compile FILE`): a
    # missing one is a usage problem, exit 2; what is wrong inside a file is exit 1.
    for p in args.scene_files:
        if not p.is_file():
            raise EnvironmentProblem(f"{p}: no such scene file", "FX9011")
    paths += [p.resolve() for p in args.scene_files]
    scenes = load_scenes(paths)
    if args.scenes or args.chosen:
        by_name = {s.name: s for s in scenes}
        missing = [n for n in args.scenes if n not in by_name]
        if missing:
            raise EnvironmentProblem(
                f"unknown scene(s) {', '.join(missing)}; `lantern scenes` lists them", "FX6005"
            )
        scenes = [by_name[n] for n in args.scenes]
    if not scenes and not args.chosen and not (config.auto_scenes and not args.scene_files):
        raise EnvironmentProblem(f"no scenes found in {display_path(config.scenes)}", "FX6005")
    return scenes


def _technique_line(path: Path, technique: str) -> int:
    """The line of ``technique <name>`` in an effect, so CI annotations land on the .fx."""
    return _find_technique(path, technique) or 1


def _find_technique(path: Path, technique: str) -> int | None:
    """The line of ``technique <name>`` in a file, None when it is not there."""
    import re

    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return None
    m = re.search(rf"^[ \t]*technique[ \t]+{re.escape(technique)}\b", text, re.M | re.I)
    return text.count("\n", 0, m.start()) + 1 if m else None


def case_diagnostics(
    scenes: list[Scene], cases: list[dict[str, Any]], config: Config
) -> list[Diagnostic]:
    """Failed and unavailable cases as diagnostics on the effect's technique line
    (for --format github|json and --sarif)."""

    by_name = {s.name: s for s in scenes}
    out = []
    for c in cases:
        if c["status"] not in ("fail", "unavailable"):
            continue
        obj = by_name[c["scene"]].objects[0]
        path = config.source / obj.effect
        coord = Coord(display_path(path), _technique_line(path, obj.technique), 1)
        what = "fails" if c["status"] == "fail" else "could not run"
        message = f"scene {c['scene']} {what} on {c['backend']}: {'; '.join(c['reasons'])}"
        if c["status"] == "fail":
            out.append(Diagnostic(coord, message, "FX7001"))
        elif c.get("skipped"):  # a dialect the build has not made: not a failure (exit 0)
            out.append(Diagnostic(coord, message, "FX7002", "warning"))
        else:  # the backend could not start: exit 2
            out.append(Diagnostic(coord, message, "FX7002"))
    return out


def _refuse_stale(config: Config) -> None:
    """The project's generated files must be what the source builds today, or the
    report would vouch for old outputs (``--generated DIR`` renders files as they are)."""
    from toolchain.build import builder

    if not config.source.is_dir():
        return
    plan, diff = builder.check(config.source, config.output, None, config.build)
    if plan.diagnostics:
        raise LanternError(plan.diagnostics)
    if diff and builder.only_retooled(plan, diff):
        # The outputs the game ships, from today's sources, built on a machine with
        # other tool versions: they are what is to be proved, so they are rendered.
        change = next(iter(plan.retooled.values()))
        executor.progress(
            f"{display_path(config.output)}/ was built with other tool versions ({change}); "
            "validating it as it is"
        )
        return
    if diff:
        todo = "run `lantern build` before validating (or pass --generated DIR)"
        stale = builder.stale_diagnostics(plan, diff, config.source, config.output, todo)
        # What blocks validating is what changed; other tool versions alone do not.
        raise LanternError([d for d in stale if d.code != "FX0003"])


def _reference(engine: Any, job: list[RenderPass], scene: Scene) -> Any:
    """The reference frame of a job; a model that raises is an error at the scene."""
    try:
        return engine.render_passes(job)
    except LanternError:
        raise
    except Exception as exc:  # a user's model (or a bug): say which scene, no traceback
        models = ", ".join(dict.fromkeys(d.reference for rp in job for d in rp.draws))
        raise LanternError.at(
            Coord(scene.display, 1, 1),
            f"reference {models} raised {type(exc).__name__}: {exc}",
            "FX6022",
        ) from None


def _stability(job: list[RenderPass], shift: float) -> list[Any] | None:
    """The stability run of a job judged by the automatic reference: its float32
    evaluation on the geometry shifted by ±``shift`` px (see compare/tolerance.py);
    None for a job of hand-written models only."""
    from dataclasses import replace

    from toolchain.engines.ref import RefEngine
    from toolchain.engines.ref.hlsl.auto import AutoModel

    if not any(isinstance(d.model, AutoModel) for rp in job for d in rp.draws):
        return None
    job32 = [
        replace(
            rp,
            draws=[
                replace(d, model=d.model.with_precision(np.float32))
                if isinstance(d.model, AutoModel)
                else d
                for d in rp.draws
            ],
        )
        for rp in job
    ]
    out = []
    # Each axis on its own: GL renders its frame bottom-up, so a pixel centre that
    # lies exactly on a discontinuity can round one way in y and the other in x.
    for offset in ((shift, 0.0), (-shift, 0.0), (0.0, shift), (0.0, -shift)):
        engine = RefEngine({"offset": offset})
        out.append(engine.render_passes(job32).rgba)
    return out


def _lod_band(job: list[RenderPass], delta: float) -> list[Any] | None:
    """The LOD band of a job whose textures' sampling depends on the LOD (a mip
    chain, or min != mag filters): the reference again with every derivative
    LOD moved by -``delta`` and +``delta``; and the derivative band of a job
    whose automatic reference reaches ddx/ddy/fwidth: again with coarse
    derivatives from the quads' top-left and bottom-right, the pixels whose
    derivatives are undefined (a quad split by control flow) rendered 0 in one
    and 1 in the other (compare/tolerance.py); None when neither applies."""
    from toolchain.engines import mips
    from toolchain.engines.ref import RefEngine

    def lod_dependent(t: Any) -> bool:
        return mips.has_mips(t) or (t.kind != "cube" and t.min_filter != t.mag_filter)

    options: list[dict[str, Any]] = []
    if any(lod_dependent(t) for rp in job for d in rp.draws for t in d.textures):
        options += [{"lod_shift": shift} for shift in (-delta, delta)]
    if any(getattr(d.model, "derivatives", False) for rp in job for d in rp.draws):
        options += [
            {"coarse_derivatives": (0, 0), "undefined_derivatives": 0.0},
            {"coarse_derivatives": (1, 1), "undefined_derivatives": 1.0},
        ]
    if not options:
        return None
    return [RefEngine(o).render_passes(job).rgba for o in options]


# At most this many filtered read sites get a tap band (one reference each): a
# blur's dozen taps average their rounding away; the amplifying shaders that
# need it read once to four times.
MAX_TAP_SITES = 4


def _tap_band(job: list[RenderPass], ref: Any, sites: set[Coord]) -> list[Any] | None:
    """The tap band of an automatic reference whose shader reads filtered textures
    (compare/tolerance.py): each read site's reads one 8-bit step higher, then one
    lower, in turn (``interpreter.PERTURBED``); a pixel may then be off the
    reference by the sum over the sites of the most either moved it.  None
    without sites, or with too many."""
    from toolchain.engines.ref import RefEngine

    if not sites or len(sites) > MAX_TAP_SITES:
        return None
    spread = np.zeros_like(ref)
    try:
        for site in sorted(sites):
            moved = np.zeros_like(ref)
            for steps in (1.0, -1.0):
                interpreter.PERTURBED = (site, steps)
                moved = np.maximum(moved, np.abs(RefEngine().render_passes(job).rgba - ref))
            spread += moved
    finally:
        interpreter.PERTURBED = None
    return [ref - spread, ref + spread]


def _blank(rgba: Any, clear: tuple[float, ...]) -> bool:
    ref8 = np.round(reference_u8_float(rgba))
    clear8 = np.round(np.clip(np.asarray(clear), 0, 1) * 255)
    return bool(np.all(np.abs(ref8 - clear8) <= 0.5))


def _write_scenes(folder: Path, scenes: list[Scene]) -> None:
    """``--write-scene DIR``: the automatic scenes as scene files, to rerun or edit."""
    from toolchain.atomic import write_atomic

    for s in scenes:
        assert s.text is not None
        write_atomic(folder / (s.name.replace("/", "__") + ".toml"), s.text.encode())
    executor.progress(f"wrote {len(scenes)} scene file(s) to {display_path(folder)}")


def _baseline(name: str, runs: dict[str, Any], scene: Scene) -> tuple[str, Any] | None:
    """For a scene without a reference: the first backend case that rendered it
    (vk, else gl330, else gl120) as a Frame the others are judged against."""
    from toolchain.compare.judge import coverage_of
    from toolchain.engines.base import Frame

    for backend, case in (("vk", "vk"), ("gl", "gl330"), ("gl", "gl120")):
        r = runs.get(backend)
        if r is not None and (name, case) in r.frames:
            frame = r.frames[(name, case)][0]
            covered = coverage_of(frame, scene.clear_color)
            primitive = np.where(covered, 0, -1)
            return case, Frame(
                rgba=frame.astype(np.float64) / 255.0, coverage=covered, primitive=primitive
            )
    return None


def run_validate(args: ValidateOptions, config: Config) -> int:
    """Validate what ``args`` asks for; the exit status (see the module comment)."""
    started = time.monotonic()
    backends = list(args.backends)
    holder = tempfile.TemporaryDirectory(prefix="lantern-validate-")
    try:
        units, folder, compile_errors = _units(args, config, Path(holder.name))
        return _run_units(args, config, started, backends, units, folder, compile_errors)
    finally:
        holder.cleanup()


# What one scene is rendered from: the scene, the generated files it binds to,
# and the source effects its automatic reference reads.
Unit = tuple[Scene, Generated, EffectSource]


def _units(
    args: ValidateOptions, config: Config, tmp: Path
) -> tuple[list[Unit], Path, list[Diagnostic]]:
    """The scenes to validate: ``--effect`` files (compiled into ``tmp``, one
    automatic scene per technique and pass), else the project's scene files
    plus automatic scenes for the techniques none of them covers."""
    from toolchain.build import builder

    if args.effects:
        units: list[Unit] = []
        errors: list[Diagnostic] = []
        for k, path in enumerate(args.effects):
            if not path.is_file():
                raise EnvironmentProblem(f"{path}: no such effect file", "FX9011")
            out = tmp / f"effect{k}"
            plan, _ = builder.build_one(path.resolve(), out, None, config.build)
            if plan.diagnostics:
                errors.extend(plan.diagnostics)
                continue
            gen = load_generated(out)
            effects = EffectSource(replace(config, source=path.resolve().parent))
            for key, entry in gen.manifest.effects.items():
                units += [
                    (scene, gen, effects)
                    for scene in _auto_scenes(key, entry, path.resolve().parent, gen, effects)
                ]
        return units, tmp, errors
    scenes = select_scenes(args, config)
    folder = (args.generated or config.output).resolve()
    if not args.generated:
        _refuse_stale(config)
    gen = load_generated(folder)
    if args.generated:
        odd = verify_hashes(gen)
        if odd:
            executor.progress(
                f"warning: {len(odd)} file(s) in {display_path(folder)} differ from the manifest "
                f"(rendering them as they are): {', '.join(odd[:4])}{' …' if len(odd) > 4 else ''}"
            )
    effects = EffectSource(config)
    units = [(s, gen, effects) for s in scenes]
    wanted = set(args.auto_for)
    if config.auto_scenes and not args.scene_files and (wanted or not (args.scenes or args.chosen)):
        # Every technique no scene file covers gets an automatic scene (a project
        # without scene files is validated entirely so); the hook names the effects.
        covered = {(o.effect, o.technique) for s in scenes for o in s.objects}
        covered |= {(BLOOM_EFFECT, t) for s in scenes if s.bloom for t in BLOOM_TECHNIQUES}
        for key, entry in gen.manifest.effects.items():
            if wanted and entry.source not in wanted:
                continue
            for scene in _auto_scenes(key, entry, config.source, gen, effects):
                obj = scene.objects[0]
                if (obj.effect, obj.technique) not in covered:
                    units.append((scene, gen, effects))
    if not units:
        raise EnvironmentProblem(
            f"nothing to validate: no scenes in {display_path(config.scenes)} and no effects "
            f"built in {display_path(folder)}",
            "FX6005",
        )
    return units, folder, []


def _auto_scenes(
    key: str, entry: EffectEntry, root: Path, gen: Generated, effects: EffectSource
) -> list[Scene]:
    """The automatic scenes of a built effect; of each one's candidate geometries
    the first whose reference covers at least ``MIN_COVERAGE`` of the target
    (else the one that covers most)."""
    from toolchain.scenes.auto import scenes_for
    from toolchain.scenes.loader import scene_from_text

    display = display_path(root / entry.source)
    out = []
    for name, texts in scenes_for(key, entry):
        path = root / "scenes" / (name.replace("/", "__") + ".toml")
        where = f"{display} (automatic scene {name})"
        candidates = [scene_from_text(t, path, where, auto=True) for t in texts]
        best, best_cover = candidates[0], -1.0
        for scene in candidates if len(candidates) > 1 else []:
            cover = _coverage(scene, gen, effects)
            if cover > best_cover:
                best, best_cover = scene, cover
            if cover >= MIN_COVERAGE:
                break
        out.append(best)
    return out


MIN_COVERAGE = 0.1  # of the target, for an automatic scene's geometry to be kept


def _coverage(scene: Scene, gen: Generated, effects: EffectSource) -> float:
    """How much of a small render of ``scene`` its reference covers (0 if it cannot bind)."""
    from toolchain.engines.ref import RefEngine

    small = replace(scene, width=32, height=24)
    try:
        job, _ = build_job(small, gen, effects)
        frame = RefEngine({"threads": 1}).render_passes(job)
    except Exception:  # any candidate that cannot be drawn is just not chosen
        return 0.0
    assert frame.coverage is not None
    return float(frame.coverage.mean())


def _difference_png(a: Any, b: Any) -> bytes:
    """|a − b| of two backends' frames (the largest channel, in LSB) as a heatmap
    scaled as the cases' difference images, so the two read alike."""
    d = np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=-1).astype(np.float64)
    return png_bytes(heatmap(d, FULL_SCALE_LSB))


def _drawn(scene: Scene) -> list[tuple[str, str]]:
    """(effect, technique) of each technique a scene draws, its objects' then its
    bloom chain's, each once."""
    pairs = [(o.effect, o.technique) for o in scene.objects]
    if scene.bloom is not None:
        pairs += [(BLOOM_EFFECT, t) for t in BLOOM_TECHNIQUES]
    return list(dict.fromkeys(pairs))


def _sources(scene: Scene, root: Path, gen: Generated) -> list[tuple[str, str, Path, int]]:
    """``_drawn`` with where each technique is written: the .fx (under ``root``) or,
    when the technique is not in it, the first of its includes that has it."""
    includes = {e.source: e.includes for e in gen.manifest.effects.values()}
    out = []
    for effect, technique in _drawn(scene):
        for path in [root / effect, *(root / i for i in includes.get(effect, ()))]:
            line = _find_technique(path, technique)
            if line is not None:
                out.append((effect, technique, path, line))
                break
        else:  # not found (a macro-made technique name): the effect's first line
            out.append((effect, technique, root / effect, 1))
    return out


def _coverage_of(units: list[Unit], scenes: list[Scene]) -> dict[str, Any]:
    """How many techniques the built effects have, and those no scene of this run draws
    (a run of named scenes, or a project with ``auto_scenes = false``, leaves some)."""
    drawn = {pair for s in scenes for pair in _drawn(s)}
    built: list[tuple[str, str]] = []
    for gen in {id(u[1]): u[1] for u in units}.values():
        built += [(e.source, t.name) for e in gen.manifest.effects.values() for t in e.techniques]
    return {"techniques": len(dict.fromkeys(built)), "uncovered": uncovered(built, drawn)}


@dataclass
class _References:
    """What the reference engine made for the scenes it judges, by scene name."""

    refs: dict[str, Any] = field(default_factory=dict)  # the reference Frame
    times: dict[str, float] = field(default_factory=dict)  # seconds it took
    edges: dict[str, Any] = field(default_factory=dict)  # post-processed: the scene pass's
    alternatives: dict[str, list[Any]] = field(default_factory=dict)  # the stability run
    bands: dict[str, list[Any]] = field(default_factory=dict)  # the LOD and tap bands


def _references(
    ref_engine: Any,
    jobs: dict[str, list[RenderPass]],
    by_scene: dict[str, Scene],
    cross_only: set[str],
    broken: dict[str, list[str]],
) -> _References:
    """Render every judged scene's reference and its bands; an automatic scene whose
    reference cannot be made joins ``broken`` (a scene file's error is raised)."""
    from toolchain.engines.ref import raster

    out = _References()
    for name, job in jobs.items():
        if name in cross_only:
            continue
        executor.progress(f"reference {name}")
        raster.PROGRESS = lambda text, name=name: executor.progress(f"reference {name}: {text}")
        interpreter.READS = set()  # the filtered reads' call sites, for the tap band
        try:
            t0 = time.perf_counter()
            out.refs[name] = _reference(ref_engine, job, by_scene[name])
            out.times[name] = time.perf_counter() - t0
        except LanternError as exc:
            if not by_scene[name].auto:
                raise
            broken[name] = [str(d) for d in exc.diagnostics]
            continue
        finally:
            sites, interpreter.READS = interpreter.READS, None
        if len(job) > 1:
            # Post-processing: the final pass is one quad, so the edges that matter
            # are the scene pass's; render it alone for its primitive map.
            first = job[0]
            alone = ref_engine.render_passes(
                [RenderPass("frame", first.width, first.height, first.clear_color, first.draws)]
            )
            out.edges[name] = alone.primitive
        stable = _stability(job, Tolerance().stability_shift_px)
        if stable is not None:
            executor.progress(f"reference {name}: stability run (float32, ±1/256 px in x and in y)")
            out.alternatives[name] = stable
        lod = _lod_band(job, Tolerance().lod_band)
        if lod is not None:
            executor.progress(f"reference {name}: LOD band (±{Tolerance().lod_band:g})")
            out.bands[name] = lod
        taps = _tap_band(job, out.refs[name].rgba, sites or set())
        if taps is not None:
            executor.progress(f"reference {name}: tap band ({len(sites or ())} filtered read(s))")
            out.bands[name] = [*out.bands.get(name, []), *taps]
    raster.PROGRESS = None
    return out


def _build_jobs(
    units: list[Unit], reference: str | None
) -> tuple[dict[str, list[RenderPass]], dict[str, list[str]]]:
    """Each scene's render job; automatic scenes that cannot be made, with why (a
    scene file's errors are raised together)."""
    jobs: dict[str, list[RenderPass]] = {}
    errors: list[Diagnostic] = []
    broken: dict[str, list[str]] = {}
    for s, g, effects in units:
        try:
            jobs[s.name], warnings = build_job(s, g, effects, reference)
        except LanternError as exc:
            if s.auto:
                broken[s.name] = [str(d) for d in exc.diagnostics]
                continue
            errors.extend(exc.diagnostics)
            continue
        for w in warnings:
            executor.progress(f"warning: {s.display}: {w}")
    if errors:
        raise LanternError(errors)
    return jobs, broken


def _judge_tasks(
    scenes: list[Scene],
    runs: dict[str, BackendRun],
    skip: set[str],
) -> list[JudgeTask]:
    """One task per rendered case of every scene not in ``skip``."""
    tasks: list[JudgeTask] = []
    for s in scenes:
        if s.name in skip:
            continue
        for b, r in runs.items():
            raw_bits = r.info.details.get("subTexelPrecisionBits") if r.info is not None else None
            bits = int(raw_bits) if raw_bits is not None and str(raw_bits).isdigit() else None
            for case, _ in executor.CASES[b]:
                if (s.name, case) in r.frames:
                    tasks.append(JudgeTask(s, case, bits, r.frames[(s.name, case)]))
    return tasks


def _not_judged(status: str, reasons: list[str], **extra: Any) -> dict[str, Any]:
    """A case entry's verdict when no frame was judged."""
    return dict(
        status=status, reasons=reasons, max_abs_error=None, mean_abs_error=None, metrics={}, **extra
    )


def _devices(runs: dict[str, BackendRun], ref_info: Any) -> dict[str, Any]:
    devices: dict[str, Any] = {}
    for b, r in runs.items():
        devices[b] = (
            {"unavailable": r.unavailable}
            if r.unavailable or r.info is None
            else {"renderer": r.info.renderer, "version": r.info.version, "details": r.info.details}
        )
    devices["ref"] = {
        "renderer": ref_info.renderer,
        "version": ref_info.version,
        "details": ref_info.details,
    }
    return devices


def _run_units(
    args: ValidateOptions,
    config: Config,
    started: float,
    backends: list[str],
    units: list[Unit],
    folder: Path,
    compile_errors: list[Diagnostic],
) -> int:
    if compile_errors:
        emit(compile_errors)  # the effects that did not compile; the others still run
    scenes = [u[0] for u in units]
    if args.write_scene is not None:
        _write_scenes(args.write_scene, [s for s in scenes if s.auto])
    gen = units[0][1] if units else None
    jobs, broken = _build_jobs(units, args.reference)
    children = {}
    for b in backends:
        executor.progress(
            f"starting {b} ({', '.join(c for c, _ in executor.CASES[b])}) on {len(jobs)} scene(s)"
        )
        children[b] = executor.start(b, jobs, gl_context=args.gl_context, vk_device=args.vk_device)
    ref_engine = executor.make_engine("ref")
    ref_info = ref_engine.open()
    by_scene = {s.name: s for s in scenes}
    # reference = "none": no reference; the backends are judged against one
    # of them (the baseline), the weaker check (a mistranslation every backend
    # shares goes unseen).
    cross_only = {
        name
        for name, job in jobs.items()
        if any(d.reference == NONE for rp in job for d in rp.draws)
    }
    made = _references(ref_engine, jobs, by_scene, cross_only, broken)
    refs = made.refs
    runs = {b: executor.collect(b, *children[b]) for b in backends}
    for b, r in runs.items():
        if r.unavailable:
            executor.progress(f"{b} unavailable: {r.unavailable}")
    baselines: dict[str, str] = {}
    for name in cross_only:
        found = _baseline(name, runs, by_scene[name])
        if found is not None:
            baselines[name], refs[name] = found
    tol = Tolerance()
    unjudged = set(broken) | (cross_only - set(baselines))
    tasks = _judge_tasks(scenes, runs, unjudged)
    judged = judge_all(Judging(tasks, refs, made.edges, made.alternatives, jobs, tol, made.bands))
    cases: list[dict[str, Any]] = []
    crosses: list[dict[str, Any]] = []
    images: dict[str, bytes] = {}
    page_scenes: list[dict[str, Any]] = []
    doc_scenes: list[dict[str, Any]] = []
    report_dir = (args.report or config.report).resolve()
    bound = {u[0].name: u for u in units}
    for s in scenes:
        ref = refs.get(s.name)  # none: a scene without reference whose backends all failed
        if ref is not None:
            ref8 = np.round(reference_u8_float(ref.rgba)).astype(np.uint8)
            images[f"images/{s.name}/reference.png"] = png_bytes(ref8)
        scene_cases = []
        outputs: dict[str, Any] = {}
        band = None
        for b in backends:
            r = runs[b]
            for case, _ in executor.CASES[b]:
                key = (s.name, case)
                entry: dict[str, Any] = {"scene": s.name, "backend": case, "images": {}}
                if s.name in broken:
                    entry.update(_not_judged("fail", broken[s.name]))
                elif r.unavailable:
                    entry.update(_not_judged("unavailable", [r.unavailable]))
                elif key in r.errors:
                    entry.update(_not_judged("fail", [f"render failed: {r.errors[key]}"]))
                elif key in r.skipped:  # the build has no such GLSL (ES 100 skipped)
                    entry.update(_not_judged("unavailable", [r.skipped[key]], skipped=True))
                else:
                    verdict = judged[key]
                    band = verdict.band
                    outputs[case] = r.frames[key][0]
                    images.update(verdict.images)
                    entry.update(verdict.update)
                    if s.auto and ref is not None and _blank(ref.rgba, s.clear_color):
                        entry.update(
                            status="warn" if entry["status"] == "pass" else entry["status"],
                            reasons=[
                                *entry["reasons"],
                                "the automatic scene renders nothing but the clear colour: "
                                "it proves nothing",
                            ],
                        )
                    if baselines.get(s.name) == case:
                        entry.update(
                            status="warn",
                            reasons=[
                                "reference = none: this render is the baseline the other "
                                "backends are judged against; nothing judged it"
                            ],
                        )
                took = r.times.get(key)
                entry["time_s"] = round(took, 3) if took is not None else None
                executor.progress(
                    f"{s.name} {case}: {entry['status'].upper()}"
                    + (f" ({'; '.join(entry['reasons'])})" if entry["reasons"] else "")
                )
                scene_cases.append(entry)
                cases.append(entry)
        scene_cross = []
        if "vk" in outputs and band is not None:
            for a in ("gl330", "gl120", "es300", "es100", "vk450"):
                if a in outputs:
                    x = {
                        "scene": s.name,
                        "a": a,
                        "b": "vk",
                        **cross(outputs[a], outputs["vk"], band, tol),
                    }
                    if a == "gl330":
                        x["image"] = f"images/{s.name}/gl330-vs-vk-diff.png"
                        images[x["image"]] = _difference_png(outputs[a], outputs["vk"])
                    scene_cross.append(x)
                    crosses.append(x)
        sources = _sources(s, bound[s.name][2].config.source, bound[s.name][1])
        suspect = suspect_reference(scene_cases, scene_cross)
        doc_scenes.append(
            {
                "scene": s.name,
                "auto": s.auto,
                "file": None if s.auto else display_path(s.path),
                "sources": [
                    {"effect": e, "technique": t, "path": display_path(p), "line": n}
                    for e, t, p, n in sources
                ],
                "reference_time_s": (
                    round(made.times[s.name], 3) if s.name in made.times else None
                ),
                "reference_suspect": suspect,
            }
        )
        page_scenes.append(
            {
                "name": s.name,
                "description": s.description,
                "effect": s.effect,
                "technique": s.technique,
                "reference": s.reference
                + (f" (baseline: {baselines[s.name]})" if s.name in baselines else ""),
                "size": f"{s.width}×{s.height}",
                "width": s.width,
                "height": s.height,
                "reference_image": f"images/{s.name}/reference.png",
                # each draw's fixed-function state, as the engines draw it
                "states": state_rows(jobs.get(s.name, [])),
                # render states the engines do not render (fill mode, stencil...), per pass
                "not_rendered": sorted(
                    {n for rp in jobs.get(s.name, []) for d in rp.draws for n in d.not_rendered}
                ),
                "auto": s.auto,
                # the navigation groups automatic scenes by effect; scene files come first
                "group": s.objects[0].effect if s.auto else "",
                # what an automatic scene set, to reproduce a failure as a scene file
                "scene_text": s.text if s.auto else None,
                "cases": scene_cases,
                "cross": scene_cross,
                # links from the report folder to the .fx technique lines and the scene file
                "sources": [{"technique": t, **link(p, report_dir, n)} for _, t, p, n in sources],
                "file": None if s.auto else link(s.path, report_dir),
                "reference_time_s": made.times.get(s.name),
                "suspect": suspect,
                "cross_image": next((x["image"] for x in scene_cross if "image" in x), None),
            }
        )
    devices = _devices(runs, ref_info)
    summary = {
        k: sum(c["status"] == k for c in cases) for k in ("pass", "warn", "fail", "unavailable")
    }
    doc = {
        "schema": 1,
        "lantern": __version__,
        "generated": display_path(folder),
        "tolerance": tol.__dict__,
        "devices": devices,
        "tools": dict(gen.manifest.tools) if gen is not None else {},
        "summary": summary,
        "cases": cases,
        "cross": crosses,
        "scenes": doc_scenes,
        "coverage": _coverage_of(units, scenes),
    }
    page = page_from(doc, page_scenes, FULL_SCALE_LSB, tol.describe())
    write_report(report_dir, doc, page, images)
    elapsed = time.monotonic() - started
    executor.progress(
        f"{summary['pass']} pass, {summary['warn']} warn, {summary['fail']} fail, "
        f"{summary['unavailable']} unavailable in {elapsed:.1f} s; report: {display_path(report_dir)}/index.html"
    )
    if args.format != "text" or args.sarif is not None:
        emit(case_diagnostics(scenes, cases, config), args.format, args.sarif)
    if summary["fail"] or compile_errors:
        return 1
    missing = [b for b, r in runs.items() if r.unavailable and b not in args.allow_missing]
    if missing:
        return 2
    return 0
