"""The pre-commit hooks (``.pre-commit-hooks.yaml``, ``toolchain/hooks.py``).

Two layers:

* direct runs of ``lantern hook fx-check|fx-render FILES...`` in a throwaway
  project (the speed path, includes, configured folders, formats);
* the real pre-commit framework: a throwaway git repository uses a committed
  snapshot of this checkout as its hook repository, through ``pre-commit
  try-repo``, ``pre-commit run`` and a real ``git commit``.

Everything runs on one snapshot of this checkout's ``toolchain/`` (and of
``hlsl/lamp.fx``), taken when the session starts: the toolchain's own code is
part of every effect's input hash, so code edited while the tests run would
otherwise make every output stale half-way through a test.

pre-commit pip-installs the hook repository (with numpy, moderngl, ... from
PyPI) once per snapshot; the snapshot's commit is deterministic and the
pre-commit store lives in ``$LANTERN_TEST_CACHE`` (default
``~/.cache/lantern/hook-tests``), so later sessions reuse the install while
``toolchain/`` and ``pyproject.toml`` are unchanged.  ``try-repo`` always
installs into a fresh temporary store (pre-commit's design), so only one test
uses it.

No git command runs in this checkout: the snapshot is a copy.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parent.parent
PRE_COMMIT = Path(sys.executable).parent / "pre-commit"
TOOLS = ("glslangValidator", "spirv-val", "spirv-cross")
HEAVY = {"numpy", "moderngl", "vulkan", "glcontext", "PIL", "flip_evaluator"}
# What pip needs to install the hook repository; tests/, hlsl/ and generated/
# are left out so that their edits do not force a new install.
SNAPSHOT_FILES = (
    "pyproject.toml",
    ".pre-commit-hooks.yaml",
    "README.md",
    "LICENSE",
    "setup.cfg",
    "setup.py",
    "MANIFEST.in",
)
FIXED_DATE = "2000-01-01T00:00:00+0000"
LOG_VAR = "LANTERN_TEST_TOOL_LOG"

DIMMER = ("(.5 * lampColor)", "(.25 * lampColor)")  # a change that alters lamp.fx's pixels
TYPO = ("float4 paper = tex2D(", "float4 paper = tex2Dx(")  # an error in lamp.fx

TINT_FXH = """\
// The tint shared by the effects that include it.
#ifndef TINT_FXH
#define TINT_FXH

float4 tintColor = float4(1.0, 0.5, 0.25, 1.0);

float4 Tint(float4 color)
{
    return color * tintColor;
}

#endif
"""

TINTED_FX = """\
// A flat, tinted effect: everything it draws is Tint(white).
#include "inc/tint.fxh"

float4x4 worldViewProjection : WORLDVIEWPROJECTION;

float4 TintedVS(float4 position : POSITION0) : POSITION0
{
    return mul(position, worldViewProjection);
}

float4 TintedPS() : COLOR0
{
    return Tint(float4(1.0, 1.0, 1.0, 1.0));
}

