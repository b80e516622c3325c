#!/bin/bash
# What serving the live monitor costs a run (README, "Live monitor"): a flat AND of 300 PLACE
# leaves with 6 robots, N times each without the monitor, with it and no client, and with ten
# `curl -N .../events` clients connected before the start; prints each run's wall time as grove
# reports it and the medians. Needs curl.
#   cargo build --profile test && bash tests/monitor_support/serving_cost.sh [N] [GROVE]
set -u
N=${1:-40}
G=${2:-target/debug/grove}
T="(AND$(for i in $(seq 1 300); do printf ' (PLACE p%d)' "$i"; done))"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
took() { grep -o "took [0-9.]* ms" "$1" | awk '{print $2}'; }
for i in $(seq 1 "$N"); do
  "$G" run --task "$T" --robots 6 --json --monitor 127.0.0.1:0 --monitor-linger 0 \
    >/dev/null 2>"$out/none.err"
  echo "no-client $(took "$out/none.err")" >>"$out/times"
  port=$((21000 + i % 5000))
  "$G" run --task "$T" --robots 6 --json --monitor "127.0.0.1:$port" --monitor-wait 10 \
    --monitor-linger 0 >/dev/null 2>"$out/ten.err" &
  sleep 0.3
  for c in $(seq 1 10); do curl -s -N "http://127.0.0.1:$port/events" >"$out/client$c" & done
  wait
  echo "ten-clients $(took "$out/ten.err")" >>"$out/times"
  lines=$(grep -c '^data:' "$out/client10")
  [ "$lines" -gt 0 ] || echo "run $i: the tenth client got no lines" >&2
done
for k in no-client ten-clients; do
  grep "^$k " "$out/times" | awk '{print $2}' | sort -n |
    awk -v k="$k" '{a[NR]=$1} END {m=(NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2; printf "%s: median %.1f ms over %d runs\n", k, m, NR}'
done
