"""The validation report as a reader uses it: the summary table and its links, the
"failures only" filter, the full-size image overlay, per-case timings (page,
report.json, junit.xml), the reference-suspect hint and the coverage line; the
page text never shows a Python repr.  Page building is tested on a small
document; the real report in headless Chromium over the DevTools protocol."""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import subprocess
import time
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest

from tests.conftest import DefaultReport
from tests.validate_helpers import ROOT, validate
from toolchain.report.page import (
    SUSPECT,
    duration,
    num,
    percent,
    show,
    suspect_reference,
    uncovered,
)
from toolchain.report.states import COLUMNS as STATE_COLUMNS
from toolchain.report.writer import junit, page_from, render_html

REPR = re.compile(r"\b(None|True|False)\b")


# --- the filters ------------------------------------------------------------------


def test_filters_never_print_a_python_repr() -> None:
    assert [show(None), show(True), show(False), show(0.25), show("x")] == [
        "—",
        "yes",
        "no",
        "0.25",
        "x",
    ]
    assert num(None, "LSB") == "—" and num(2.977, "LSB") == "2.977\u00a0LSB"
    assert num(3) == "3" and num(float("inf"), "dB") == "∞\u00a0dB"
    assert num(None, "dB", "∞") == "∞"


def test_durations_and_percentages_carry_units() -> None:
    assert duration(None) == "—"
    assert duration(0.0) == "<1\u00a0ms"
    assert duration(0.012) == "12\u00a0ms"
    assert duration(0.9999) == "1.00\u00a0s"
    assert duration(2.3456) == "2.35\u00a0s"
    assert percent(1.0) == "100\u00a0%" and percent(0.999616) == "99.96\u00a0%"
    assert percent(0.9999999) == "99.99\u00a0%"  # never "100" unless every pixel is


# --- the hint and the coverage ---------------------------------------------------


def _case(
    scene: str, backend: str, status: str, *, rendered: bool = True, time_s: float | None = 0.012
) -> dict[str, Any]:
    metrics: dict[str, Any] = {
        "max_abs_error_interior": 1.0,
        "rmse": 0.2,
        "psnr": None,  # identical pixels: infinite
        "flip_mean": None,
        "pixels_over_tolerance": 0 if status == "pass" else 40,
        "coverage_iou": None,
        "centroid_shift_px": None,
        "deterministic": True,
    }
    base = f"images/{scene}/{backend}"
    return {
        "scene": scene,
        "backend": backend,
        "status": status,
        "max_abs_error": 1.5 if rendered else None,
        "mean_abs_error": 0.1 if rendered else None,
        "time_s": time_s if rendered else None,
        "reasons": [] if status == "pass" else [f"{backend} is off"],
        "metrics": metrics if rendered else {},
        "images": (
            {"frame": f"{base}.png", "diff": f"{base}-diff.png", "mask": f"{base}-mask.png"}
            if rendered
            else {}
        ),
    }


def _cross(scene: str, a: str, status: str = "pass", same: float = 1.0) -> dict[str, Any]:
    return {
        "scene": scene,
        "a": a,
        "b": "vk",
        "bit_identical_fraction": same,
        "max_abs_difference": 0,
        "max_abs_difference_interior": 0,
        "status": status,
    }


def test_suspect_reference_needs_every_judged_case_failing_and_agreement() -> None:
    fails = [_case("s", b, "fail") for b in ("gl330", "gl120", "vk")]
    agree = [_cross("s", "gl330"), _cross("s", "gl120")]
    assert suspect_reference(fails, agree)
    # an unavailable backend is not counted either way
    assert suspect_reference([*fails, _case("s", "es100", "unavailable", rendered=False)], agree)
    assert not suspect_reference([*fails[:2], _case("s", "vk", "pass")], agree)
    assert not suspect_reference(fails, [_cross("s", "gl330", "warn", 0.5)])
    assert suspect_reference(fails, [_cross("s", "gl330", "warn", 1.0)])  # bit-identical
    assert not suspect_reference(fails, [])  # nothing says the backends agree
    assert not suspect_reference(fails[:1], agree)  # one backend agrees with no other
    broken = [_case("s", b, "fail", rendered=False) for b in ("gl330", "vk")]
    assert not suspect_reference(broken, agree)  # render errors are no agreement


