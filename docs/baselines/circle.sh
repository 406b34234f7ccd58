#!/bin/sh
# The circle family of docs/experiments.md `## Baselines`: N UAVs swap places across a circle of
# 1000 m (cacn::generate::circle), at 100 m (the generator's default, where the floor at 0 m
# binds) and at 650 m (the middle of the paper's 500-800 m band), every method, one run each.
# Run from the repository root with `cacn` on the PATH (or CACN=path/to/cacn).
set -e
CACN=${CACN:-cacn}
mkdir -p runs/circle
for alt in 100 650; do
  for n in 8 16 32; do
    $CACN generate circle --n $n --altitude-m $alt --out runs/circle/circle-n$n-z$alt.toml
    for m in contraction degree mvp mvp3d tcas orca none; do
      $CACN run runs/circle/circle-n$n-z$alt.toml --method $m --out runs/circle/n$n-z$alt/$m > /dev/null
    done
  done
done
