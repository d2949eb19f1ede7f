"""Bad input through the real command line: exact diagnostics, exit 1, nothing written.

Every ``tests/bad/<case>.fx`` has its expected stderr in ``<case>.expected``
(``path:line:col: error: message [FXnnnn]`` lines).  The case is copied, with
all ``tests/bad/*.fxh`` it may include, into the ``shaders/`` folder of a
project whose good effect is already built; ``lantern build`` must exit 1,
print exactly those lines, no traceback, and leave ``out/`` byte-identical.
``LANTERN_UPDATE_GOLDEN=1`` rewrites the ``.expected`` files from the actual
output (review the git diff).

Generated inputs (too big or too odd to keep as files) follow: a 10 MB file,
3000-deep parentheses, a crashing / hanging / missing glslangValidator.
"""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

RunLantern = Callable[..., "subprocess.CompletedProcess[str]"]

BAD = Path(__file__).resolve().parent / "bad"
CASES = sorted(p.stem for p in BAD.glob("*.fx"))
UPDATE = os.environ.get("LANTERN_UPDATE_GOLDEN") == "1"


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (hidden ones too), by relative path."""
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def add_case(project: Path, case: str) -> None:
    shaders = project / "shaders"
    for include in BAD.glob("*.fxh"):
        shutil.copyfile(include, shaders / include.name)
    shutil.copyfile(BAD / f"{case}.fx", shaders / f"{case}.fx")


def assert_failed_cleanly(
    project: Path, before: dict[str, bytes], result: subprocess.CompletedProcess[str]
) -> list[str]:
    assert "Traceback" not in result.stderr + result.stdout, result.stderr
    assert result.returncode == 1, f"exit {result.returncode}\n{result.stderr}"
    assert snapshot(project / "out") == before, "a failed build changed out/"
    lines: list[str] = result.stderr.splitlines()
    return lines


def test_every_case_has_expected_text() -> None:
    assert len(CASES) >= 20
    missing = [c for c in CASES if not (BAD / f"{c}.expected").is_file()]
    orphans = sorted(p.stem for p in BAD.glob("*.expected") if p.stem not in CASES)
    assert not missing and not orphans, f"missing {missing}, orphaned {orphans}"


@pytest.mark.parametrize("case", CASES)
def test_bad_input(case: str, lantern_project: Path, lantern_cli: RunLantern) -> None:
    add_case(lantern_project, case)
    before = snapshot(lantern_project / "out")
    result = lantern_cli(["build"], lantern_project)
    lines = assert_failed_cleanly(lantern_project, before, result)
    expected_file = BAD / f"{case}.expected"
    if UPDATE:
        expected_file.write_text("".join(line + "\n" for line in lines))
    expected = expected_file.read_text().splitlines()
    assert lines == expected
    for line in lines:  # the format every line must have
        assert line.startswith("shaders/"), line
        if ": note: " in line:  # a related location of the diagnostic above it
            continue
        assert (": error: " in line or ": warning: " in line) and line.endswith("]"), line
    assert any(": error: " in line for line in lines)


def test_check_reports_the_same_errors(lantern_project: Path, lantern_cli: RunLantern) -> None:
    add_case(lantern_project, "pixel_reads_unwritten")
    before = snapshot(lantern_project / "out")
    result = lantern_cli(["check"], lantern_project)
    lines = assert_failed_cleanly(lantern_project, before, result)
    assert lines == (BAD / "pixel_reads_unwritten.expected").read_text().splitlines()


# -- generated inputs ---------------------------------------------------------


def _bounded_build(project: Path, lantern_cli: RunLantern, **env: str) -> list[str]:
    """A build of pathological input: it must fail cleanly, and finish (the timeout
    fails the test on a hang; how fast it is belongs to bench/, not to a test)."""
    before = snapshot(project / "out")
    result = lantern_cli(["build"], project, env=env, timeout=60)
    return assert_failed_cleanly(project, before, result)


def test_ten_megabyte_file(lantern_project: Path, lantern_cli: RunLantern) -> None:
    line = "float4 tint; // " + "x" * 63 + "\n"  # 80 bytes
    (lantern_project / "shaders" / "huge.fx").write_text(line * (10 * 2**20 // len(line) + 1))
    lines = _bounded_build(lantern_project, lantern_cli)
    assert lines == ["shaders/huge.fx:1:1: error: file is 10.0 MiB; the limit is 8 MiB [FX1005]"]


DEPTH = 3000


def test_deep_parentheses_in_an_initialiser(lantern_project: Path, lantern_cli: RunLantern) -> None:
    text = "float x = " + "(" * DEPTH + "1" + ")" * DEPTH + ";\n"
    (lantern_project / "shaders" / "deep.fx").write_text(text)
    lines = _bounded_build(lantern_project, lantern_cli)
    assert lines == [
        "shaders/deep.fx:1:268: error: expression nested deeper than 256 levels [FX2010]"
    ]


def test_deep_parentheses_in_a_function_body(
    lantern_project: Path, lantern_cli: RunLantern
) -> None:
    text = "float4 PS() : COLOR\n{\n    return " + "(" * DEPTH + "1" + ")" * DEPTH + ";\n}\n"
    (lantern_project / "shaders" / "deep.fx").write_text(text)
    lines = _bounded_build(lantern_project, lantern_cli)
    assert lines == ["shaders/deep.fx:3:267: error: nesting deeper than 256 levels [FX2010]"]


def test_deep_parentheses_in_a_macro_argument(
    lantern_project: Path, lantern_cli: RunLantern
) -> None:
    text = "#define ID(x) x\nfloat x = ID(" + "(" * DEPTH + "1" + ")" * DEPTH + ");\n"
    (lantern_project / "shaders" / "deep.fx").write_text(text)
    lines = _bounded_build(lantern_project, lantern_cli)
    assert len(lines) == 1 and "nested deeper than 256 levels [FX2010]" in lines[0]


def _fake_tool(folder: Path, body: str) -> Path:
    path = folder / "glslangValidator"
    path.write_text(f"#!/bin/sh\n{body}\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return path


def test_glslang_crash(lantern_project: Path, lantern_cli: RunLantern, tmp_path: Path) -> None:
    # The good effect's tool versions changed ("unknown"), so it compiles again.
    tool = _fake_tool(tmp_path, "kill -SEGV $$")
    lines = _bounded_build(lantern_project, lantern_cli, LANTERN_GLSLANGVALIDATOR=str(tool))
    assert lines == [
        "shaders/good.fx:26:24: error: glslangValidator crashed (SIGSEGV) while working on "
        "effect good, technique OutParams, pass P0, vertex stage [FX9003]"
    ]


def test_glslang_hang(lantern_project: Path, lantern_cli: RunLantern, tmp_path: Path) -> None:
    tool = _fake_tool(tmp_path, "exec sleep 60")
    lines = _bounded_build(
        lantern_project,
        lantern_cli,
        LANTERN_GLSLANGVALIDATOR=str(tool),
        LANTERN_TOOL_TIMEOUT="1",
    )
    assert lines == [
        "shaders/good.fx:26:24: error: glslangValidator did not finish within 1 s and was "
        "stopped while working on effect good, technique OutParams, pass P0, vertex stage "
        "[FX9003]"
    ]


def test_glslang_missing_override(lantern_project: Path, lantern_cli: RunLantern) -> None:
    before = snapshot(lantern_project / "out")
    result = lantern_cli(
        ["build"], lantern_project, env={"LANTERN_GLSLANGVALIDATOR": "/nonexistent"}
    )
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    assert "LANTERN_GLSLANGVALIDATOR=/nonexistent" in result.stderr
    assert "glslang-tools" in result.stderr
    assert result.stderr.endswith("[FX9001]\n")
    assert snapshot(lantern_project / "out") == before


def test_glslang_not_on_path(
    lantern_project: Path, lantern_cli: RunLantern, tmp_path: Path
) -> None:
    bare = tmp_path / "bin"  # a PATH with the other tools but no glslangValidator
    bare.mkdir()
    for tool in ("spirv-val", "spirv-cross"):
        found = shutil.which(tool)
        assert found is not None
        (bare / tool).symlink_to(found)
    before = snapshot(lantern_project / "out")
    result = lantern_cli(["build"], lantern_project, env={"PATH": str(bare)})
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    assert result.stderr == (
        "lantern: error: glslangValidator not found on PATH; install the Debian package "
        "glslang-tools (apt-get install glslang-tools) or run the README's set-up command "
        "[FX9001]\n"
    )
    assert snapshot(lantern_project / "out") == before


def test_bad_tool_timeout_setting(lantern_project: Path, lantern_cli: RunLantern) -> None:
    """Reported even by a build that has nothing to compile."""
    result = lantern_cli(["build"], lantern_project, env={"LANTERN_TOOL_TIMEOUT": "soon"})
    assert result.returncode == 2
    assert "LANTERN_TOOL_TIMEOUT=soon: expected a positive number of seconds" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.skipif(sys.platform != "linux", reason="POSIX shell scripts")
def test_wrapper_reporting_a_crash(
    lantern_project: Path, lantern_cli: RunLantern, tmp_path: Path
) -> None:
    """A wrapper script whose child dies of SIGSEGV exits 139: still a crash."""
    tool = _fake_tool(tmp_path, "exit 139")
    lines = _bounded_build(lantern_project, lantern_cli, LANTERN_GLSLANGVALIDATOR=str(tool))
    assert lines and all("glslangValidator crashed (SIGSEGV)" in line for line in lines), lines
