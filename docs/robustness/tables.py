#!/usr/bin/env python3
"""The tables of docs/robustness.md, from the summary.csv of the sweep folders.

    tables.py sweep DIR...          per folder: losses per run, extra time, first losses
    tables.py breaks DIR...         what breaks first, one column per folder
    tables.py compare KEY OFF ON    the same sweep without and with hardening

Every folder is a `cacn batch ... --sweep KEY=...` folder with one swept key (a second,
constant key such as `stale_after_s=5` is allowed). Python 3 standard library only.
"""

import csv
import sys
from pathlib import Path

NAMES = {
    "position_noise_m": "Position noise σ (m)",
    "velocity_noise_mps": "Velocity noise σ (m/s)",
    "latency_s": "Latency (s)",
    "dropout_prob": "Dropout probability",
    "gust_mps": "Gust σ (m/s)",
    "command_delay_s": "Command delay (s)",
    "wind_mps": "Wind (m/s)",
}


def load(folder):
    """(key, rows) of a folder: the first swept key that takes more than one value."""
    with open(Path(folder) / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    header = list(rows[0].keys())
    keys = header[2 : header.index("runs")]
    varying = [k for k in keys if len({r[k] for r in rows}) > 1] or keys
    return varying[0], rows


def ordered(values):
    return sorted(set(values), key=float)


def methods_of(rows):
    seen = []
    for r in rows:
        if r["method"] not in seen:
            seen.append(r["method"])
    return seen


def cell(rows, size, key, value, method):
    for r in rows:
        if r["size"] == size and r[key] == value and r["method"] == method:
            return r
    return None


def f(x, digits=2):
    return f"{float(x):.{digits}f}" if x not in ("", None) else "-"


def first_loss(rows, key, size, method):
    """The first swept value at which any run lost separation."""
    for v in ordered(r[key] for r in rows):
        c = cell(rows, size, key, v, method)
        if c and int(c["runs_with_los"]) > 0:
            return v
    return "-"


def first_rise(rows, key, size, method):
    """The first swept value whose losses per run, less their 95 % half-width, exceed the
    undisturbed mean (the first value of the sweep)."""
    values = ordered(r[key] for r in rows)
    base = float(cell(rows, size, key, values[0], method)["los_events_mean"])
    for v in values[1:]:
        c = cell(rows, size, key, v, method)
        if float(c["los_events_mean"]) - float(c["los_events_ci95"] or 0) > base:
            return v
    return "-"


def sweep(folder):
    key, rows = load(folder)
    methods = methods_of(rows)
    sizes = ordered(r["size"] for r in rows)
    values = ordered(r[key] for r in rows)
    runs = rows[0]["runs"]
    out = [f"#### {NAMES.get(key, key)}: `--sweep {key}={','.join(values)}`", ""]
    out.append(
        f"Losses of separation per run (mean ± 95 % half-width), runs with a loss of {runs} "
        "in brackets."
    )
    out.append("")
    out.append(f"| UAVs | {key} | " + " | ".join(methods) + " |")
    out.append("|---:|---:|" + "---:|" * len(methods))
    for s in sizes:
        for v in values:
            cells = []
            for m in methods:
                c = cell(rows, s, key, v, m)
                cells.append(
                    f"{f(c['los_events_mean'])} ± {f(c['los_events_ci95'])} [{c['runs_with_los']}]"
                )
            out.append(f"| {s} | {v} | " + " | ".join(cells) + " |")
    out += ["", "Extra flight time per run (s, mean):", ""]
    out.append(f"| UAVs | {key} | " + " | ".join(methods) + " |")
    out.append("|---:|---:|" + "---:|" * len(methods))
    for s in sizes:
        for v in values:
            cells = [f(cell(rows, s, key, v, m)["extra_time_s_mean"], 0) for m in methods]
            out.append(f"| {s} | {v} | " + " | ".join(cells) + " |")
    out += ["", "First value with a loss of separation in any run (`-`: none up to the largest):", ""]
    out.append("| UAVs | " + " | ".join(methods) + " |")
    out.append("|---:|" + "---:|" * len(methods))
    for s in sizes:
        out.append(
            f"| {s} | " + " | ".join(first_loss(rows, key, s, m) for m in methods) + " |"
        )
    return "\n".join(out) + "\n"


def breaks(folders):
    loaded = [load(d) for d in folders]
    methods = [m for m in methods_of(loaded[0][1]) if m != "none"]
    sizes = ordered(r["size"] for r in loaded[0][1])
    out = []
    for title, rule in [
        ("first value with a loss of separation in any run", first_loss),
        (
            "first value whose losses per run rise above the undisturbed mean by more than "
            "their 95 % half-width",
            first_rise,
        ),
    ]:
        out.append(f"The {title} (per size, " + " / ".join(sizes) + " UAVs; `-`: none in the swept range):")
        out.append("")
        out.append("| method | " + " | ".join(NAMES.get(k, k) for k, _ in loaded) + " |")
        out.append("|---|" + "---|" * len(loaded))
        for m in methods:
            cells = [" / ".join(rule(rows, key, s, m) for s in sizes) for key, rows in loaded]
            out.append(f"| {m} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out)


def compare(key_title, off, on):
    key, a = load(off)
    _, b = load(on)
    methods = methods_of(b)
    sizes = ordered(r["size"] for r in a)
    values = ordered(r[key] for r in a)
    out = [f"{key_title}: losses of separation per run and extra time per run (s), without → with.", ""]
    out.append(f"| UAVs | {key} | " + " | ".join(f"{m} losses | {m} extra s" for m in methods) + " |")
    out.append("|---:|---:|" + "---:|---:|" * len(methods))
    for s in sizes:
        for v in values:
            cells = []
            for m in methods:
                x, y = cell(a, s, key, v, m), cell(b, s, key, v, m)
                cells.append(f"{f(x['los_events_mean'])} → {f(y['los_events_mean'])}")
                cells.append(f"{f(x['extra_time_s_mean'], 0)} → {f(y['extra_time_s_mean'], 0)}")
            out.append(f"| {s} | {v} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def main(argv):
    if len(argv) >= 2 and argv[0] == "sweep":
        print("\n".join(sweep(d) for d in argv[1:]))
    elif len(argv) >= 2 and argv[0] == "breaks":
        print(breaks(argv[1:]))
    elif len(argv) == 4 and argv[0] == "compare":
        print(compare(argv[1], argv[2], argv[3]))
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
