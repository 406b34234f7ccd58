#!/bin/sh
# The tables of the circle family from the runs of circle.sh (needs jq). DEP is against `none`
# on the same scenario. Compute time is left out: a wall time, it differs on every execution.
for alt in 100 650; do
  echo "Altitude $alt m:"
  echo
  echo "| UAVs | method | LoS | min sep (m) | conflicts | DEP | manoeuvres | extra time (s) | extra path (m) | arrived |"
  echo "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"
  for n in 8 16 32; do
    none=$(jq .conflicts runs/circle/n$n-z$alt/none/summary.json)
    for m in contraction degree mvp mvp3d tcas orca none; do
      jq -r --arg n $n --arg m $m --argjson none $none '
        "| \($n) | \($m) | \(.los_events) | \(.min_separation_m*10|round/10) | \(.conflicts) | \(if $none > 0 then ((.conflicts/$none - 1)*100|round/100) else "-" end) | \(.maneuvers) | \(.extra_time_s|round) | \(.extra_path_m|round) | \(.arrived)/\(.uav_count) |"' \
        runs/circle/n$n-z$alt/$m/summary.json
    done
  done
  echo
done
