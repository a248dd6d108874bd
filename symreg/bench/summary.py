"""The rows of a sweep summed up: medians over seeds, as markdown tables (every configuration,
then the engines side by side)."""

from __future__ import annotations

import math
from statistics import median
from typing import Optional

from symreg.bench.results import columns

GROUP = ("family", "size", "doors", "scale", "engine", "backend", "method", "tie_break",
         "where_possible", "anytime")


def summarize(rows: list[dict]) -> list[dict]:
    """One row per configuration without the seed: medians over seeds (a run that did not finish
    counts as infinitely slow), the largest memory, the phase with the largest median. Phases
    keep the order of the CSV's columns (``columns`` of every row), so that a summary of rows
    read back from it is the same as one of the rows as run."""
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault(tuple(row.get(k) for k in GROUP), []).append(row)
    order = [k for k in columns(rows) if k.startswith("phase_")]
    out = []
    for key, runs in groups.items():
        ok = [r for r in runs if r["status"] == "ok"]
        s = dict(zip(GROUP, key))
        s["runs"] = len(runs)
        s["ok"] = len(ok)
        s["statuses"] = ",".join(sorted({r["status"] for r in runs}))
        # When the median run did not finish: a lower bound on the median, from each run's time
        # or, for a killed run, its time limit (or how long it ran before a memory kill).
        bounds = [r["seconds"] if r["status"] == "ok" else
                  (r.get("time_limit") if r["status"] == "timeout" else None)
                  or (r.get("wall_seconds") if r["status"] in ("timeout", "memory") else 0) or 0
                  for r in runs]
        s["timeout"] = (median(bounds) or None) if len(ok) < len(runs) else None
        s["median_seconds"] = median(r["seconds"] if r["status"] == "ok" else math.inf
                                     for r in runs)
        s["phases"] = {k[6:]: median(r[k] for r in ok if r.get(k) is not None)
                       for k in order if any(r.get(k) is not None for r in ok)}
        s["dominant_phase"] = max(s["phases"], key=s["phases"].get) if s["phases"] else None
        rss = [r["peak_rss_mb"] for r in runs if r.get("peak_rss_mb") is not None]
        s["max_rss_mb"] = max(rss) if rss else None
        nodes = [r["bdd_nodes"] for r in ok if r.get("bdd_nodes") is not None]
        s["max_bdd_nodes"] = max(nodes) if nodes else None
        layers = [r["layers"] for r in ok if r.get("layers") is not None]
        s["median_layers"] = median(layers) if layers else None
        s["b_method"] = ",".join(sorted({r["b_method"] for r in ok if r.get("b_method")})) or None
        s["ties"] = ",".join(sorted({r["ties"] for r in ok if r.get("ties")})) or None
        loads = [r["load_avg"] for r in runs if r.get("load_avg") is not None]
        s["max_load"] = max(loads) if loads else None
        s["regret_of"] = {r["seed"]: r.get("regret") if r["status"] == "ok" else None
                          for r in runs}
        s["regrets"] = [s["regret_of"][seed] for seed in sorted(s["regret_of"])]
        gaps = [r["gap"] for r in ok if r.get("gap") is not None]
        s["median_gap"] = median(gaps) if gaps else None
        out.append(s)
    return out


def _seconds(x: float, timeout: Optional[float]) -> str:
    if math.isinf(x):
        return f">{timeout:.0f}" if timeout else "failed"
    return f"{x:.2f}" if x < 100 else f"{x:.0f}"