technique Tinted
{
    pass P0
    {
        VertexShader = compile vs_2_0 TintedVS();
        PixelShader = compile ps_2_0 TintedPS();
    }
}
"""

UNUSED_FXH = "// Included by no effect.\nfloat4 Unused(float4 c) { return c; }\n"

pytestmark = pytest.mark.skipif(
    shutil.which("git") is None or any(shutil.which(t) is None for t in TOOLS),
    reason="needs git and the shader tools (glslang-tools, spirv-tools, spirv-cross)",
)


# -- helpers ---------------------------------------------------------------------------------


def _cache_root() -> Path:
    given = os.environ.get("LANTERN_TEST_CACHE")
    if given:
        return Path(given)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "lantern" / "hook-tests"


@contextmanager
def _locked(path: Path) -> Iterator[None]:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _run(
    cmd: list[str], cwd: Path, env: dict[str, str], timeout: float = 300
) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False
    )


def _git(cwd: Path, env: dict[str, str], *args: str) -> str:
    proc = _run(["git", *args], cwd, env)
    assert proc.returncode == 0, f"git {' '.join(args)}: {proc.stdout}{proc.stderr}"
    return proc.stdout


def _lantern(project: Path, env: dict[str, str], *args: str) -> subprocess.CompletedProcess[str]:
    return _run([sys.executable, "-m", "toolchain", *args], project, env)


def _top_level(modules: set[str]) -> set[str]:
    return {m.split(".")[0] for m in modules}


def _tree(folder: Path) -> dict[str, bytes]:
    return {
        f.relative_to(folder).as_posix(): f.read_bytes()
        for f in sorted(folder.rglob("*"))
        if f.is_file()
    }


def _edit(path: Path, old: str, new: str) -> int:
    """Replace the first ``old`` in the file; the line it was on."""
    text = path.read_text()
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, 1))
    return text[: text.index(old)].count("\n") + 1


@dataclass
class Snapshot:
    code: Path  # holds toolchain/ and what pip needs: PYTHONPATH for direct runs
    files: dict[str, bytes]  # the same, by path
    lamp: bytes  # hlsl/lamp.fx
    scene: bytes  # hlsl/scenes/lamp_face.toml


def _write_sources(project: Path, snap: Snapshot) -> None:
    (project / "hlsl" / "inc").mkdir(parents=True)
    (project / "hlsl" / "scenes").mkdir()
    (project / "hlsl" / "lamp.fx").write_bytes(snap.lamp)
    (project / "hlsl" / "scenes" / "lamp_face.toml").write_bytes(snap.scene)
    (project / "hlsl" / "tinted.fx").write_text(TINTED_FX)
    (project / "hlsl" / "inc" / "tint.fxh").write_text(TINT_FXH)
    (project / "hlsl" / "inc" / "unused.fxh").write_text(UNUSED_FXH)
    (project / "pyproject.toml").write_text(
        '[project]\nname = "consumer"\nversion = "0"\n\n'
        '[tool.lantern]\nsource = "hlsl"\noutput = "generated"\n'
    )
    (project / "README.md").write_text("# A project whose shaders lantern keeps\n")
    (project / ".gitignore").write_text("build/\n")


@dataclass
class Project:
    """A throwaway project; ``env`` runs the snapshot's code with the logging tool wrappers."""

    path: Path
    env: dict[str, str]
    log: Path

    def lantern(self, *args: str) -> subprocess.CompletedProcess[str]:
        return _lantern(self.path, self.env, *args)

    def starts(self) -> list[str]:
        """The tool processes started since the last ``forget()``."""
        return self.log.read_text().splitlines() if self.log.exists() else []

    def forget(self) -> None:
        self.log.unlink(missing_ok=True)

    def modules_after(self, argv: list[str]) -> tuple[int, set[str], str]:
        """Exit status and the modules ``lantern ARGV`` imported, in a fresh interpreter."""
        script = (
            "import json, sys\n"
            "from toolchain.cli import main\n"
            f"rc = main({argv!r})\n"
            "print(json.dumps({'rc': rc, 'modules': sorted(sys.modules)}))\n"
        )
        proc = _run([sys.executable, "-c", script], self.path, self.env)
        assert proc.stdout.strip(), proc.stderr
        result = json.loads(proc.stdout.strip().splitlines()[-1])
        return result["rc"], set(result["modules"]), proc.stderr


# -- fixtures --------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def base_env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """The environment with git isolated from the user's configuration."""
    folder = tmp_path_factory.mktemp("env")
    gitconfig = folder / "gitconfig"
    gitconfig.write_text(
        "[user]\n\tname = lantern tests\n\temail = tests@lantern.invalid\n"
        "[init]\n\tdefaultBranch = main\n[commit]\n\tgpgsign = false\n"
        "[advice]\n\tdetachedHead = false\n"
    )
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith(("LANTERN_", "PRE_COMMIT"))
        and k not in ("GIT_DIR", "GIT_WORK_TREE", "GIT_INDEX_FILE", "GIT_OBJECT_DIRECTORY", "SKIP")
        and k not in ("PYTHONPATH", "VIRTUAL_ENV")
    }
    env.update(
        GIT_CONFIG_GLOBAL=str(gitconfig),
        GIT_CONFIG_NOSYSTEM="1",
        PRE_COMMIT_HOME=str(_cache_root() / "pre-commit"),
        PRE_COMMIT_COLOR="never",
    )
    return env


@pytest.fixture(scope="session")
def snapshot(tmp_path_factory: pytest.TempPathFactory) -> Snapshot:
    files: dict[str, bytes] = {}
    for name in SNAPSHOT_FILES:
        if (REPO / name).is_file():
            files[name] = (REPO / name).read_bytes()
    for f in sorted((REPO / "toolchain").rglob("*")):
        rel = f.relative_to(REPO)
        if f.is_file() and "__pycache__" not in rel.parts and f.suffix != ".pyc":
            files[rel.as_posix()] = f.read_bytes()
    code = tmp_path_factory.mktemp("code")
    for name, data in files.items():
        (code / name).parent.mkdir(parents=True, exist_ok=True)
        (code / name).write_bytes(data)
    return Snapshot(
        code,
        files,
        (REPO / "hlsl" / "lamp.fx").read_bytes(),
        (REPO / "hlsl" / "scenes" / "lamp_face.toml").read_bytes(),
    )


