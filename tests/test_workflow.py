"""``.github/workflows/shaders.yml``: its shape, and that every command it runs exists.

Each ``lantern`` command line in a ``run:`` step is parsed with the real
argument parser (``toolchain.cli.make_parser``), so a renamed subcommand or
option breaks this test, not the CI.  Scripts the steps run must be in the
repository; paths the later steps read (the report folder, the JUnit file, the
venv's ``lantern``) must be what the earlier steps write.
"""

from __future__ import annotations

import shlex
import tomllib
from pathlib import Path
from typing import Any

import pytest
import yaml

from toolchain.cli import make_parser

REPO = Path(__file__).resolve().parent.parent
WORKFLOW = REPO / ".github" / "workflows" / "shaders.yml"
SEPARATORS = {"&&", "||", ";", "|", "&", "(", ")"}


@pytest.fixture(scope="module")
def workflow() -> dict[str, Any]:
    doc = yaml.safe_load(WORKFLOW.read_text(encoding="utf-8"))
    assert isinstance(doc, dict)
    return doc


def _steps(workflow: dict[str, Any]) -> list[dict[str, Any]]:
    return [s for job in workflow["jobs"].values() for s in job["steps"]]


def _commands(run: str) -> list[list[str]]:
    """The simple commands of a ``run:`` script (split at newlines, &&, ||, ;, |)."""
    out: list[list[str]] = []
    for line in run.splitlines():
        lexer = shlex.shlex(line, posix=True, punctuation_chars=True)
        lexer.whitespace_split = True
        lexer.commenters = "#"
        current: list[str] = []
        for token in lexer:
            if token in SEPARATORS:
                if current:
                    out.append(current)
                current = []
            else:
                current.append(token)
        if current:
            out.append(current)
    return [c[1:] if c[0] == "sudo" else c for c in out]


def _lantern_argv(command: list[str]) -> list[str] | None:
    """The arguments after ``lantern`` / ``.venv/bin/lantern`` / ``python -m toolchain``."""
    head = command[0]
    if head == "lantern" or head.endswith("/lantern"):
        return command[1:]
    if Path(head).name.startswith("python") and command[1:3] == ["-m", "toolchain"]:
        return command[3:]
    return None


def _subcommands() -> set[str]:
    parser = make_parser()
    actions = [a for a in parser._actions if a.choices and a.dest == "command"]
    assert actions, "make_parser() has no subcommands"
    return set(actions[0].choices)


def test_triggers_and_jobs(workflow: dict[str, Any]) -> None:
    triggers = workflow.get("on", workflow.get(True))  # YAML 1.1 reads a bare `on` as true
    assert isinstance(triggers, dict)
    assert "push" in triggers and "pull_request" in triggers
    assert workflow["jobs"], "no jobs"
    for name, job in workflow["jobs"].items():
        runner = str(job.get("runs-on", ""))
        image = str(job.get("container", ""))
        assert "ubuntu" in runner or "debian" in runner, name
        assert not image or image.startswith("debian:"), name
        assert job["steps"], name
        uses = [s.get("uses", "") for s in job["steps"]]
        assert uses[0].startswith("actions/checkout@"), f"{name}: checkout comes first"
        for step in job["steps"]:
            assert ("run" in step) != ("uses" in step), step


def test_every_lantern_command_parses(workflow: dict[str, Any]) -> None:
    subcommands = _subcommands()
    seen = []
    for step in _steps(workflow):
        for command in _commands(step.get("run", "")):
            argv = _lantern_argv(command)
            if argv is None:
                continue
            seen.append(argv)
            assert argv and argv[0] in subcommands, (
                f"{command}: `lantern --help` lists {subcommands}"
            )
            try:
                make_parser().parse_args(argv)
            except SystemExit as exc:
                pytest.fail(f"`{' '.join(command)}` does not parse (exit {exc.code})")
    assert {a[0] for a in seen} >= {"check", "validate"}, seen


def test_set_up_runs_first_and_provides_the_venv_lantern(workflow: dict[str, Any]) -> None:
    for name, job in workflow["jobs"].items():
        runs = [s["run"] for s in job["steps"] if "run" in s]
        assert ".ci/setup" in runs[0], f"{name}: the set-up is the first run step"
    setup = (REPO / ".ci" / "setup").read_text(encoding="utf-8")
    assert "venv .venv" in setup and "pip install" in setup
    scripts = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"][
        "scripts"
    ]
    assert scripts.get("lantern") == "toolchain.cli:main"  # .venv/bin/lantern


def test_scripts_the_steps_run_exist(workflow: dict[str, Any]) -> None:
    referenced = set()
    for step in _steps(workflow):
        for command in _commands(step.get("run", "")):
            head = command[0]
            if head in ("bash", "sh") and len(command) > 1:
                referenced.add(command[1])
            elif head.startswith("./") or head.startswith(".ci/"):
                referenced.add(head)
    assert referenced, "the workflow runs no script"
    for script in referenced:
        path = REPO / script
        assert path.is_file(), f"{script} is not in the repository"
        assert path.read_text(encoding="utf-8").startswith("#!"), script


def test_report_paths_agree(workflow: dict[str, Any]) -> None:
    steps = _steps(workflow)
    validate = [
        argv
        for s in steps
        for c in _commands(s.get("run", ""))
        if (argv := _lantern_argv(c)) is not None and argv[:1] == ["validate"]
    ]
    assert len(validate) == 1
    args = make_parser().parse_args(validate[0])
    report = Path(args.report) if args.report is not None else Path("build/report")
    assert args.format == "github"

    upload = [s for s in steps if s.get("uses", "").startswith("actions/upload-artifact@")]
    assert len(upload) == 1
    assert upload[0]["uses"] == "actions/upload-artifact@v4"
    assert upload[0].get("if") == "always()"
    assert Path(upload[0]["with"]["path"]) == report

    junit = [
        s
        for s in steps
        if s.get("uses", "").startswith(("mikepenz/action-junit-report@", "dorny/test-reporter@"))
    ]
    assert len(junit) == 1
    assert junit[0].get("if") == "always()"
    options = junit[0]["with"]
    junit_path = Path(options.get("report_paths") or options["path"])
    assert junit_path == report / "junit.xml"
    # The report writer is what puts junit.xml there.
    writer = (REPO / "toolchain" / "report" / "writer.py").read_text(encoding="utf-8")
    assert '"junit.xml"' in writer

    check = [
        argv
        for s in steps
        for c in _commands(s.get("run", ""))
        if (argv := _lantern_argv(c)) is not None and argv[:1] == ["check"]
    ]
    assert check and make_parser().parse_args(check[0]).format == "github"


def test_junit_publisher_may_write_checks(workflow: dict[str, Any]) -> None:
    permissions = workflow.get("permissions", {})
    assert permissions.get("checks") == "write"
    assert permissions.get("contents") == "read"


def test_hook_subcommands_accept_the_formats() -> None:
    for hook in ("fx-check", "fx-render"):
        for fmt in ("text", "github", "json"):
            args = make_parser().parse_args(["hook", hook, "--format", fmt, "hlsl/lamp.fx"])
            assert args.format == fmt and args.files == ["hlsl/lamp.fx"]
    assert "hook" in _subcommands()