def markdown(rows: list[dict]) -> str:
    """The summary as markdown tables: every configuration, then explicit vs symbolic."""
    summary = summarize(rows)
    lines = ["| family | size | doors | costs | engine | method | runs | median s | "
             "phases (median s) | max RSS MiB | max BDD nodes | layers | B by | regret per seed | "
             "load |",
             "|---|---:|---:|---:|---|---|---:|---:|---|---:|---:|---:|---|---|---:|"]
    for s in summary:
        engine = s["engine"] + (f"/{s['backend']}" if s["backend"] != "-" else "")
        phases = ", ".join(f"{k} {v:.2f}" for k, v in s["phases"].items())
        runs = f"{s['ok']}/{s['runs']}" + ("" if s["ok"] == s["runs"] else f" ({s['statuses']})")
        regrets = " ".join("-" if r is None else str(r) for r in s["regrets"])
        lines.append(
            f"| {s['family']} | {s['size']} | {s['doors']} | x{s['scale']} | {engine} | "
            f"{_method(s)} | {runs} | "
            f"{_seconds(s['median_seconds'], s['timeout'])} | {phases} | "
            f"{_fmt(s['max_rss_mb'], '.0f')} | {_fmt(s['max_bdd_nodes'], 'd')} | "
            f"{_fmt(s['median_layers'], 'g')} | {s['b_method'] or '-'} | {regrets} | "
            f"{_fmt(s['max_load'], '.1f')} |")
    text = "\n".join(lines) + "\n"
    versus = _versus(summary)
    if versus:
        text += "\n" + versus
    return text


def _versus(summary: list[dict]) -> str:
    """The engines side by side, per world configuration (family, size, doors, costs, method),
    with the fastest marked and whether every engine found the same regret per seed. Engines
    that applied different tie-breaks (the search leaves ties it cannot afford) share a row,
    whose method names each one's."""
    engines = list(dict.fromkeys(_engine_name(s) for s in summary))
    if len(engines) < 2:
        return ""
    by: dict[tuple, dict] = {}
    for s in summary:
        key = (s["family"], s["size"], s["doors"], s["scale"], s["method"])
        by.setdefault(key, {})[_engine_name(s)] = s
    lines = ["| family | size | doors | costs | method | " + " | ".join(
        f"{e} median s" for e in engines) + " | same regrets |",
        "|---|---:|---:|---:|---|" + "---:|" * len(engines) + "---|"]
    for (family, size, doors, scale, method), row in by.items():
        if len(row) < 2:
            continue
        if len({s.get("ties") for s in row.values()}) == 1:
            method = _method(next(iter(row.values())))
        else:
            method += ", ties " + "; ".join(f"{e} {row[e].get('ties') or '-'}"
                                            for e in engines if e in row)
        cells = [_seconds(row[e]["median_seconds"], row[e]["timeout"]) if e in row else "-"
                 for e in engines]
        same = _same_regrets(list(row.values()))
        lines.append(f"| {family} | {size} | {doors} | x{scale} | {method} | "
                     + " | ".join(cells) + f" | {same} |")
    return "\n".join(lines) + "\n" if len(lines) > 2 else ""


def _same_regrets(summaries: list[dict]) -> str:
    """Whether the engines found the same regret on every seed they all ran ("n/a": none,
    or one of them did not finish on one)."""
    common = sorted(set.intersection(*(set(s["regret_of"]) for s in summaries)))
    regrets = [[s["regret_of"][seed] for seed in common] for s in summaries]
    if not common or any(None in r for r in regrets):
        return "n/a"
    return "yes" if all(r == regrets[0] for r in regrets) else "NO"


def _method(s: dict) -> str:
    """The method, with the tie-breaks its runs applied (none in CSVs from before them) and an
    anytime limit with the median gap it proved."""
    anytime = (f", {s['anytime']:g} s: median gap {_fmt(s['median_gap'] and 100 * s['median_gap'], '.1f')} %"
               if s.get("anytime") else "")
    return s["method"] + (f", ties {s['ties']}" if s.get("ties") else "") + anytime


def _engine_name(s: dict) -> str:
    return s["engine"] + (f"/{s['backend']}" if s["engine"] == "symbolic" else "")


def _fmt(x, spec: str) -> str:
    return "-" if x is None else format(x, spec)
