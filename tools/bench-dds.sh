#!/usr/bin/env bash
# DDS lockstep benchmark (docs/benchmarks.md): the paper scenario and generated
# scenarios with 20 and 50 vehicles (ring and random connected graphs), each as
# separate processes on this machine (loopback only). Prints, per run: wall time
# per simulated second, real-time factor, median / 99th-percentile / max step
# time (plant), and peak memory per process (launcher, from wait4).
# Each scenario runs once per agent-process layout: "n" is one process per
# agent (the default of swarm run), a number P spreads the controllers over P
# processes (swarm run --agents-per-process ceil(n/P)).
# Usage: tools/bench-dds.sh [HORIZON_S [LAYOUT...]]
#   HORIZON_S: of the generated scenarios, default 20; LAYOUT default: n 2
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
swarm="$root/build/cli/swarm"
[ -x "$swarm" ] || "$root/tools/build.sh"
horizon=${1:-20}
shift || true
layouts=("$@")
[ ${#layouts[@]} -gt 0 ] || layouts=(n 2)
work=$(mktemp -d /tmp/swarm-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
printf '%-16s %9s %7s %11s %9s %11s %10s %10s %12s %12s\n' scenario vehicles "procs" "wall/sim s" "x real" "median us" "p99 us" "max us" "agent MiB" "plant MiB"
echo "(procs: agent processes; every run also has a leader, a plant and a monitor)"
run() {
  local name=$1 file=$2 layout=$3
  local n k procs
  n=$(grep -c '^vehicle' "$file" || true)
  if [ "$layout" = n ]; then k=1; else k=$(( (n + layout - 1) / layout )); fi
  procs=$(( (n + k - 1) / k ))
  name="$name-$procs"
  "$swarm" run "$file" --agents-per-process "$k" --out "$work/$name" > "$work/$name.log" 2>&1 ||
    { echo "$name: run failed"; tail -n 5 "$work/$name.log"; return 0; }
  local plant="$work/$name/logs/plant.log" res="$work/$name/logs/resources.txt"
  local wall steps horizon_s
  wall=$(sed -n 's/.* steps in \([0-9.e+-]*\) s wall.*/\1/p' "$plant")
  horizon_s=$(awk -F, 'END { print $1 }' "$work/$name/timeseries.csv")
  read -r median p99 max < <(sed -n 's/.*median \([0-9.e+-]*\) us, p99 \([0-9.e+-]*\) us, max \([0-9.e+-]*\) us.*/\1 \2 \3/p' "$plant")
  local agent_mib plant_mib
  agent_mib=$(sed -n 's/peak RSS agents: max \([0-9.]*\) MiB.*/\1/p' "$res")
  plant_mib=$(sed -n 's/peak RSS plant: \([0-9.]*\) MiB/\1/p' "$res")
  awk -v s="${name%-*}" -v n="$n" -v P="$procs" -v w="$wall" -v h="$horizon_s" -v m="$median" -v p="$p99" -v x="$max" -v a="$agent_mib" -v pl="$plant_mib" \
    'BEGIN { printf "%-16s %9d %7d %11.3f %9.1f %11.0f %10.0f %10.0f %12.1f %12.1f\n", s, n, P, w / h, h / w, m, p, x, a, pl }'
}
for layout in "${layouts[@]}"; do run paper "$root/scenarios/paper.pbtxt" "$layout"; done
for n in 20 50; do
  for g in ring random; do
    "$swarm" generate --vehicles "$n" --graph "$g" --seed 1 --horizon "$horizon" --out "$work/gen_${g}_$n.pbtxt"
    for layout in "${layouts[@]}"; do run "${g}_$n" "$work/gen_${g}_$n.pbtxt" "$layout"; done
  done
done
