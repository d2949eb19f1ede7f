"""`lantern validate` and `lantern scenes` as a user runs them: scene errors,
backends that cannot start or crash, the report in a real browser."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from tests.conftest import DefaultReport
from tests.validate_helpers import ROOT, run_lantern, statuses, validate

GOOD = (ROOT / "hlsl" / "scenes" / "lamp_face.toml").read_text()


def test_scenes_lists_the_default_suite_name_first() -> None:
    proc = run_lantern("scenes")
    assert proc.returncode == 0, proc.stderr
    names = [line.split("\t")[0] for line in proc.stdout.splitlines()]
    assert len(names) >= 5
    assert {"lamp-face", "lamp-corner", "lamp-grazing", "lamp-saturate", "lamp-wrap"} <= set(names)


def _scene(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


BAD_SCENES = [
    ("unknown effect", GOOD.replace('effect = "lamp.fx"', 'effect = "nope.fx"'),
     r"bad\.toml:\d+:1: error: effect: unknown effect 'nope\.fx' \(built effects: [^)]*\blamp\.fx\b"),
    ("unknown technique", GOOD.replace('technique = "Lamp"', 'technique = "Bloom"'),
     r"bad\.toml:\d+:1: error: technique: lamp\.fx has no technique 'Bloom' \(it has Lamp, LampSceneLight\)"),
    ("unknown uniform", GOOD.replace("lightPower = 2.0", "lightPowr = 2.0"),
     r"error: uniforms\.lightPowr: lamp\.fx has no parameter lightPowr"),
    ("wrong type", GOOD.replace("lightPower = 2.0", 'lightPower = "strong"'),
     r"error: uniforms\.lightPower: must be a number, a list of numbers, or a table of fields "
     r"\(a struct\), not a string"),
    ("wrong arity", GOOD.replace("worldLightPos = [0.13, -0.07, 0.0]", "worldLightPos = [0.13, -0.07]"),
     r"error: uniforms\.worldLightPos: float3 needs 3 number\(s\), got 2"),
    ("size zero", GOOD.replace("size = [320, 240]", "size = [0, 240]"),
     r"error: size: each side must be 1\.\.4096 pixels, not 0x240"),
    ("size huge", GOOD.replace("size = [320, 240]", "size = [100000, 240]"),
     r"error: size: each side must be 1\.\.4096 pixels, not 100000x240"),
    ("not toml", GOOD + "\n[broken\n", r"bad\.toml:\d+:\d+: error: not valid TOML"),
    ("unknown key", GOOD.replace("[camera]", "[camera]\nzoom = 2.0"),
     r"error: camera\.zoom: unknown key"),
    ("missing uniform value", GOOD.replace("lightBrightness = 1.1\n", ""),
     r"error: uniforms\.lightBrightness: has no value: set it in \[uniforms\]"),
    ("unknown texture key", GOOD.replace("seed = 7 }", "seed = 7, filter = 1 }"),
     r"bad\.toml:26:1: error: textures\.paperTexture\.filter: unknown key \(expected one of "
     r"file, generator, seed, size\)"),
    ("corrupt image", GOOD.replace('{ generator = "paper", size = 256, seed = 7 }',
                                   '{ file = "corrupt.png" }'),
     r"bad\.toml:26:1: error: textures\.paperTexture: cannot read image corrupt\.png"),
]  # fmt: skip


@pytest.mark.parametrize(("what", "text", "pattern"), BAD_SCENES, ids=[b[0] for b in BAD_SCENES])
def test_bad_scene_file_is_a_clear_error(
    tmp_path: Path, what: str, text: str, pattern: str
) -> None:
    path = _scene(tmp_path, text)
    (tmp_path / "corrupt.png").write_bytes(b"\x89PNG\r\n\x1a\n" + b"not really" * 20)
    proc = run_lantern("validate", "--scene-file", str(path), "--report", str(tmp_path / "r"))
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert re.search(pattern, proc.stderr), proc.stderr
    assert not (tmp_path / "r").exists()  # nothing half-written


def test_bad_scene_error_names_the_line(tmp_path: Path) -> None:
    path = _scene(tmp_path, GOOD.replace("lightPower = 2.0", 'lightPower = "strong"'))
    line = next(
        i for i, t in enumerate(path.read_text().splitlines(), 1) if t.startswith("lightPower")
    )
    proc = run_lantern("validate", "--scene-file", str(path), "--report", str(tmp_path / "r"))
    assert f"bad.toml:{line}:1: error: uniforms.lightPower" in proc.stderr


def test_unknown_scene_name_is_a_usage_error(tmp_path: Path) -> None:
    proc = run_lantern("validate", "no-such-scene", "--report", str(tmp_path / "r"))
    assert proc.returncode == 2
    assert "unknown scene(s) no-such-scene" in proc.stderr


def test_unknown_backend_is_a_usage_error(tmp_path: Path) -> None:
    proc = run_lantern("validate", "--backends", "gl,dx9", "--report", str(tmp_path / "r"))
    assert proc.returncode == 2
    assert "unknown backend 'dx9'" in proc.stderr


def test_missing_osmesa_is_unavailable_never_a_pass(tmp_path: Path) -> None:
    env = {"LANTERN_OSMESA_LIBRARY": str(tmp_path / "libOSMesa-missing.so")}
    proc, doc = validate(tmp_path / "r", "lamp-face", "--gl-context", "osmesa", env=env)
    assert proc.returncode == 2, proc.stderr
    got = statuses(doc)
    assert got[("lamp-face", "gl330")] == got[("lamp-face", "gl120")] == "unavailable"
    assert got[("lamp-face", "vk")] == "pass"  # the other backend still ran
    case = next(c for c in doc["cases"] if c["backend"] == "gl330")
    assert "OSMesa" in case["reasons"][0]
    proc, doc = validate(
        tmp_path / "r2", "lamp-face", "--gl-context", "osmesa", "--allow-missing", "gl", env=env
    )
    assert proc.returncode == 0, proc.stderr
    suite = ET.parse(tmp_path / "r2" / "junit.xml").getroot().find("testsuite")
    assert suite is not None and suite.get("errors") == "2"


CRASHING_ICD = """
#include <signal.h>
/* A Vulkan driver that crashes the process as soon as the loader talks to it. */
int vk_icdNegotiateLoaderICDInterfaceVersion(unsigned *version) { raise(SIGSEGV); return 0; }
void *vk_icdGetInstanceProcAddr(void *instance, const char *name) { raise(SIGSEGV); return 0; }
"""


@pytest.mark.skipif(
    shutil.which("cc") is None, reason="needs a C compiler to build the crashing driver"
)
def test_crashing_vulkan_driver_is_isolated(tmp_path: Path) -> None:
    src = tmp_path / "crash.c"
    src.write_text(CRASHING_ICD)
    lib = tmp_path / "libcrash_icd.so"
    subprocess.run(["cc", "-shared", "-fPIC", "-o", str(lib), str(src)], check=True)
    icd = tmp_path / "crash_icd.json"
    icd.write_text(
        json.dumps(
            {
                "file_format_version": "1.0.0",
                "ICD": {"library_path": str(lib), "api_version": "1.3.0"},
            }
        )
    )
    env = {"VK_DRIVER_FILES": str(icd), "VK_ICD_FILENAMES": str(icd)}
    proc, doc = validate(tmp_path / "r", "lamp-face", env=env)
    got = statuses(doc)
    assert got[("lamp-face", "vk")] == "unavailable", proc.stderr
    assert got[("lamp-face", "gl330")] == got[("lamp-face", "gl120")] == "pass"
    reason = next(c for c in doc["cases"] if c["backend"] == "vk")["reasons"][0]
    assert "crashed (SIGSEGV)" in reason
    assert proc.returncode == 2


def test_report_files_and_schema(default_report: DefaultReport) -> None:
    doc, r = default_report.doc, default_report.folder
    assert default_report.returncode == 0, default_report.stderr
    assert doc["schema"] == 1
    for c in doc["cases"]:
        assert {"scene", "backend", "status", "max_abs_error"} <= set(c)
        assert c["status"] in ("pass", "warn", "fail", "unavailable")
        for rel in c["images"].values():
            assert (r / rel).is_file()
    assert {d for d in doc["devices"]} == {"gl", "gles", "vk", "ref"}
    for b in ("gl", "gles", "vk"):
        details = doc["devices"][b]["details"]
        assert details.get("mesa") or "Mesa" in details.get("driver", "")
    suite = ET.parse(r / "junit.xml").getroot().find("testsuite")
    assert suite is not None
    scenes = {c["scene"] for c in doc["cases"]}
    assert "lamp-wrap" in scenes
    # gl330 gl120 es300 es100 vk vk450 for each scene
    assert len(suite.findall("testcase")) == len(scenes) * 6
    html = (r / "index.html").read_text()
    assert "lamp-wrap" in html and "<script>" in html
    assert "&lt;" not in doc["generated"]


def test_report_is_autoescaped(tmp_path: Path) -> None:
    scene = GOOD.replace('description = "', 'description = "<b>bold</b> & ')
    path = tmp_path / "esc.toml"
    path.write_text(scene)
    proc, _ = validate(tmp_path / "r", "--scene-file", str(path))
    assert proc.returncode == 0, proc.stderr
    html = (tmp_path / "r" / "index.html").read_text()
    assert "&lt;b&gt;bold&lt;/b&gt; &amp;" in html and "<b>bold</b>" not in html


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None, reason="Debian package chromium is not installed")
@pytest.mark.slow
def test_report_renders_in_headless_chromium(tmp_path: Path, default_report: DefaultReport) -> None:
    report, doc = default_report.folder, default_report.doc
    assert default_report.returncode == 0, default_report.stderr
    flags = [
        "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
    ]  # fmt: skip
    url = (report / "index.html").as_uri()
    assert CHROMIUM is not None
    dom = subprocess.run(
        [CHROMIUM, *flags, f"--user-data-dir={tmp_path / 'profile1'}", "--dump-dom", url],
        capture_output=True, text=True, timeout=120, check=True,
    ).stdout  # fmt: skip
    body = re.search(r"<body([^>]*)>", dom)
    assert body, dom[:500]
    images = int(re.search(r'data-images="(\d+)"', body.group(1)).group(1))  # type: ignore[union-attr]
    broken = int(re.search(r'data-images-broken="(\d+)"', body.group(1)).group(1))  # type: ignore[union-attr]
    expected = sum(
        1 + 3 * len([c for c in doc["cases"] if c["scene"] == s])
        for s in {c["scene"] for c in doc["cases"]}
    ) + sum("image" in x for x in doc["cross"])  # the gl330-vs-vk difference
    assert images == expected and broken == 0
    shot = ROOT / "build" / "report-screenshot.png"
    shot.parent.mkdir(exist_ok=True)
    subprocess.run(
        [CHROMIUM, *flags, f"--user-data-dir={tmp_path / 'profile2'}", "--window-size=1400,2400",
         f"--screenshot={shot}", url],
        capture_output=True, timeout=120, check=True,
    )  # fmt: skip
    assert shot.stat().st_size > 50_000


def test_validate_help_lists_options() -> None:
    proc = run_lantern("validate", "--help")
    for opt in (
        "--scene-file",
        "--generated",
        "--backends",
        "--gl-context",
        "--report",
        "--allow-missing",
    ):
        assert opt in proc.stdout


def test_github_annotations_and_sarif_for_failing_cases(tmp_path: Path) -> None:
    env = {"LANTERN_OSMESA_LIBRARY": str(tmp_path / "libOSMesa-missing.so")}
    sarif = tmp_path / "validate.sarif"
    proc, _ = validate(
        tmp_path / "r",
        "lamp-face",
        "--gl-context",
        "osmesa",
        "--format",
        "github",
        "--sarif",
        str(sarif),
        env=env,
    )
    assert proc.returncode == 2
    technique_line = next(
        i
        for i, t in enumerate((ROOT / "hlsl" / "lamp.fx").read_text().splitlines(), 1)
        if t.startswith("technique Lamp")
    )
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("::error ")]
    assert len(lines) == 2 and all(
        f"file=hlsl/lamp.fx,line={technique_line}," in ln for ln in lines
    ), lines
    assert all("scene lamp-face could not run on gl" in ln for ln in lines)
    doc = json.loads(sarif.read_text())
    assert doc["version"] == "2.1.0"
    assert {r["ruleId"] for r in doc["runs"][0]["results"]} == {"FX7002"}


def test_scene_order_key_sorts_the_listing(tmp_path: Path) -> None:
    """Scenes list by (order, file name): festival says order = 0 and comes first,
    though its file name sorts after others."""
    proc = run_lantern("scenes")
    names = [line.split("\t")[0] for line in proc.stdout.splitlines()]
    assert names[0] == "festival"
    assert names[1:] == sorted(names[1:], key=lambda n: n)  # the rest: order 100, by file


def test_missing_files_named_on_the_command_line_exit_2(tmp_path: Path) -> None:
    """One rule: a file named on the command line that does not exist is a usage
    problem (exit 2), for a scene file as for an effect."""
    proc = run_lantern("validate", "--scene-file", str(tmp_path / "none.toml"))
    assert proc.returncode == 2 and "none.toml: no such scene file [FX9011]" in proc.stderr
    proc = run_lantern("compile", str(tmp_path / "none.fx"), "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and "none.fx: no such file [FX9011]" in proc.stderr


def test_ctrl_c_prints_no_traceback(tmp_path: Path) -> None:
    """Ctrl-C goes to the whole process group: the forked children stay quiet and the
    run ends with exit 130 and one line."""
    import os
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen(
        [sys.executable, "-m", "toolchain", "validate", "--report", str(tmp_path / "r")],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    children = Path(f"/proc/{proc.pid}/task/{proc.pid}/children")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if children.exists() and children.read_text().split():
            break  # a forked backend child is rendering: interrupt now
        time.sleep(0.02)
    assert proc.poll() is None, "validate ended before a child was forked"
    time.sleep(0.3)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert "Traceback" not in err, err
    assert proc.returncode == 130, err
    assert err.rstrip().endswith("lantern: interrupted")


def test_validate_refuses_stale_outputs(tmp_path: Path) -> None:
    """An effect edited after the last build: validate names it and renders nothing,
    unless --generated says to render the files as they are."""
    import shutil

    project = tmp_path / "game"
    shutil.copytree(ROOT / "hlsl", project / "hlsl")
    shutil.copytree(ROOT / "generated", project / "generated")
    (project / "pyproject.toml").write_text('[tool.lantern]\nsource = "hlsl"\n')
    lamp = project / "hlsl" / "lamp.fx"
    lamp.write_text(lamp.read_text() + "\n// edited after the build\n")
    proc = run_lantern("validate", "lamp-face", "--backends", "gl", cwd=project)
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr == (
        "hlsl/lamp.fx:1:1: error: changed since the last build: run `lantern build` before "
        "validating (or pass --generated DIR) [FX0001]\n"
    )
    assert not (project / "build").exists()
    proc = run_lantern(
        "validate", "lamp-face", "--backends", "gl", "--generated", "generated", cwd=project
    )
    assert proc.returncode == 0, proc.stderr


def test_doctor_lists_what_is_found_and_what_is_missing(tmp_path: Path) -> None:
    proc = run_lantern("doctor")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    lines = proc.stdout.splitlines()
    assert any(ln.startswith("ok       glslangValidator: ") for ln in lines), lines
    assert any(ln.startswith("ok       Vulkan (lavapipe): ") for ln in lines), lines
    missing = run_lantern("doctor", env={"LANTERN_SPIRV_CROSS": str(tmp_path / "none")})
    assert missing.returncode == 1
    assert "missing  spirv-cross: install spirv-cross" in missing.stdout.splitlines()
    assert "1 required part(s) missing" in missing.stderr
    no_gl = run_lantern("doctor", env={"LANTERN_OSMESA_LIBRARY": str(tmp_path / "no.so"),
                                       "EGL_PLATFORM": "none-such"})  # fmt: skip
    assert "Traceback" not in no_gl.stdout + no_gl.stderr


def test_a_dialect_the_project_does_not_build_is_a_warning_not_an_error(tmp_path: Path) -> None:
    """A project that leaves ES 100 out of its targets: the es100 case cannot run,
    which is no failure (exit 0), so GitHub sees a ::warning, never an ::error."""
    (tmp_path / "hlsl").mkdir()
    (tmp_path / "hlsl" / "tint.fx").write_text(
        "float4 tint;\n"
        "float4 PS() : COLOR0 { return tint; }\n"
        "technique T { pass P { PixelShader = compile ps_2_0 PS(); } }\n"
    )
    (tmp_path / "pyproject.toml").write_text(
        '[tool.lantern]\ntargets = ["spirv", "330", "120", "300es", "450"]\n'
    )
    assert run_lantern("build", cwd=tmp_path).returncode == 0
    proc = run_lantern("validate", "--backends", "gles", "--format", "github", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "::error" not in proc.stderr
    warnings = [ln for ln in proc.stderr.splitlines() if ln.startswith("::warning ")]
    assert warnings and all("could not run on es100" in ln for ln in warnings), proc.stderr
    assert "not among the project's targets" in warnings[0]


def test_a_scene_name_used_twice_names_both_files(tmp_path: Path) -> None:
    scenes = tmp_path / "hlsl" / "scenes"
    scenes.mkdir(parents=True)
    (tmp_path / "pyproject.toml").write_text("[tool.lantern]\n")
    body = 'name = "twin"\neffect = "a.fx"\ntechnique = "T"\n'
    (scenes / "a.toml").write_text(body)
    (scenes / "b.toml").write_text(body)
    proc = run_lantern("scenes", cwd=tmp_path)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert proc.stderr.splitlines() == [
        "hlsl/scenes/a.toml:1:1: error: scene name twin is used twice [FX6003]",
        "hlsl/scenes/b.toml:1:1: note: scene twin is also defined here",
        "hlsl/scenes/b.toml:1:1: error: scene name twin is used twice [FX6003]",
        "hlsl/scenes/a.toml:1:1: note: scene twin is also defined here",
    ]


def test_binding_errors_use_the_loaders_coordinates(tmp_path: Path) -> None:
    """A value found bad only when bound to the effect is reported at its line from
    the loader's index: the scene file is not read again (here it is gone)."""
    from toolchain.diagnostics import LanternError
    from toolchain.scenes.loader import load_scene
    from toolchain.validate.draw import build_job, load_generated

    text = (ROOT / "hlsl" / "scenes" / "lamp_face.toml").read_text()
    lines = text.splitlines()
    at = next(i for i, ln in enumerate(lines, 1) if ln.startswith("lightPower"))
    lines[at - 1] = "lightPower = [1.0, 2.0]"
    path = tmp_path / "bad.toml"
    path.write_text("\n".join(lines) + "\n")
    scene = load_scene(path)
    path.unlink()
    with pytest.raises(LanternError) as info:
        build_job(scene, load_generated(ROOT / "generated"))
    (d,) = info.value.diagnostics
    assert (d.coord.line, d.code) == (at, "FX6004"), str(d)
    assert "uniforms.lightPower: float needs 1 number(s), got 2" in d.message


