#!/bin/bash
# Host monitor for benchmark runs (benches/README.md): prints every 10 s the share of the two
# vCPUs stolen by the hypervisor and the share busy in this VM. Usage: bash benches/stealmon.sh > log &
# every 10 s: UTC time, steal % and busy % of both vCPUs over the interval
prev=($(head -1 /proc/stat))
while :; do
  sleep 10
  cur=($(head -1 /proc/stat))
  tot=0; for i in 1 2 3 4 5 6 7 8; do tot=$((tot + cur[i] - prev[i])); done
  st=$((cur[8]-prev[8])); idle=$((cur[4]-prev[4]+cur[5]-prev[5]))
  echo "$(date -u +%H:%M:%S) steal% $((100*st/(tot>0?tot:1))) busy% $((100*(tot-idle-st)/(tot>0?tot:1)))"
  prev=("${cur[@]}")
done
