#!/usr/bin/env bash
# How much delay and loss does each controller tolerate? Runs the paper
# scenario in-process (swarm sim) over a grid of link latency and i.i.d. loss
# on every vehicle -> vehicle link (the leader's broadcast stays perfect), for
# LPF-SMC, SMC and PD, and writes OUT/sweep.csv and OUT/sweep.png (steady RMS
# error and TV(tau) against latency, one curve per loss). docs/results.md
# shows the figure and reads it.
# The age limit is the latency + 0.3 s, so that a late but flowing link is
# used rather than dropped.
# Usage: tools/sweep-network.sh [--out DIR] [--quick | --wide] [--jobs N]
#   default: latency 0-200 ms, loss 0-50% (6 x 6), 100 s each
#   --wide:  latency 0-4 s, loss 0-95%: where the coupling stops helping
#   --quick: 3 latencies x 3 losses x 3 controllers over 30 s (a smoke test)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
swarm="${SWARM_BIN_DIR:-$root/build}/cli/swarm"
out="$root/build/sweep-network"
quick=0
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    --wide) quick=2; shift ;;
    --jobs) jobs="$2"; shift 2 ;;
    *) echo "usage: $0 [--out DIR] [--quick] [--jobs N]" >&2; exit 2 ;;
  esac
done
[ -x "$swarm" ] || { echo "$0: $swarm not built (tools/build.sh)" >&2; exit 2; }
if [ $quick = 1 ]; then
  latencies="0 0.05 0.2"; losses="0 0.2 0.5"; horizon=30
elif [ $quick = 2 ]; then
  latencies="0 0.2 0.5 1 2 4"; losses="0 0.5 0.8 0.9 0.95"; horizon=100
else
  latencies="0 0.02 0.05 0.1 0.15 0.2"; losses="0 0.1 0.2 0.3 0.4 0.5"; horizon=100
fi
controllers="lpf_smc smc pd"
mkdir -p "$out"
work=$(mktemp -d /tmp/swarm-sweep.XXXXXX)
trap 'rm -rf "$work"' EXIT

# One case: a scenario file with the network block, swarm sim, one CSV row in
# its own file (cases run in parallel: rows written to one shared pipe could
# interleave). A run whose plant leaves its domain (the formation broke up) is
# a row too.
run_case() {
  local ctl=$1 lat=$2 loss=$3 dir="$work/$1-$2-$3"
  local file="$dir.pbtxt" row
  row=$(run_one "$ctl" "$lat" "$loss" "$dir" "$file")
  # Exactly one row of the header's 8 fields, or the case failed (exit 255 stops xargs).
  if [[ ! $row =~ ^$ctl,$lat,$loss,(ok,[^,]*,[^,]*,[^,]*,[0-9]+|diverged,,,,)$ ]]; then
    echo "sweep: case $ctl $lat $loss made no row ('$row'); its log ends:" >&2
    tail -n 5 "$dir.log" >&2
    exit 255
  fi
  printf '%s\n' "$row" > "$dir.row.tmp" && mv "$dir.row.tmp" "$dir.row"
}
run_one() {
  local ctl=$1 lat=$2 loss=$3 dir=$4 file=$5
  sed "s/horizon_s: 100/horizon_s: $horizon/" "$root/scenarios/paper.pbtxt" > "$file"
  if [ "$lat" != 0 ] || [ "$loss" != 0 ]; then
    printf 'network {\n  seed: 1\n  link { latency_s: %s loss: %s }\n  max_age_s: %s\n}\n' "$lat" "$loss" \
      "$(python3 -c "print($lat + 0.3)")" >> "$file"
  fi
  if "$swarm" sim "$file" --controller "$ctl" --out "$dir" > "$dir.log" 2>&1; then
    python3 - "$dir/summary.json" "$ctl" "$lat" "$loss" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = s["fleet"]
n = s.get("network", {})
num = lambda v: "" if v is None else "%.9g" % v  # null: no survivor had the figure (summary.json)
print("%s,%s,%s,ok,%s,%s,%s,%s" % (sys.argv[2], sys.argv[3], sys.argv[4], num(f["rms_e_steady_m"]),
      num(f["max_abs_e_tail_m"]), num(f["mean_tv_tau_per_s"]), n.get("edge_drops", 0)))
PY
  else
    echo "$ctl,$lat,$loss,diverged,,,,"
  fi
  rm -rf "$dir"
}
export -f run_case run_one
export work root swarm horizon

cases=()
for c in $controllers; do for l in $latencies; do for p in $losses; do cases+=("$c $l $p"); done; done; done
echo "sweep: ${#cases[@]} runs of $horizon s, $jobs at a time -> $out"
start=$(date +%s)
printf '%s\n' "${cases[@]}" | xargs -P "$jobs" -L 1 bash -c 'run_case "$0" "$1" "$2"'
rows=("$work"/*.row)
if [ "${#rows[@]}" != "${#cases[@]}" ] || [ ! -e "${rows[0]}" ]; then
  echo "$0: ${#cases[@]} cases ran but only $(ls "$work" | grep -c '\.row$') wrote their row" >&2
  exit 1
fi
{
  echo "controller,latency_s,loss,status,rms_e_steady_m,max_abs_e_tail_m,mean_tv_tau_per_s,edge_drops"
  cat "${rows[@]}" | sort -t, -k1,1 -k3,3g -k2,2g
} > "$out/sweep.csv.tmp"
mv "$out/sweep.csv.tmp" "$out/sweep.csv"
echo "sweep: done in $(( $(date +%s) - start )) s"

# The figure: per controller, RMS e (log) and TV(tau) against latency, a curve per loss.
{
  echo "set datafile separator ','"
  echo "set terminal pngcairo size 1400,800 font ',10'"
  echo "set output 'sweep.png'"
  echo "set multiplot layout 2,3 title 'Paper scenario over lossy, late links (every vehicle link; leader perfect)'"
  echo "set grid; set key top left; set logscale y; set format y '%g'"
  # One row of panels: column $1 of sweep.csv against latency, per controller.
  panels() {
    local column=$1 ylabel=$2 c p sep
    for c in $controllers; do
      echo "set title '$c' noenhanced; set xlabel 'latency [ms]'; set ylabel '$ylabel'"
      printf "plot"
      sep=""
      for p in $losses; do
        printf "%s 'sweep.csv' using (\$2*1000):(strcol(1) eq '%s' && \$3 == %s && strcol(4) eq 'ok' ? \$%s : NaN) with linespoints title 'loss %s'" "$sep" "$c" "$p" "$column" "$p"
        sep=","
      done
      echo
    done
  }
  panels 5 "RMS e, steady window [m]"
  panels 7 "TV(tau) [m/s^2/s]"
  echo "unset multiplot"
} > "$out/sweep.gp"
(cd "$out" && gnuplot sweep.gp)
column -s, -t "$out/sweep.csv"
echo "wrote $out/sweep.csv and $out/sweep.png"