def test_uncovered_lists_each_technique_no_scene_draws_once() -> None:
    built = [("a.fx", "T"), ("a.fx", "U"), ("b.fx", "T"), ("a.fx", "U")]
    assert uncovered(built, {("a.fx", "T")}) == [
        {"effect": "a.fx", "technique": "U"},
        {"effect": "b.fx", "technique": "T"},
    ]
    assert uncovered(built, set(built)) == []


# --- the page, from a small document ---------------------------------------------

BACKENDS = ("gl330", "vk")


def _scene(name: str, statuses: tuple[str, str], *, auto: bool = False) -> dict[str, Any]:
    cases = [_case(name, b, st) for b, st in zip(BACKENDS, statuses, strict=True)]
    cross = [{**_cross(name, "gl330"), "image": f"images/{name}/gl330-vs-vk-diff.png"}]
    suspect = suspect_reference(cases, cross)
    return {
        "name": name,
        "description": f"The {name} scene.",
        "effect": "lamp.fx",
        "technique": "Lamp",
        "reference": "lamp",
        "size": "4×3",
        "width": 4,
        "height": 3,
        "reference_image": f"images/{name}/reference.png",
        "states": [dict.fromkeys(STATE_COLUMNS, "off") | {"draw": "Lamp", "cull": "ccw"}],
        "not_rendered": [],
        "auto": auto,
        "group": "lamp.fx" if auto else "",
        "scene_text": 'name = "x"\nflag = true\n' if auto else None,
        "cases": cases,
        "cross": cross,
        "sources": [{"technique": "Lamp", "text": "hlsl/lamp.fx:66", "href": "../../hlsl/lamp.fx"}],
        "file": None if auto else {"text": f"{name}.toml", "href": f"../{name}.toml"},
        "reference_time_s": 0.25,
        "suspect": suspect,
        "cross_image": cross[0]["image"],
    }


def _small_page(uncovered_: list[dict[str, str]]) -> tuple[dict[str, Any], str]:
    scenes = [
        _scene("good", ("pass", "pass")),
        _scene("bad", ("fail", "pass")),
        _scene("odd", ("fail", "fail")),  # both fail, both agree: the reference is suspect
        _scene("lamp/Lamp", ("pass", "warn"), auto=True),
    ]
    cases = [c for s in scenes for c in s["cases"]]
    doc = {
        "cases": cases,
        "summary": {
            k: sum(c["status"] == k for c in cases) for k in ("pass", "warn", "fail", "unavailable")
        },
        "devices": {"gl": {"renderer": "llvmpipe", "version": None, "details": {"clip": True}}},
        "tools": {"spirv-val": "v2023"},
        "generated": "generated",
        "coverage": {"techniques": 3, "uncovered": uncovered_},
    }
    page = page_from(doc, scenes, 16.0, "tolerance text")
    return doc, render_html(page)


class _Page(HTMLParser):
    """The text nodes outside scripts and styles, every id, and the summary's links."""

    def __init__(self) -> None:
        super().__init__()
        self.texts: list[str] = []
        self.ids: dict[str, str] = {}  # id -> tag
        self.summary_links: list[str] = []
        self._skip = 0
        self._in_summary = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag in ("script", "style"):
            self._skip += 1
        if a.get("id"):
            self.ids[str(a["id"])] = tag
        if tag == "table" and a.get("id") == "summary":
            self._in_summary = True
        if tag == "a" and self._in_summary:
            self.summary_links.append(str(a.get("href")))

    def handle_endtag(self, tag: str) -> None:
        if tag in ("script", "style"):
            self._skip -= 1
        if tag == "table":
            self._in_summary = False

    def handle_data(self, data: str) -> None:
        if not self._skip and data.strip():
            self.texts.append(data)


def _parse(html: str) -> _Page:
    p = _Page()
    p.feed(html)
    return p


def test_page_has_no_python_repr_and_every_summary_link_lands() -> None:
    _, html = _small_page([])
    page = _parse(html)
    assert [t for t in page.texts if REPR.search(t)] == []
    sections = [h[1:] for h in page.summary_links if h.startswith("#")]
    assert sections == ["good", "bad", "odd", "lamp/Lamp"]
    assert all(page.ids.get(s) == "section" for s in sections)
    # the .fx technique line and the scene file, as relative links
    assert '<a href="../../hlsl/lamp.fx"><code>hlsl/lamp.fx:66</code></a> Lamp' in html
    assert '<a href="../good.toml">' in html
    assert "automatic scene, no file" in html
    assert "every technique has a scene (3 technique(s) built)" in html


