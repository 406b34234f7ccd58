#!/bin/bash
# The robustness batches of docs/robustness.md: one swept key each, every method, then the
# same sweeps with the resolvers hardened (--harden), and the tables (tables.py).
#   CACN: the cacn binary (default: cacn on PATH); RUNS: runs per size (default 10);
#   THREADS: worker threads (default: one per core); $1: the folder for the batches (default .).
set -euo pipefail
B=${CACN:-cacn}
R=${RUNS:-10}
OUT=${1:-.}
T=${THREADS:+--threads $THREADS}
M=contraction,degree,random,none,tcas,mvp,orca
common="--sizes 24,36,48 --runs $R --seed 1 $T"
noise="--sweep position_noise_m=0,2,5,10,20"
latency="--sweep latency_s=0,0.5,1,2,4"
delay="--sweep command_delay_s=0,1,2,5,10"
# What each method does with the disturbed picture and vehicles, the picture taken as exact.
$B batch $common --methods $M $noise --out "$OUT/noise"
$B batch $common --methods $M $latency --out "$OUT/latency"
$B batch $common --methods $M $delay --out "$OUT/delay"
$B batch $common --methods $M --sweep dropout_prob=0,0.1,0.3,0.5 --sweep stale_after_s=5 --out "$OUT/dropout"
$B batch $common --methods $M --sweep gust_mps=0,1,2,4 --out "$OUT/gust"
# The same scenarios and draws, every method allowing for what the picture declares.
H=contraction,tcas,mvp,orca
$B batch $common --methods $H $noise --harden buffer --out "$OUT/noise-buffer"
$B batch $common --methods $H $latency --harden extrapolate --out "$OUT/latency-extrapolate"
$B batch $common --methods $H $delay --harden lead --out "$OUT/delay-lead"
# The tables of docs/robustness.md.
P="python3 $(cd "$(dirname "$0")" && pwd)/tables.py"
cd "$OUT"
$P breaks noise latency delay dropout gust
$P sweep noise latency delay dropout gust
$P compare "Command delay (s), --harden lead" delay delay-lead
$P compare "Latency (s), --harden extrapolate" latency latency-extrapolate
$P compare "Position noise σ (m), --harden buffer" noise noise-buffer
$P breaks noise-buffer latency-extrapolate delay-lead
