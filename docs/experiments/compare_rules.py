#!/usr/bin/env python3
"""Two rules of the covering loop on the same scenarios, paired run by run: per method and UAV
count, runs with a loss of each (Wilson 95 %), worst separation of each, and the mean
difference (alert - open) of manoeuvres and extra time per run with a 95 % t-interval.
Usage: compare_rules.py PREFIX SEEDS, with batch folders PREFIX-open-S and PREFIX-alert-S for
each seed S of the comma-separated SEEDS (`cacn batch ... --seed S --eligible open|alert`).
Prints Markdown rows."""
import csv, sys, math, glob, collections
def load(pattern):
    rows = {}
    for d in sorted(glob.glob(pattern)):
        for r in csv.DictReader(open(d + '/results.csv')):
            rows[(d.split('-')[-1], r['size'], r['run'], r['method'])] = r
    return rows
def wilson(k, n, z=1.96):
    p = k/n; d = 1+z*z/n; c = p+z*z/(2*n); h = z*math.sqrt(p*(1-p)/n+z*z/(4*n*n)); return (c-h)/d, (c+h)/d
def tint(xs):
    n = len(xs); m = sum(xs)/n; sd = math.sqrt(sum((x-m)**2 for x in xs)/(n-1)); h = 1.96*sd/math.sqrt(n); return m, m-h, m+h
prefix = sys.argv[1]; seeds = sys.argv[2].split(',')
A = {k: v for k, v in load(f'{prefix}-alert-*').items() if k[0] in seeds}
O = {k: v for k, v in load(f'{prefix}-open-*').items() if k[0] in seeds}
cells = collections.defaultdict(list)
for k in A:
    if k in O: cells[(k[3], k[1])].append((O[k], A[k]))
for (m, s), pairs in sorted(cells.items()):
    n = len(pairs)
    ko = sum(int(o['los_events']) > 0 for o, a in pairs); ka = sum(int(a['los_events']) > 0 for o, a in pairs)
    wo = min(float(o['min_separation_m']) for o, a in pairs); wa = min(float(a['min_separation_m']) for o, a in pairs)
    dm = tint([float(a['maneuvers']) - float(o['maneuvers']) for o, a in pairs])
    dt = tint([float(a['extra_time_s']) - float(o['extra_time_s']) for o, a in pairs])
    lo_o, hi_o = wilson(ko, n); lo_a, hi_a = wilson(ka, n)
    print(f"| {m} | {s} | {n} | {ko} ({100*lo_o:.1f}-{100*hi_o:.1f} %) / {ka} ({100*lo_a:.1f}-{100*hi_a:.1f} %) | {wo:.1f} / {wa:.1f} | {dm[0]:+.2f} [{dm[1]:+.2f}, {dm[2]:+.2f}] | {dt[0]:+.2f} [{dt[1]:+.2f}, {dt[2]:+.2f}] |")
