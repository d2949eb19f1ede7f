"""Write the report folder: index.html (jinja2, autoescaped), report.json, junit.xml.

report.json (schema 1)::

    {"schema": 1, "lantern": version, "generated": folder, "tolerance": {...},
     "devices": {backend: {"renderer", "version", "details"} | {"unavailable": reason}},
     "tools": {...}, "summary": {"pass": n, "warn": n, "fail": n, "unavailable": n},
     "cases": [{"scene", "backend", "status": "pass"|"warn"|"fail"|"unavailable",
                "max_abs_error": LSB | null, "mean_abs_error": LSB | null,
                "time_s": seconds | null, "reasons": [str], "metrics": {...},
                "images": {"frame", "diff", "mask"}}],
     "cross": [{"scene", "a", "b", "bit_identical_fraction", "max_abs_difference",
                "max_abs_difference_interior", "status", "image"?}],
     "scenes": [{"scene", "auto": bool, "file": path | null,
                 "sources": [{"effect", "technique", "path", "line"}],
                 "reference_time_s": seconds | null, "reference_suspect": bool}],
     "coverage": {"techniques": n, "uncovered": [{"effect", "technique"}]}}

``time_s`` is the wall time of the case's first render in its backend's child
process (3 decimals; null when it was not rendered), ``reference_time_s`` that
of the scene's reference frame.  ``image`` (on the gl330-vs-vk pair only) is
the heatmap of their difference, scaled as the cases' ``diff`` images.
``reference_suspect`` is true when every judged case of the scene fails but
the backends agree with one another.  ``coverage.uncovered`` lists the built
techniques no validated scene draws.

The JUnit file has one testcase per scene × backend (classname
``lantern.<scene>``, ``time`` its ``time_s``; the testsuite's ``time`` their
sum); a failing case carries its numbers in the failure message, an
unavailable one is an error, a warning is a pass with ``system-out``.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any
from xml.etree import ElementTree as ET

import jinja2

from toolchain.report.page import FILTERS, SUSPECT, show, worst
from toolchain.report.states import COLUMNS as STATE_COLUMNS


def _env() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.PackageLoader("toolchain.report", "templates"),
        autoescape=jinja2.select_autoescape(["html", "j2"], default=True),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        # Every value passes a filter of report/page.py, so no None/True reaches the page.
        finalize=_no_repr,
    )
    env.filters.update(FILTERS)
    return env


def _no_repr(value: Any) -> Any:
    """The last guard for a value printed without a filter: None/booleans as words."""
    return show(value) if value is None or isinstance(value, bool) else value


def render_html(page: dict[str, Any]) -> str:
    """index.html from ``page_from``'s dict."""
    return _env().get_template("report.html.j2").render(**page)


def page_from(
    doc: dict[str, Any], scenes: list[dict[str, Any]], full_scale: float, tolerance_text: str
) -> dict[str, Any]:
    """What the HTML page shows: the report document's summary, devices, tools,
    cases and coverage, the scenes with their images (each marked ``failed`` when a
    case fails, for the page's filter), and how to read the difference images."""
    page = {k: doc[k] for k in ("cases", "summary", "devices", "tools", "generated")}
    shown = [
        {**s, "failed": any(c["status"] == "fail" for c in s["cases"]), "worst": worst(s["cases"])}
        for s in scenes
    ]
    coverage = doc.get("coverage", {"techniques": 0, "uncovered": []})
    page.update(
        scenes=shown,
        backends=[c["backend"] for c in scenes[0]["cases"]] if scenes else [],
        coverage=coverage,
        suspect_text=SUSPECT,
        amplify=f"{255 / full_scale:.0f}",
        full_scale=f"{full_scale:g}",
        tolerance_text=tolerance_text,
        state_columns=STATE_COLUMNS,
    )
    return page


def junit(doc: dict[str, Any]) -> bytes:
    cases = doc["cases"]
    suite = ET.Element(
        "testsuite",
        name="lantern.validate",
        tests=str(len(cases)),
        failures=str(sum(c["status"] == "fail" for c in cases)),
        errors=str(sum(c["status"] == "unavailable" for c in cases)),
        skipped="0",
        time=f"{sum(c.get('time_s') or 0.0 for c in cases):.3f}",
    )
    for c in cases:
        tc = ET.SubElement(
            suite,
            "testcase",
            classname=f"lantern.{c['scene']}",
            name=c["backend"],
            time=f"{c.get('time_s') or 0.0:.3f}",
        )
        m = c.get("metrics", {})
        numbers = (  # show(): "—" for a number the case does not have, never "None"
            f"max_abs_error={show(c['max_abs_error'])} LSB, "
            f"interior={show(m.get('max_abs_error_interior'))} LSB, "
            f"mean={show(c['mean_abs_error'])} LSB, "
            f"pixels_over_tolerance={show(m.get('pixels_over_tolerance'))}, "
            f"iou={show(m.get('coverage_iou'))}, "
            f"centroid_shift={show(m.get('centroid_shift_px'))} px"
        )
        if c["status"] == "fail":
            el = ET.SubElement(tc, "failure", message=f"{'; '.join(c['reasons'])} ({numbers})")
            el.text = numbers
        elif c["status"] == "unavailable":
            ET.SubElement(tc, "error", message="; ".join(c["reasons"]))
        else:
            ET.SubElement(tc, "system-out").text = f"{c['status']}: {numbers}"
    root = ET.Element("testsuites")
    root.append(suite)
    ET.indent(root)
    body: bytes = ET.tostring(root, encoding="utf-8")
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + body + b"\n"


def write_report(
    folder: Path, doc: dict[str, Any], page: dict[str, Any], images: dict[str, bytes]
) -> None:
    """Write everything into a fresh temporary folder, then swap it in whole."""
    folder = folder.resolve()
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".report-", dir=folder.parent))
    try:
        for rel, data in images.items():
            p = tmp / rel
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_bytes(data)
        (tmp / "report.json").write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")
        (tmp / "junit.xml").write_bytes(junit(doc))
        html = render_html(page)
        (tmp / "index.html").write_text(html)
        os.chmod(tmp, 0o755)
        old = folder.with_name(folder.name + ".old")
        if folder.exists():
            if old.exists():
                shutil.rmtree(old)
            folder.rename(old)
        tmp.rename(folder)
        if old.exists():
            shutil.rmtree(old)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