def test_summary_comes_first_with_status_error_and_time() -> None:
    _, html = _small_page([])
    assert html.index('id="summary"') < html.index("Devices and tools")
    row = re.search(r'<tr data-failed="yes"><td class="nw"><a href="#bad">.*?</tr>', html, re.S)
    assert row, html
    assert "1.5\u00a0LSB" in row.group(0) and "12\u00a0ms" in row.group(0)
    assert 'class="badge fail">fail<' in row.group(0)
    # the filter's marks: rows and sections of passing scenes are "no"
    assert re.search(r'<section class="scene" id="good" data-failed="no">', html)
    assert re.search(r'<section class="scene" id="bad" data-failed="yes">', html)


def test_units_on_every_column_and_times_in_scene_tables() -> None:
    _, html = _small_page([])
    for header in ("max |e| (LSB)", "mean |e| (LSB)", "PSNR (dB)", "centroid shift (px)"):
        assert f">{header}</th>" in html
    assert "max |a−b| (LSB)" in html and "100\u00a0%" in html
    assert "rendered in 250\u00a0ms" in html  # the reference
    assert "4×3 px" in html


def test_suspect_hint_only_where_backends_agree_and_all_fail() -> None:
    _, html = _small_page([])
    sections = {
        m.group(1): m.group(0)
        for m in re.finditer(r'<section class="scene" id="([^"]+)".*?</section>', html, re.S)
    }
    hint = SUSPECT[0].upper() + SUSPECT[1:]
    assert hint in sections["odd"]
    assert [n for n, text in sections.items() if hint in text] == ["odd"]
    assert "gl330-vs-vk-diff.png" in sections["good"]


def test_coverage_line_lists_techniques_without_a_scene() -> None:
    _, html = _small_page([{"effect": "sprites.fx", "technique": "Additive"}])
    text = " ".join(" ".join(_parse(html).texts).split())
    assert "1 of 3 built technique(s) have no scene: sprites.fx Additive." in text


def test_junit_and_report_times() -> None:
    doc, _ = _small_page([])
    doc["cases"][0]["time_s"] = None  # not rendered: zero
    root = ET.fromstring(junit(doc))
    suite = root.find("testsuite")
    assert suite is not None
    times = [float(tc.attrib["time"]) for tc in suite.iter("testcase")]
    assert times[:2] == [0.0, 0.012]
    assert float(suite.attrib["time"]) == pytest.approx(sum(times), abs=1e-3)
    # the numbers in the messages read like the page: no Python repr
    assert not REPR.search(junit(doc).decode()), junit(doc).decode()


def test_autoescaped_with_filters() -> None:
    doc, _ = _small_page([])
    scene = _scene("esc", ("pass", "pass"))
    scene["description"] = "<b>bold</b>"
    html = render_html(page_from(doc, [scene], 16.0, "t"))
    assert "&lt;b&gt;bold&lt;/b&gt;" in html and "<b>bold</b>" not in html


# --- a real run: timings and the hint -------------------------------------------


def test_a_wrong_reference_model_is_flagged_suspect(tmp_path: Path) -> None:
    """lamp-moonlight judged by the plain ``lamp`` model (no scene light): every
    backend fails alike, so the report blames the reference."""
    text = (ROOT / "hlsl" / "scenes" / "lamp_moonlight.toml").read_text()
    text = text.replace('reference = "lamp_scene_light"', 'reference = "lamp"')
    text = text.replace('name = "lamp-moonlight"', 'name = "suspect"')
    path = tmp_path / "suspect.toml"
    path.write_text(text)
    report = tmp_path / "r"
    proc, doc = validate(report, "--scene-file", str(path), "--backends", "gl,vk")
    assert proc.returncode == 1, proc.stderr
    assert {c["status"] for c in doc["cases"]} == {"fail"}
    (scene,) = doc["scenes"]
    assert scene["reference_suspect"] is True and scene["file"].endswith("suspect.toml")
    lines = (ROOT / "hlsl" / "lamp.fx").read_text().splitlines()
    line = 1 + next(i for i, t in enumerate(lines) if t.startswith("technique LampSceneLight"))
    assert scene["sources"] == [
        {"effect": "lamp.fx", "technique": "LampSceneLight", "path": "hlsl/lamp.fx", "line": line}
    ]
    assert all(isinstance(c["time_s"], float) and c["time_s"] >= 0 for c in doc["cases"])
    assert isinstance(scene["reference_time_s"], float)
    html = (report / "index.html").read_text()
    assert SUSPECT[1:] in html
    gl_vk = next(x for x in doc["cross"] if x["a"] == "gl330")
    assert (report / gl_vk["image"]).is_file()
    uncovered_ = {(u["effect"], u["technique"]) for u in doc["coverage"]["uncovered"]}
    assert ("lamp.fx", "Lamp") in uncovered_ and ("lamp.fx", "LampSceneLight") not in uncovered_
    suite = ET.parse(report / "junit.xml").getroot().find("testsuite")
    assert suite is not None
    for tc in suite.iter("testcase"):
        assert float(tc.attrib["time"]) >= 0


