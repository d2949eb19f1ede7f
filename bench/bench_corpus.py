"""Compile a folder of real effects with ``lantern compile`` and link every output in Mesa.

One run, from the repository root::

    .venv/bin/python bench/bench_corpus.py DIR [--jobs N] [--define NAME=VALUE ...] [--json FILE]

DIR is a folder of effects *outside* this repository (third-party effects are
measured, never committed).  Every file under DIR whose suffix is ``.fx``
(any case) is a candidate; one that declares no ``technique`` is an include
and is skipped (named in the output).  Each effect is compiled by the real
CLI (``python -m toolchain compile FILE --out TMP``) as a user would; that
already validates each dialect with glslang and links the two stages of every
pass.  The bench then links every pass's GLSL 330 pair in a Mesa core context
and every GLSL 120 pair in a compatibility context (``GLEngine.link``).

Per file it prints ``ok``, ``FAIL <class>`` or ``LINK <class>``, where the
class is the first diagnostic's code and its message with names and numbers
masked, so failures group by cause.  Then ``compiled N/M``, ``linked N/M``,
the percentage and the classes by count.  Files listed in ``REJECTED_BY_FXC``
(with the reason) are not counted.  Exit status 0 unless the bench itself
broke; the target (>= 95 % compiled and linked) prints PASS or MISS.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
TARGET = 0.95

# Effects fxc itself rejects as they are (by file name), with the reason: not counted.
REJECTED_BY_FXC: dict[str, str] = {}
# Macros an effect's own build passes to fxc (by file name): MonoGame's DefinesTest.fx
# is compiled by its test with MACRO_DEFINE_TEST=3 and is junk without it.
BUILD_DEFINES: dict[str, list[str]] = {"DefinesTest.fx": ["MACRO_DEFINE_TEST=3"]}


def _klass(message: str) -> str:
    text = re.sub(r"'[^']*'|\"[^\"]*\"", "'…'", message)
    text = re.sub(r"\b[A-Z]\w*\d\w*\b|\b\d+(\.\d+)?\b", "N", text)
    return text[:110]


def _is_effect(path: Path) -> bool:
    data = path.read_bytes().decode("utf-8", errors="replace")
    return re.search(r"(?im)^\s*technique(1[01])?\b|\btechnique\s*[\w{]", data) is not None


def _compile(path: Path, out: Path, defines: list[str]) -> tuple[int, list[dict[str, Any]], str]:
    cmd = [sys.executable, "-m", "toolchain", "compile", str(path), "--out", str(out)]
    cmd += ["--format", "json"]
    for d in defines:
        cmd += ["--define", d]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=600)
    try:
        diags = json.loads(proc.stdout) if proc.stdout.strip() else []
    except ValueError:
        diags = []
    return proc.returncode, diags, proc.stderr


def _link_all(gl: Any, out: Path) -> str | None:
    manifest = json.loads((out / "manifest.json").read_text())
    for effect in manifest["effects"].values():
        for t in effect["techniques"]:
            for p in t["passes"]:
                files = {s: v["files"] for s, v in p["stages"].items()}
                for dialect in ("330", "120"):
                    if dialect not in files["vert"] or dialect not in files["frag"]:
                        continue
                    vs = (out / files["vert"][dialect]["path"]).read_text()
                    fs = (out / files["frag"][dialect]["path"]).read_text()
                    try:
                        gl.link(dialect, vs, fs)
                    except RuntimeError as exc:
                        first = next(
                            (ln for ln in str(exc).splitlines()[1:] if ln.strip()), str(exc)
                        )
                        return f"{t['name']}/{p['name']} GLSL {dialect}: {first.strip()}"
    return None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--define", action="append", default=[], metavar="NAME[=VALUE]")
    ap.add_argument("--json", type=Path, help="also write the per-file results here")
    ap.add_argument("--verbose", action="store_true", help="print every failing diagnostic")
    args = ap.parse_args()
    root: Path = args.dir.resolve()
    if ROOT in (root, *root.parents):
        print("bench_corpus: DIR must be outside the repository", file=sys.stderr)
        return 2
    files = sorted(p for p in root.rglob("*") if p.is_file() and p.suffix.lower() == ".fx")
    from toolchain.engines.gl import GLEngine

    gl = GLEngine()
    gl.open()
    results: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory(prefix="lantern-corpus-") as tmp:
        for i, path in enumerate(files):
            rel = path.relative_to(root).as_posix()
            if not _is_effect(path):
                print(f"{'skip':5} {rel} (no technique: an include)")
                continue
            if path.name in REJECTED_BY_FXC:
                print(f"{'skip':5} {rel} (fxc rejects it: {REJECTED_BY_FXC[path.name]})")
                continue
            out = Path(tmp) / str(i)
            rc, diags, stderr = _compile(path, out, args.define + BUILD_DEFINES.get(path.name, []))
            row: dict[str, Any] = {"file": rel, "compiled": rc == 0, "linked": False}
            errors = [d for d in diags if d.get("severity") == "error"]
            if rc != 0:
                if errors:
                    first = errors[0]
                    row["class"] = f"{first['code']} {_klass(first['message'])}"
                    row["message"] = f"{first['file']}:{first['line']}: {first['message']}"
                else:
                    tail = stderr.strip().splitlines()[-1:] or ["no output"]
                    row["class"] = f"exit {rc}: {_klass(tail[0])}"
                    row["message"] = stderr.strip()[-400:]
                print(f"FAIL  {rel}: {row['class']}")
                if args.verbose:
                    for d in errors:
                        print(f"        {d['file']}:{d['line']}: {d['message'][:300]}")
            else:
                problem = _link_all(gl, out)
                if problem is None:
                    row["linked"] = True
                    print(f"ok    {rel}")
                else:
                    row["class"] = f"Mesa link: {_klass(problem)}"
                    row["message"] = problem
                    print(f"LINK  {rel}: {problem}")
            results.append(row)
    gl.close()
    total = len(results)
    compiled = sum(r["compiled"] for r in results)
    linked = sum(r["linked"] for r in results)
    print()
    print(f"compiled {compiled}/{total}")
    print(f"linked {linked}/{total}")
    ratio = linked / total if total else 0.0
    verdict = "PASS" if ratio >= TARGET else "MISS"
    print(f"compiled/linked {linked}/{total} = {100 * ratio:.1f} % (target >= 95 %): {verdict}")
    classes = collections.Counter(r["class"] for r in results if not r["linked"])
    for klass, n in classes.most_common():
        print(f"  {n:3}  {klass}")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("PYTHONUNBUFFERED", "1")
    raise SystemExit(main())
