#!/usr/bin/env bash
# tools/sweep-network.sh --quick: 27 in-process runs (3 latencies x 3 losses x
# LPF-SMC, SMC, PD over 30 s) make sweep.csv with every case, and sweep.png.
# Checks what the sweep must show whatever the numbers: every run completes,
# PD (whose output uses no neighbour data, Eq. 34) is the same in every case,
# and the lossless, latency-free LPF-SMC case equals a plain swarm sim; every
# row is whole (the cases run in parallel) and names a case of its own.
# Usage: sweep_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
tmp=$(mktemp -d /tmp/swarm-sweep-test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
if ! SWARM_BIN_DIR="$build" bash "$src/tools/sweep-network.sh" --quick --jobs 2 --out "$tmp" > "$tmp/log" 2>&1; then
  echo "FAIL: the sweep failed: $(tail -n 3 "$tmp/log")"; exit 1
fi
rows=$(($(wc -l < "$tmp/sweep.csv") - 1))
ok=$(grep -c ',ok,' "$tmp/sweep.csv")
# Every row holds the header's 8 fields, and the 27 rows are 27 different cases.
bad=$(awk -F, 'NF != 8' "$tmp/sweep.csv" | wc -l)
cases=$(tail -n +2 "$tmp/sweep.csv" | cut -d, -f1-3 | sort -u | wc -l)
pd=$(awk -F, '$1 == "pd" {print $5}' "$tmp/sweep.csv" | sort -u | wc -l)
sed 's/horizon_s: 100/horizon_s: 30/' "$src/scenarios/paper.pbtxt" > "$tmp/p30.pbtxt"
"$build/cli/swarm" sim "$tmp/p30.pbtxt" --out "$tmp/plain" > /dev/null
plain=$(python3 -c "import json; print('%.9g' % json.load(open('$tmp/plain/summary.json'))['fleet']['rms_e_steady_m'])")
swept=$(awk -F, '$1 == "lpf_smc" && $2 == "0" && $3 == "0" {print $5}' "$tmp/sweep.csv")
if [ "$rows" = 27 ] && [ "$ok" = 27 ] && [ "$bad" = 0 ] && [ "$cases" = 27 ] && [ "$pd" = 1 ] && [ "$plain" = "$swept" ] && [ -s "$tmp/sweep.png" ]; then
  echo "PASS: 27 cases, all complete; PD the same in all; the perfect case equals swarm sim ($plain m); sweep.png"
else
  echo "FAIL: rows $rows, ok $ok, rows not of 8 fields $bad, distinct cases $cases, distinct PD results $pd, plain $plain vs swept $swept"; cat "$tmp/sweep.csv"; exit 1
fi
