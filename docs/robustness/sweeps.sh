#!/bin/bash
# The robustness batches of docs/robustness.md, one swept key each.
B=${CACN:-cacn}
M=contraction,degree,random,none,tcas,mvp,orca
common="--sizes 24,36,48 --runs 10 --methods $M --seed 1 --threads 1"
$B batch $common --sweep position_noise_m=0,2,5,10,20 --out noise
$B batch $common --sweep latency_s=0,0.5,1,2,4 --out latency
$B batch $common --sweep dropout_prob=0,0.1,0.3,0.5 --sweep stale_after_s=5 --out dropout
$B batch $common --sweep gust_mps=0,1,2,4 --out gust
$B batch $common --sweep command_delay_s=0,1,2,5,10 --out delay