@pytest.fixture(scope="session")
def tools_env(
    tmp_path_factory: pytest.TempPathFactory, base_env: dict[str, str], snapshot: Snapshot
) -> dict[str, str]:
    """``base_env`` running the snapshot's code, with the three tools replaced by wrappers that
    log each start to ``$LANTERN_TEST_TOOL_LOG``, and a tool-version cache of their own (the
    cache is keyed on the binary, so the real tools' entries stay as they are)."""
    folder = tmp_path_factory.mktemp("tools")
    env = {
        **base_env,
        "PYTHONPATH": str(snapshot.code),
        "XDG_CACHE_HOME": str(folder / "xdg"),
        LOG_VAR: os.devnull,
    }
    for tool in TOOLS:
        real = shutil.which(tool)
        script = folder / tool
        script.write_text(f'#!/bin/sh\necho "{tool} $*" >> "${LOG_VAR}"\nexec "{real}" "$@"\n')
        script.chmod(0o755)
        env[f"LANTERN_{tool.upper().replace('-', '_')}"] = str(script)
    return env


@pytest.fixture(scope="session")
def direct_template(
    tmp_path_factory: pytest.TempPathFactory, tools_env: dict[str, str], snapshot: Snapshot
) -> Path:
    """A project built by the snapshot's code (which also fills the wrappers' version cache)."""
    project = tmp_path_factory.mktemp("direct-template") / "project"
    project.mkdir()
    _write_sources(project, snapshot)
    proc = _lantern(project, tools_env, "build")
    assert proc.returncode == 0, proc.stderr
    return project


@pytest.fixture
def direct(direct_template: Path, tmp_path: Path, tools_env: dict[str, str]) -> Project:
    path = tmp_path / "project"
    shutil.copytree(direct_template, path, symlinks=True)
    log = tmp_path / "tool-starts.log"
    return Project(path, {**tools_env, LOG_VAR: str(log)}, log)


# The repository's effects and these of its scenes: one effect alone, one effect with bloom,
# and festival (lamp.fx and fin_lamp.fx objects, with bloom).
SCENE_SET = ("lamp_face", "lamp_bloom_off", "lamp_bloom_on", "fin_lamp", "festival")


@pytest.fixture(scope="session")
def scenes_template(tmp_path_factory: pytest.TempPathFactory, tools_env: dict[str, str]) -> Path:
    """A project with this checkout's hlsl/*.fx and the SCENE_SET scenes, built by the snapshot."""
    project = tmp_path_factory.mktemp("scenes-template") / "project"
    (project / "hlsl" / "scenes").mkdir(parents=True)
    for fx in sorted((REPO / "hlsl").glob("*.fx")):
        shutil.copyfile(fx, project / "hlsl" / fx.name)
    for name in SCENE_SET:
        src = REPO / "hlsl" / "scenes" / f"{name}.toml"
        shutil.copyfile(src, project / "hlsl" / "scenes" / src.name)
    (project / "pyproject.toml").write_text(
        '[project]\nname = "consumer"\nversion = "0"\n\n'
        '[tool.lantern]\nsource = "hlsl"\noutput = "generated"\n'
    )
    proc = _lantern(project, tools_env, "build")
    assert proc.returncode == 0, proc.stderr
    return project


@pytest.fixture
def scened(scenes_template: Path, tmp_path: Path, tools_env: dict[str, str]) -> Project:
    path = tmp_path / "project"
    shutil.copytree(scenes_template, path, symlinks=True)
    log = tmp_path / "tool-starts.log"
    return Project(path, {**tools_env, LOG_VAR: str(log)}, log)


@pytest.fixture(scope="session")
def hook_repo(base_env: dict[str, str], snapshot: Snapshot) -> tuple[Path, str]:
    """A git repository holding what pip needs of this checkout, committed deterministically
    (same content, same path, same commit: pre-commit's store then reuses its install)."""
    if not PRE_COMMIT.exists():
        pytest.skip(f"pre-commit is not installed next to {sys.executable}")
    digest = hashlib.sha256()
    for name, data in sorted(snapshot.files.items()):
        digest.update(name.encode() + b"\0" + hashlib.sha256(data).digest())
    cache = _cache_root()
    repo = cache / f"hook-repo-{digest.hexdigest()[:16]}"
    env = {
        **base_env,
        "GIT_AUTHOR_DATE": FIXED_DATE,
        "GIT_COMMITTER_DATE": FIXED_DATE,
        "GIT_AUTHOR_NAME": "lantern tests",
        "GIT_AUTHOR_EMAIL": "tests@lantern.invalid",
        "GIT_COMMITTER_NAME": "lantern tests",
        "GIT_COMMITTER_EMAIL": "tests@lantern.invalid",
    }
    with _locked(cache / ".lock"):
        head = _run(["git", "rev-parse", "--verify", "HEAD"], repo, env) if repo.is_dir() else None
        if head is None or head.returncode != 0:
            shutil.rmtree(repo, ignore_errors=True)
            tmp = cache / f".{repo.name}.{os.getpid()}"
            shutil.rmtree(tmp, ignore_errors=True)
            for name, data in snapshot.files.items():
                (tmp / name).parent.mkdir(parents=True, exist_ok=True)
                (tmp / name).write_bytes(data)
            _git(tmp, env, "init", "-q")
            _git(tmp, env, "add", "-A")
            _git(tmp, env, "commit", "-q", "-m", "lantern snapshot for the hook tests")
            tmp.rename(repo)
        for old in cache.glob("hook-repo-*"):
            if old != repo:
                shutil.rmtree(old, ignore_errors=True)
        # Drop the installs of snapshots no live config uses any more.
        _run([str(PRE_COMMIT), "gc"], cache, env)
    return repo, _git(repo, env, "rev-parse", "HEAD").strip()