def test_an_effect_that_does_not_compile_gives_its_error_and_a_report(tmp_path: Path) -> None:
    """``validate --effect`` on an effect whose include is missing: the compile error
    at its line, exit 1, and a report with no scenes (its summary table was a
    template traceback)."""
    effect = tmp_path / "e.fx"
    effect.write_text(
        '#include "nope.fxh"\nfloat4 PS() : COLOR0 { return 1; }\n'
        "technique T { pass P { PixelShader = compile ps_2_0 PS(); } }\n"
    )
    proc = run_lantern(
        "validate", "--effect", str(effect), "--backends", "vk", "--report", "r", cwd=tmp_path
    )
    assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert 'e.fx:1:10: error: cannot find include file "nope.fxh" [FX1101]' in proc.stderr
    assert (tmp_path / "r" / "index.html").is_file()


def test_an_interrupt_inside_a_weakref_callback_is_raised_just_after_it() -> None:
    """Python only prints an exception raised in a weakref callback (garbage
    collection) and goes on: the CLI's handler raises such an interrupt a moment
    later, outside the callback, so Ctrl-C still ends the run without a traceback."""
    import signal
    import sys
    import time

    from toolchain import cli

    namespace: dict[str, object] = {}
    # a function whose frame says weakref.py, as a finaliser's does
    exec(
        compile(
            "def remove(handler, sys):\n    handler(2, sys._getframe())\n", "weakref.py", "exec"
        ),
        namespace,
    )
    remove = namespace["remove"]
    assert callable(remove)
    with cli._interrupts():
        assert signal.getsignal(signal.SIGINT) is cli._on_interrupt
        remove(cli._on_interrupt, sys)  # deferred: no exception inside the callback
        with pytest.raises(KeyboardInterrupt):
            time.sleep(2)  # the interrupt arrives 10 ms later
        with pytest.raises(KeyboardInterrupt):
            cli._on_interrupt(signal.SIGINT, sys._getframe())  # elsewhere: at once
    assert signal.getsignal(signal.SIGINT) is not cli._on_interrupt  # restored
