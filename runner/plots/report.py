"""The run report: ``report.html``, one self-contained file (the figures inside as base64 PNG,
the style inline, nothing fetched) with the scenario's description, the run's verdict, the
phases and their results, the metrics beside their references (summary.json's
``metric_checks``: bound, the prototype's figure, note, status) and the figures."""
from __future__ import annotations

import base64
from html import escape
from typing import Any

from runner.plots.figures import Drawn
from runner.plots.recording import Recording

STYLE = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;
text-align:left}th{background:#f0f0f0}.bad{color:#b00;font-weight:bold}.good{color:#070}
img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}.note{color:#666}"""


def report_html(recording: Recording, drawn: list[Drawn], images: dict[str, bytes],
                notes: list[str]) -> str:
    """The report of the run in ``recording``: its figures from ``images`` (PNG by figure
    name), the skipped figures and other ``notes`` listed."""
    summary = recording.summary
    parts = [f"<h1>{escape(recording.title)}</h1>",
             f"<p>{escape(summary.get('description') or 'No description was recorded.')}</p>",
             _verdict(summary), "<h2>Phases</h2>", _phases_table(recording.phases),
             "<h2>Metrics</h2>", _metrics_table(summary), "<h2>Figures</h2>"]
    for each in drawn:
        if each.name in images:
            data = base64.b64encode(images[each.name]).decode("ascii")
            parts.append(f"<h3>{escape(each.title)}</h3>"
                         f'<img alt="{escape(each.title)}" src="data:image/png;base64,{data}">')
    skipped = [f"{each.name}: {each.note}" for each in drawn if each.figure is None] + notes
    if skipped:
        parts.append("<h3>Not shown</h3><ul>"
                     + "".join(f'<li class="note">{escape(text)}</li>' for text in skipped)
                     + "</ul>")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{escape(recording.title)}: run report</title><style>{STYLE}</style>"
            "</head><body>\n" + "\n".join(parts) + "\n</body></html>\n")


def _verdict(summary: dict[str, Any]) -> str:
    ok, checks_ok = summary.get("ok"), summary.get("checks_ok")
    words = ("ok" if ok and checks_ok else "phases ok, checks failed" if ok
             else f"failed: {summary.get('error')}")
    stop, wall = summary.get("stop_time"), summary.get("wall_time_s")
    timing = (f"{stop:g} s simulated in {wall:.3g} s of wall time"
              if isinstance(stop, (int, float)) and isinstance(wall, (int, float)) else "")
    settings = summary.get("settings") or []
    settings_text = f"; --set {escape(' '.join(settings))}" if settings else ""
    return (f'<p><span class="{"good" if ok and checks_ok else "bad"}">{escape(words)}</span>'
            f"; {escape(timing)}; seed {escape(str(summary.get('seed')))}, "
            f"{escape(str(summary.get('algorithm')))}{settings_text}; scenario file "
            f"{escape(str(summary.get('scenario_file') or 'not recorded'))}</p>")


def _table(header: tuple[str, ...], rows: list[tuple[Any, ...]], bad: list[bool]) -> str:
    head = "".join(f"<th>{escape(h)}</th>" for h in header)
    body = "".join("<tr" + (' class="bad"' if flag else "") + ">"
                   + "".join(f"<td>{escape(_text(cell))}</td>" for cell in row) + "</tr>"
                   for row, flag in zip(rows, bad))
    return f"<table><tr>{head}</tr>{body}</table>"


def _text(value: Any) -> str:
    if value is None:
        return ""
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _phases_table(phases: list[dict[str, Any]]) -> str:
    rows = [(p.get("name"), p.get("start"), p.get("end"), "yes" if p.get("ok") else "no",
             p.get("reason")) for p in phases]
    return _table(("phase", "start (s)", "end (s)", "met its end", "how it ended"), rows,
                  [not p.get("ok") for p in phases])


def _metrics_table(summary: dict[str, Any]) -> str:
    checks = summary.get("metric_checks", {})
    rows, bad = [], []
    for name, value in summary.get("metrics", {}).items():
        check = checks.get(name, {})
        bounds = " and ".join(f"{word} {check[key]:g}"
                              for key, word in (("at_least", "at least"), ("at_most", "at most"))
                              if check.get(key) is not None)
        shown = check.get("value", value)
        rows.append((name, "null" if shown is None else shown, check.get("unit", ""), bounds,
                     check.get("prototype"), check.get("status", ""), check.get("note", "")))
        bad.append(check.get("status") in ("outside", "not measured"))
    return _table(("metric", "value", "unit", "bound", "prototype", "status", "note"), rows, bad)