@pytest.fixture(scope="session")
def hooked_template(
    tmp_path_factory: pytest.TempPathFactory,
    base_env: dict[str, str],
    hook_repo: tuple[Path, str],
    snapshot: Snapshot,
) -> Path:
    """A git repository using ``hook_repo`` in its .pre-commit-config.yaml, generated/ built by
    the snapshot's code (with the real tools) and committed, the hook environment installed."""
    repo, rev = hook_repo
    project = tmp_path_factory.mktemp("hooked-template") / "project"
    project.mkdir()
    _write_sources(project, snapshot)
    proc = _lantern(project, {**base_env, "PYTHONPATH": str(snapshot.code)}, "build")
    assert proc.returncode == 0, proc.stderr
    config = {
        "repos": [
            {
                "repo": str(repo),
                "rev": rev,
                "hooks": [
                    {"id": "fx-check"},
                    {"id": "fx-render", "args": ["--report", "build/report"]},
                ],
            }
        ]
    }
    (project / ".pre-commit-config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    _git(project, base_env, "init", "-q")
    _git(project, base_env, "add", "-A")
    _git(project, base_env, "commit", "-q", "-m", "shaders")
    with _locked(_cache_root() / ".install.lock"):
        proc = _run([str(PRE_COMMIT), "install-hooks"], project, base_env, timeout=900)
    assert proc.returncode == 0, f"pre-commit could not install the hook repo:\n{proc.stdout}"
    return project


@pytest.fixture
def hooked(hooked_template: Path, tmp_path: Path) -> Path:
    project = tmp_path / "project"
    shutil.copytree(hooked_template, project, symlinks=True)
    return project


def _pre_commit(project: Path, env: dict[str, str], *args: str) -> subprocess.CompletedProcess[str]:
    return _run([str(PRE_COMMIT), *args], project, env, timeout=900)


# -- the manifest ----------------------------------------------------------------------------


def test_hook_manifest_declares_both_hooks() -> None:
    hooks = {h["id"]: h for h in yaml.safe_load((REPO / ".pre-commit-hooks.yaml").read_text())}
    assert set(hooks) == {"fx-check", "fx-render"}
    # No `files` pattern: pre-commit passes every staged file, and the hook keeps
    # those under the project's folders itself (an include may have any suffix).
    assert all("files" not in hook for hook in hooks.values())
    for hook in hooks.values():
        assert hook["language"] == "python"
        assert hook["pass_filenames"] is True
        assert hook["require_serial"] is True
        assert hook["entry"].split()[:3] == ["lantern", "hook", hook["id"]]
    assert hooks["fx-render"]["stages"] == ["pre-push", "manual"]
    # fx-check: at commit time only, and on every commit, so deletions are seen.
    assert hooks["fx-check"]["stages"] == ["pre-commit"]
    assert hooks["fx-check"]["always_run"] is True


# -- direct runs -----------------------------------------------------------------------------


def test_unrelated_files_start_no_compiler_and_import_no_build_code(direct: Project) -> None:
    (direct.path / "README.md").write_text("changed\n")
    (direct.path / "src").mkdir()
    (direct.path / "src" / "elsewhere.hlsl").write_text("float4 x;\n")
    for hook in ("fx-check", "fx-render"):
        rc, modules, err = direct.modules_after(
            ["hook", hook, "README.md", "src/elsewhere.hlsl", "missing.fx"]
        )
        assert rc == 0, err
        assert "nothing to do" in err
        assert not {m for m in modules if m.startswith(("toolchain.build", "toolchain.compile"))}
        assert not _top_level(modules) & (HEAVY | {"jinja2"})
    proc = direct.lantern("hook", "fx-check")  # no files at all
    assert proc.returncode == 0, proc.stderr
    assert direct.starts() == []
    assert not (direct.path / "build").exists()


def test_fx_check_imports_no_numpy_moderngl_or_vulkan_while_compiling(direct: Project) -> None:
    _edit(direct.path / "hlsl" / "lamp.fx", *DIMMER)
    rc, modules, err = direct.modules_after(["hook", "fx-check", "hlsl/lamp.fx"])
    assert rc == 1, err
    assert "toolchain.build.builder" in modules
    assert direct.starts(), "it compiled"
    assert not _top_level(modules) & HEAVY, sorted(_top_level(modules) & HEAVY)


def test_fresh_effect_passes_without_starting_a_tool(direct: Project) -> None:
    before = _tree(direct.path / "generated")
    proc = direct.lantern("hook", "fx-check", "hlsl/lamp.fx", "hlsl/inc/tint.fxh")
    assert proc.returncode == 0, proc.stderr
    assert "0 compiled" in proc.stderr and "up to date" in proc.stderr
    assert direct.starts() == []
    assert _tree(direct.path / "generated") == before


def test_changed_effect_is_rebuilt_and_listed(direct: Project) -> None:
    _edit(direct.path / "hlsl" / "lamp.fx", *DIMMER)
    proc = direct.lantern("hook", "fx-check", "hlsl/lamp.fx")
    assert proc.returncode == 1
    assert "(1 effect(s) compiled)" in proc.stderr
    assert "generated/lamp/Lamp/P0/frag.spv" in proc.stderr
    assert "generated/manifest.json" in proc.stderr
    assert "generated/tinted/" not in proc.stderr
    assert "git add generated" in proc.stderr
    assert any(s.startswith("glslangValidator") for s in direct.starts())
    direct.forget()
    again = direct.lantern("hook", "fx-check", "hlsl/lamp.fx")
    assert again.returncode == 0, again.stderr
    assert direct.starts() == []
    assert direct.lantern("check").returncode == 0


def test_edited_include_rebuilds_exactly_its_includers(direct: Project) -> None:
    fxh = direct.path / "hlsl" / "inc" / "tint.fxh"
    _edit(fxh, "return color * tintColor;", "return color.bgra * tintColor;")
    proc = direct.lantern("hook", "fx-check", "hlsl/inc/tint.fxh")
    assert proc.returncode == 1
    assert "generated/tinted/Tinted/P0/frag.spv" in proc.stderr
    assert "generated/lamp/" not in proc.stderr
    assert "git add generated" in proc.stderr
    assert direct.starts()
    direct.forget()
    assert direct.lantern("hook", "fx-check", "hlsl/inc/tint.fxh").returncode == 0
    assert direct.starts() == []


def test_include_used_by_no_effect_compiles_nothing(direct: Project) -> None:
    (direct.path / "hlsl" / "inc" / "unused.fxh").write_text(UNUSED_FXH + "// edited\n")
    proc = direct.lantern("hook", "fx-check", "hlsl/inc/unused.fxh")
    assert proc.returncode == 0, proc.stderr
    assert "0 compiled" in proc.stderr
    assert direct.starts() == []


def test_hand_edited_generated_file_is_restored(direct: Project) -> None:
    vert = direct.path / "generated" / "lamp" / "Lamp" / "P0" / "vert.hlsl"
    good = vert.read_bytes()
    vert.write_bytes(good + b"// tweaked by hand\n")
    proc = direct.lantern("hook", "fx-check", "generated/lamp/Lamp/P0/vert.hlsl")
    assert proc.returncode == 1
    assert "generated/lamp/Lamp/P0/vert.hlsl" in proc.stderr
    assert vert.read_bytes() == good


def test_broken_effect_reports_file_line_col_and_writes_nothing(direct: Project) -> None:
    line = _edit(direct.path / "hlsl" / "lamp.fx", *TYPO)
    before = _tree(direct.path / "generated")
    proc = direct.lantern("hook", "fx-check", "hlsl/lamp.fx")
    assert proc.returncode == 1
    assert re.search(rf"^hlsl/lamp\.fx:{line}:\d+: error: .+ \[FX\d{{4}}\]$", proc.stderr, re.M), (
        proc.stderr
    )
    assert _tree(direct.path / "generated") == before
    github = direct.lantern("hook", "fx-check", "--format", "github", "hlsl/lamp.fx")
    assert github.returncode == 1
    assert re.search(
        rf"^::error file=hlsl/lamp\.fx,line={line},col=\d+,title=FX\d{{4}}::", github.stderr, re.M
    )
    js = direct.lantern("hook", "fx-check", "--format", "json", "hlsl/lamp.fx")
    assert js.returncode == 1
    [diag] = [d for d in json.loads(js.stdout) if d["file"] == "hlsl/lamp.fx"]
    assert diag["line"] == line and diag["severity"] == "error"


def test_broken_include_is_reported_in_the_include(direct: Project) -> None:
    fxh = direct.path / "hlsl" / "inc" / "tint.fxh"
    line = _edit(fxh, "return color * tintColor;", "return color * tintColour;")
    proc = direct.lantern("hook", "fx-check", "hlsl/inc/tint.fxh")
    assert proc.returncode == 1
    assert re.search(rf"^hlsl/inc/tint\.fxh:{line}:\d+: error: ", proc.stderr, re.M), proc.stderr


def test_changes_are_reported_as_github_annotations(direct: Project) -> None:
    _edit(direct.path / "hlsl" / "lamp.fx", *DIMMER)
    proc = direct.lantern("hook", "fx-check", "--format", "github", "hlsl/lamp.fx")
    assert proc.returncode == 1
    assert "::error file=generated/lamp/Lamp/P0/frag.spv,line=1,col=1,title=FX0001::" in proc.stderr


def test_configured_folders_decide_what_is_relevant(direct: Project, snapshot: Snapshot) -> None:
    project = direct.path.parent / "other"
    (project / "shaders").mkdir(parents=True)
    (project / "hlsl").mkdir()
    (project / "pyproject.toml").write_text('[tool.lantern]\nsource = "shaders"\noutput = "out"\n')
    (project / "shaders" / "lamp.fx").write_bytes(snapshot.lamp)
    (project / "hlsl" / "lamp.fx").write_bytes(snapshot.lamp)
    other = Project(project, direct.env, direct.log)
    proc = other.lantern("hook", "fx-check", "hlsl/lamp.fx")
    assert proc.returncode == 0 and "nothing to do" in proc.stderr
    assert not (project / "out").exists()
    assert other.starts() == []
    proc = other.lantern("hook", "fx-check", "shaders/lamp.fx")
    assert proc.returncode == 1 and "out/manifest.json" in proc.stderr
    assert (project / "out" / "manifest.json").is_file()
    # From a sub-folder: paths are relative to the working directory.
    sub = Project(project / "shaders", direct.env, direct.log)
    assert sub.lantern("hook", "fx-check", "lamp.fx").returncode == 0


def test_missing_source_folder_is_an_environment_problem(direct: Project) -> None:
    (direct.path / "pyproject.toml").write_text('[tool.lantern]\nsource = "fx"\n')
    proc = direct.lantern("hook", "fx-check", "fx/gone.fx")
    assert proc.returncode == 2
    assert "does not exist [FX9011]" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert direct.lantern("hook", "fx-check", "--jobs", "0", "x").returncode == 2
    assert direct.lantern("hook", "fx-lint", "x").returncode == 2


def test_affected_effects_follow_the_manifest(direct: Project) -> None:
    from toolchain.config import load_config
    from toolchain.hooks import affected_effects

    config = load_config(direct.path)
    manifest = json.loads((direct.path / "generated" / "manifest.json").read_text())

    def affected(*rels: str) -> set[str]:
        return affected_effects([(direct.path / r).resolve() for r in rels], config, manifest)

    assert affected("hlsl/inc/tint.fxh") == {"tinted.fx"}
    assert affected("hlsl/inc/unused.fxh") == set()
    assert affected("hlsl/lamp.fx") == {"lamp.fx"}
    assert affected("hlsl/new.fx") == {"new.fx"}  # not built yet: still an effect
    assert affected("generated/lamp/Lamp/P0/vert.hlsl") == {"lamp.fx"}
    assert affected("generated/manifest.json") == {"lamp.fx", "tinted.fx"}
    assert affected("README.md") == set()


def test_fx_render_without_affected_scenes_renders_automatic_scenes_or_nothing(
    direct: Project,
) -> None:
    # tinted.fx includes tint.fxh and no scene file renders it: its automatic scenes.
    proc = direct.lantern("hook", "fx-render", "hlsl/inc/tint.fxh", "--backends", "gl")
    assert proc.returncode == 0, proc.stderr
    assert "no scene file renders tinted.fx: automatic scenes" in proc.stderr
    assert "tinted/Tinted gl330: PASS" in proc.stderr
    # Without automatic scenes: nothing to render, and nothing heavy is even imported.
    pyproject = direct.path / "pyproject.toml"
    pyproject.write_text(pyproject.read_text() + "auto_scenes = false\n")
    shutil.rmtree(direct.path / "build")
    rc, modules, err = direct.modules_after(["hook", "fx-render", "hlsl/inc/tint.fxh"])
    assert rc == 0, err
    assert "no scene renders" in err
    assert not _top_level(modules) & HEAVY
    assert direct.starts() == []
    assert not (direct.path / "build").exists()


def test_fx_render_renders_the_scenes_of_the_changed_effect(direct: Project) -> None:
    proc = direct.lantern("hook", "fx-render", "hlsl/lamp.fx", "--report", "build/r")
    assert proc.returncode == 0, proc.stderr
    assert "1 scene(s) render the changed effects: lamp-face" in proc.stderr
    assert (direct.path / "build" / "r" / "junit.xml").is_file()
    scene = direct.lantern("hook", "fx-render", "hlsl/scenes/lamp_face.toml", "--backends", "gl")
    assert scene.returncode == 0, scene.stderr
    assert "lamp-face" in scene.stderr
    assert (direct.path / "build" / "report" / "junit.xml").is_file()
    assert direct.starts() == []


def _rendered(project: Project, *args: str) -> tuple[str, list[str]]:
    """``lantern hook fx-render ARGS --backends gl``: the scenes it names, those it rendered."""
    report = project.path / "build" / "report"
    shutil.rmtree(report, ignore_errors=True)
    proc = project.lantern("hook", "fx-render", *args, "--backends", "gl")
    assert proc.returncode == 0, proc.stderr
    m = re.search(r"fx-render: \d+ scene\(s\) render the changed effects: (.+)$", proc.stderr, re.M)
    assert m, proc.stderr
    cases = json.loads((report / "report.json").read_text())["cases"]
    return m.group(1), sorted({c["scene"] for c in cases})


def test_fx_render_selects_the_scenes_whose_bloom_renders_bloom_fx(scened: Project) -> None:
    named, rendered = _rendered(scened, "hlsl/bloom.fx")
    assert named == "festival, lamp-bloom-on"
    assert rendered == ["festival", "lamp-bloom-on"]
    # A generated file of bloom.fx concerns the same scenes.
    named, _ = _rendered(scened, "generated/bloom/BrightPass/Extract/frag.spv")
    assert named == "festival, lamp-bloom-on"
    assert scened.starts() == []


def test_fx_render_selects_festival_for_each_effect_its_objects_use(scened: Project) -> None:
    named, rendered = _rendered(scened, "hlsl/lamp.fx")
    assert named == "festival, lamp-bloom-off, lamp-bloom-on, lamp-face"
    assert rendered == ["festival", "lamp-bloom-off", "lamp-bloom-on", "lamp-face"]
    named, rendered = _rendered(scened, "hlsl/fin_lamp.fx")
    assert named == "festival, fin-lamp"
    assert rendered == ["festival", "fin-lamp"]
    assert scened.starts() == []


def test_fx_render_refuses_stale_outputs_and_fails_on_a_wrong_picture(direct: Project) -> None:
    _edit(direct.path / "hlsl" / "lamp.fx", *DIMMER)
    stale = direct.lantern("hook", "fx-render", "hlsl/lamp.fx")
    assert stale.returncode == 1
    assert stale.stderr == (
        "hlsl/lamp.fx:1:1: error: changed since the last build: run `lantern build` "
        "(or the fx-check hook) before rendering [FX0001]\n"
    )
    assert not (direct.path / "build").exists()
    assert direct.lantern("hook", "fx-check", "hlsl/lamp.fx").returncode == 1
    wrong = direct.lantern("hook", "fx-render", "hlsl/lamp.fx", "--backends", "gl")
    assert wrong.returncode == 1, wrong.stderr
    assert "FAIL" in wrong.stderr


# -- the real pre-commit ---------------------------------------------------------------------


@pytest.mark.slow
def test_try_repo_runs_fx_check_on_a_good_effect(
    hooked: Path, hook_repo: tuple[Path, str], base_env: dict[str, str]
) -> None:
    repo, _ = hook_repo
    files = ["hlsl/lamp.fx", "hlsl/tinted.fx"]
    proc = _pre_commit(hooked, base_env, "try-repo", str(repo), "fx-check", "--files", *files)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert re.search(r"lantern fx-check.*Passed", proc.stdout), proc.stdout


def test_commit_with_a_stale_output_is_stopped_fixed_and_then_passes(
    hooked: Path, base_env: dict[str, str]
) -> None:
    env = base_env
    _pre_commit(hooked, env, "install")
    _edit(hooked / "hlsl" / "lamp.fx", *DIMMER)
    _git(hooked, env, "add", "hlsl/lamp.fx")
    first = _run(["git", "commit", "-m", "dimmer paper"], hooked, env, timeout=900)
    out = first.stdout + first.stderr
    assert first.returncode == 1, out
    assert re.search(r"lantern fx-check.*Failed", out), out
    assert "generated/lamp/Lamp/P0/frag.spv" in out
    assert "git add generated" in out
    assert "files were modified by this hook" in out
    _git(hooked, env, "add", "generated")
    second = _run(["git", "commit", "-m", "dimmer paper"], hooked, env, timeout=900)
    out = second.stdout + second.stderr
    assert second.returncode == 0, out
    assert re.search(r"lantern fx-check.*Passed", out), out
    assert _git(hooked, env, "status", "--porcelain") == ""
    # The same check without committing.
    rerun = _pre_commit(hooked, env, "run", "fx-check", "--files", "hlsl/lamp.fx")
    assert rerun.returncode == 0, rerun.stdout


def test_pre_commit_reports_a_broken_effect_as_file_line_col(
    hooked: Path, base_env: dict[str, str]
) -> None:
    line = _edit(hooked / "hlsl" / "lamp.fx", *TYPO)
    proc = _pre_commit(hooked, base_env, "run", "fx-check", "--files", "hlsl/lamp.fx")
    assert proc.returncode == 1
    assert re.search(rf"^hlsl/lamp\.fx:{line}:\d+: error: .+ \[FX\d{{4}}\]$", proc.stdout, re.M), (
        proc.stdout
    )
    assert _git(hooked, base_env, "status", "--porcelain", "generated") == ""


def test_unrelated_commit_starts_no_compiler(
    hooked: Path, tools_env: dict[str, str], base_env: dict[str, str], tmp_path: Path
) -> None:
    log = tmp_path / "tool-starts.log"
    env = {**tools_env, LOG_VAR: str(log)}
    del env["PYTHONPATH"]  # the hook runs the copy pre-commit installed
    _pre_commit(hooked, env, "install")
    (hooked / "README.md").write_text("# Reworded\n")
    _git(hooked, env, "add", "README.md")
    commit = _run(["git", "commit", "-m", "docs"], hooked, env, timeout=900)
    out = commit.stdout + commit.stderr
    assert commit.returncode == 0, out
    # fx-check runs on every commit (to see deletions) and passes without a compiler.
    assert re.search(r"lantern fx-check.*Passed", out), out
    run = _pre_commit(hooked, env, "run", "fx-check", "--files", "README.md", "pyproject.toml")
    assert run.returncode == 0 and "Passed" in run.stdout, run.stdout
    # The hook itself, handed a file that matches `files` outside hlsl/: nothing started.
    (hooked / "docs").mkdir()
    (hooked / "docs" / "snippet.hlsl").write_text("float4 x;\n")
    run = _pre_commit(hooked, env, "run", "fx-check", "--verbose", "--files", "docs/snippet.hlsl")
    assert run.returncode == 0 and "nothing to do" in run.stdout, run.stdout
    assert not log.exists(), log.read_text()


def test_fx_render_runs_in_the_manual_stage_and_can_be_skipped(
    hooked: Path, base_env: dict[str, str]
) -> None:
    render = _pre_commit(
        hooked, base_env, "run", "fx-render", "--hook-stage", "manual", "--verbose",
        "--files", "hlsl/lamp.fx", "hlsl/inc/tint.fxh",
    )  # fmt: skip
    assert render.returncode == 0, render.stdout
    assert re.search(r"lantern fx-render.*Passed", render.stdout)
    assert "lamp-face" in render.stdout
    assert (hooked / "build" / "report" / "junit.xml").is_file()
    # Not at commit time: fx-render belongs to the pre-push and manual stages.
    commit_stage = _pre_commit(hooked, base_env, "run", "--files", "hlsl/lamp.fx")
    assert commit_stage.returncode == 0, commit_stage.stdout
    assert "fx-render" not in commit_stage.stdout
    skipped = _pre_commit(
        hooked, {**base_env, "SKIP": "fx-render"}, "run", "--hook-stage", "manual",
        "--files", "hlsl/lamp.fx",
    )  # fmt: skip
    assert skipped.returncode == 0, skipped.stdout
    assert re.search(r"lantern fx-render.*Skipped", skipped.stdout), skipped.stdout
    assert "fx-check" not in skipped.stdout  # fx-check is a pre-commit-stage hook only


def test_deleting_an_effect_removes_its_outputs_in_the_commit(
    hooked: Path, base_env: dict[str, str]
) -> None:
    """pre-commit passes no deleted file; fx-check runs on every commit and sees from
    the manifest that an effect is gone: it removes the outputs, fails once, and the
    commit passes after `git add`."""
    env = base_env
    _pre_commit(hooked, env, "install")
    assert (hooked / "generated" / "tinted").is_dir()
    _git(hooked, env, "rm", "-q", "hlsl/tinted.fx")
    first = _run(["git", "commit", "-m", "no tint"], hooked, env, timeout=900)
    out = first.stdout + first.stderr
    assert first.returncode == 1, out
    assert re.search(r"lantern fx-check.*Failed", out), out
    assert re.search(r"generated/tinted/\S+ \(removed\)", out), out
    assert not (hooked / "generated" / "tinted").exists()
    _git(hooked, env, "add", "-A", "generated")
    second = _run(["git", "commit", "-m", "no tint"], hooked, env, timeout=900)
    out = second.stdout + second.stderr
    assert second.returncode == 0, out
    assert _git(hooked, env, "status", "--porcelain") == ""


def test_affected_effects_map_nested_outputs_to_their_effect(tmp_path: Path) -> None:
    # An effect in a sub-folder has a relative-path manifest key (World/Water), and
    # its outputs lie under that path: generated/World/Water/<technique>/<pass>/...
    from toolchain.config import load_config
    from toolchain.hooks import affected_effects

    (tmp_path / "pyproject.toml").write_text(
        '[tool.lantern]\nsource = "Content/Effects"\noutput = "Content/Generated"\n'
    )
    config = load_config(tmp_path)
    manifest = {
        "effects": {
            "World": {"source": "World.fx", "includes": []},
            "World/Water": {"source": "World/Water.fx", "includes": ["Common/Waves.inc"]},
        }
    }

    def affected(rel: str) -> set[str]:
        return affected_effects([(tmp_path / rel).resolve()], config, manifest)

    out = "Content/Generated"
    assert affected(f"{out}/World/Water/Water/P0/frag.330.glsl") == {"World/Water.fx"}
    assert affected(f"{out}/World/Sky/P0/frag.spv") == {"World.fx"}
    assert affected(f"{out}/Other/T/P0/frag.spv") == set()
    assert affected("Content/Effects/Common/Waves.inc") == {"World/Water.fx"}
