#!/usr/bin/env python3
"""Robust statistics of a `cacn batch` folder, for docs/experiments.md `## Baselines`.

Reads DIR/results.csv and prints, per UAV count and method, a markdown table of: the median
losses of separation per run, the runs with a UAV that never arrived, those UAVs in total, and
the mean extra flight time per arrived UAV. Deterministic: the same results.csv gives the same
table.

    python3 docs/baselines/robust.py runs/baselines
"""
import csv
import statistics
import sys
from collections import defaultdict

rows = list(csv.DictReader(open(f"{sys.argv[1]}/results.csv")))
methods = list(dict.fromkeys(r["method"] for r in rows))
sizes = list(dict.fromkeys(r["size"] for r in rows))
cell = defaultdict(list)
for r in rows:
    cell[(r["size"], r["method"])].append(r)


def fmt(x):
    # round(...) + 0.0 turns a negative zero (a sum of -0.0003 s rounding to -0.00) into 0
    return f"{round(x, 2) + 0.0:.2f}".rstrip("0").rstrip(".") if isinstance(x, float) else str(x)


for title, f in [
    ("Median losses of separation per run", lambda rs: statistics.median(int(r["los_events"]) for r in rs)),
    ("Runs with a UAV that never arrived (of the runs)", lambda rs: sum(int(r["arrived"]) < int(r["uav_count"]) for r in rs)),
    ("UAVs that never arrived, all runs", lambda rs: sum(int(r["uav_count"]) - int(r["arrived"]) for r in rs)),
    ("Extra flight time per arrived UAV (s)", lambda rs: sum(float(r["extra_time_s"]) for r in rs) / max(1, sum(int(r["arrived"]) for r in rs))),
]:
    print(f"#### {title}\n")
    print("| UAVs | " + " | ".join(methods) + " |")
    print("|---:|" + "---:|" * len(methods))
    for s in sizes:
        print(f"| {s} | " + " | ".join(fmt(f(cell[(s, m)])) for m in methods) + " |")
    print()