# --- the real report in headless Chromium ----------------------------------------

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


class DevTools:
    """Chromium's DevTools protocol over ``--remote-debugging-pipe``: JSON messages
    ended by NUL, read by the browser from its fd 3, its replies written to fd 4."""

    def __init__(self, chromium: str, profile: Path, size: tuple[int, int]) -> None:
        import fcntl

        to_browser, self._send = os.pipe()
        self._recv, from_browser = os.pipe()
        # At fd 10 or above, so that the redirections onto 3 and 4 cannot clash (bash:
        # dash takes one-digit descriptors only); subprocess cannot renumber them itself.
        ends = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_browser, from_browser)]
        os.close(to_browser)
        os.close(from_browser)
        flags = [
            "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
            "--disable-background-networking", "--disable-component-update",
            "--disable-sync", "--remote-debugging-pipe", f"--user-data-dir={profile}",
            f"--window-size={size[0]},{size[1]}", "about:blank",
        ]  # fmt: skip
        self.proc = subprocess.Popen(
            ["bash", "-c", f'exec "$0" "$@" 3<&{ends[0]} 4>&{ends[1]}', chromium, *flags],
            pass_fds=ends,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for fd in ends:
            os.close(fd)
        self._next = 0
        self._buffer = b""
        self.session: str | None = None

    def call(self, method: str, **params: Any) -> dict[str, Any]:
        self._next += 1
        message: dict[str, Any] = {"id": self._next, "method": method, "params": params}
        if self.session is not None and not method.startswith("Target."):
            message["sessionId"] = self.session
        os.write(self._send, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            while b"\0" not in self._buffer:
                chunk = os.read(self._recv, 1 << 16)
                if not chunk:
                    raise RuntimeError("chromium closed the DevTools pipe")
                self._buffer += chunk
            raw, self._buffer = self._buffer.split(b"\0", 1)
            reply = json.loads(raw)
            if reply.get("id") == self._next:  # events (no id) are skipped
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                result: dict[str, Any] = reply["result"]
                return result
        raise TimeoutError(method)

    def open(self, url: str) -> None:
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)[
            "sessionId"
        ]
        self.call("Page.enable")
        self.call("Page.navigate", url=url)
        self.wait("document.body && document.body.hasAttribute('data-images')")

    def js(self, expression: str) -> Any:
        done = self.call(
            "Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True
        )
        if "exceptionDetails" in done:
            raise AssertionError(f"{expression}: {done['exceptionDetails']}")
        return done["result"].get("value")

    def wait(self, condition: str, timeout: float = 30) -> None:
        deadline = time.monotonic() + timeout
        while not self.js(f"Boolean({condition})"):
            if time.monotonic() > deadline:
                raise TimeoutError(condition)
            time.sleep(0.05)

    def click(self, selector: str) -> None:
        """A real mouse click at the middle of the element (scrolled into view)."""
        x, y = self.js(
            f"(function () {{ var e = document.querySelector({json.dumps(selector)});"
            "e.scrollIntoView({block: 'center'}); var r = e.getBoundingClientRect();"
            "return [r.left + r.width / 2, r.top + r.height / 2]; })()"
        )
        for kind in ("mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)

    def key(self, key: str, code: int) -> None:
        for kind in ("keyDown", "keyUp"):
            self.call(
                "Input.dispatchKeyEvent", type=kind, key=key, code=key, windowsVirtualKeyCode=code
            )

    def close(self) -> None:
        with contextlib.suppress(RuntimeError, OSError, TimeoutError):
            self.call("Browser.close")
        try:
            self.proc.wait(20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._send)
        os.close(self._recv)


@pytest.fixture
def browser(tmp_path: Path) -> Iterator[DevTools]:
    assert CHROMIUM is not None
    tools = DevTools(CHROMIUM, tmp_path / "profile", (1400, 1000))
    yield tools
    tools.close()


VISIBLE = "(function (s) { return Array.prototype.filter.call(document.querySelectorAll(s), \
function (e) { return e.offsetParent !== null; }).length; })"


@pytest.mark.skipif(CHROMIUM is None, reason="Debian package chromium is not installed")
@pytest.mark.slow
def test_report_navigates_in_headless_chromium(
    browser: DevTools, default_report: DefaultReport, tmp_path: Path
) -> None:
    assert default_report.returncode == 0, default_report.stderr
    report = default_report.folder  # read-only: only loaded
    browser.open((report / "index.html").as_uri())
    assert browser.js("document.body.getAttribute('data-images-broken')") == "0"

    # every summary link to a section lands on one; every file link on a file
    links = browser.js(
        "Array.prototype.map.call(document.querySelectorAll('#summary a'),"
        " function (a) { return a.getAttribute('href'); })"
    )
    sections = [h[1:] for h in links if h.startswith("#")]
    assert len(sections) == len(default_report.doc["scenes"]) > 0
    missing = browser.js(
        f"{json.dumps(sections)}.filter(function (id) {{ var e = document.getElementById(id);"
        " return !(e && e.tagName === 'SECTION'); })"
    )
    assert missing == []
    files = [h for h in links if not h.startswith("#")]
    assert files and all((report / h).resolve().is_file() for h in files), files

    # no Python repr in any text the page shows
    reprs = browser.js(
        "(function () { var w = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);"
        " var out = [], n; while ((n = w.nextNode())) { var p = n.parentNode.nodeName;"
        " if (p !== 'SCRIPT' && p !== 'STYLE' && /\\b(None|True|False)\\b/.test(n.data))"
        " out.push(n.data); } return out; })()"
    )
    assert reprs == []

    # "failures only": the default suite passes, so every scene row and section hides
    rows, scenes = "#summary tr[data-failed]", "section.scene"
    total = browser.js(f"document.querySelectorAll({json.dumps(scenes)}).length")
    assert browser.js(f"{VISIBLE}({json.dumps(scenes)})") == total
    browser.click("#failures-only")
    assert browser.js("document.getElementById('failures-only').checked") is True
    assert browser.js(f"{VISIBLE}({json.dumps(scenes)})") == 0
    assert browser.js(f"{VISIBLE}({json.dumps(rows)})") == 0
    assert browser.js(f"{VISIBLE}('#nothing-failed')") == 1
    assert browser.js(f"{VISIBLE}('#summary tr')") == 1  # the header stays
    browser.click("#failures-only")
    assert browser.js(f"{VISIBLE}({json.dumps(scenes)})") == total
    assert browser.js(f"{VISIBLE}({json.dumps(rows)})") == total

    # a picture opens full-size, magnified by a whole factor that fits; Escape closes
    first = "section.scene figure img"
    browser.click(first)
    browser.wait("document.getElementById('overlay') && !document.getElementById('overlay').hidden")
    browser.wait("document.getElementById('overlay-image').naturalWidth > 0")
    shown = browser.js(
        "(function () { var b = document.getElementById('overlay-image');"
        f" var t = document.querySelector({json.dumps(first)});"
        " return {src: b.src === t.src, w: b.naturalWidth, tw: t.naturalWidth,"
        " width: b.width, height: b.height, h: b.naturalHeight,"
        " render: getComputedStyle(b).imageRendering,"
        " vw: window.innerWidth, vh: window.innerHeight}; })()"
    )
    assert shown["src"] and shown["w"] == shown["tw"] > 0, shown
    zoom = shown["width"] // shown["w"]
    assert zoom >= 1 and shown["width"] == zoom * shown["w"], shown
    assert shown["height"] == zoom * shown["h"], shown
    assert shown["width"] <= shown["vw"] and shown["height"] <= shown["vh"], shown
    assert shown["render"] == "pixelated"
    shot = browser.call("Page.captureScreenshot", format="png")["data"]
    assert len(shot) > 10_000
    browser.key("+", 187)
    assert browser.js("document.getElementById('overlay-image').width") == (zoom + 1) * shown["w"]
    browser.key("Escape", 27)
    assert browser.js("document.getElementById('overlay').hidden") is True
    # a click closes it too
    browser.click(first)
    assert browser.js("document.getElementById('overlay').hidden") is False
    browser.click("#overlay")
    assert browser.js("document.getElementById('overlay').hidden") is True
