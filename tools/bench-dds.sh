#!/usr/bin/env bash
# DDS lockstep benchmark (docs/benchmarks.md): the paper scenario and generated
# scenarios with 20 and 50 vehicles (ring and random connected graphs), each as
# separate processes on this machine (loopback only). Prints, per run: wall time
# per simulated second, real-time factor, median / 99th-percentile / max step
# time (plant), peak memory per process (launcher, from wait4), and the CPU
# time the hypervisor stole from this VM during the run (/proc/stat "steal",
# share of both cores): on a shared host that, not the code, moves the figures.
# Each scenario runs once per agent-process layout: "n" is one process per
# agent (the default of swarm run), a number P spreads the controllers over P
# processes (swarm run --agents-per-process ceil(n/P)).
# Usage: [SWARM_BENCH_RUNS=R] [SWARM_BENCH_ONLY=NAME] tools/bench-dds.sh [HORIZON_S [LAYOUT...]]
#   HORIZON_S: of the generated scenarios, default 20; LAYOUT default: n 2;
#   R runs of each (default 1), one line each; NAME runs one scenario only:
#   paper, ring_20, random_20, ring_50 or random_50.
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
printf '%-16s %9s %7s %11s %9s %11s %10s %10s %12s %12s %8s\n' scenario vehicles "procs" "wall/sim s" "x real" "median us" "p99 us" "max us" "agent MiB" "plant MiB" "steal %"
echo "(procs: agent processes; every run also has a leader, a plant and a monitor)"
# Steal ticks and all ticks of every CPU so far (/proc/stat, first line).
cpu_ticks() { awk '/^cpu / { t = 0; for (i = 2; i <= NF; ++i) t += $i; print $9, t }' /proc/stat; }
count=0
run() {
  local name=$1 file=$2 layout=$3
  local n k procs
  n=$(grep -c '^vehicle' "$file" || true)
  if [ "$layout" = n ]; then k=1; else k=$(( (n + layout - 1) / layout )); fi
  procs=$(( (n + k - 1) / k ))
  name="$name-$procs"
  local s0 t0 s1 t1
  read -r s0 t0 < <(cpu_ticks)
  count=$((count + 1))
  local out="$work/$count-$name"
  "$swarm" run "$file" --agents-per-process "$k" --out "$out" > "$out.log" 2>&1 ||
    { local kept; kept=$(mktemp -d /tmp/swarm-bench-failed.XXXXXX); cp -r "$out" "$out.log" "$kept/" 2>/dev/null || true
      echo "$name: run failed (logs kept in $kept)"; tail -n 5 "$out.log"; return 0; }
  read -r s1 t1 < <(cpu_ticks)
  local plant="$out/logs/plant.log" res="$out/logs/resources.txt"
  local wall horizon_s
  wall=$(sed -n 's/.* steps in \([0-9.e+-]*\) s wall.*/\1/p' "$plant")
  horizon_s=$(awk -F, 'END { print $1 }' "$out/timeseries.csv")
  read -r median p99 max < <(sed -n 's/.*median \([0-9.e+-]*\) us, p99 \([0-9.e+-]*\) us, max \([0-9.e+-]*\) us.*/\1 \2 \3/p' "$plant")
  local agent_mib plant_mib
  agent_mib=$(sed -n 's/peak RSS agents: max \([0-9.]*\) MiB.*/\1/p' "$res")
  plant_mib=$(sed -n 's/peak RSS plant: \([0-9.]*\) MiB/\1/p' "$res")
  awk -v s="${name%-*}" -v n="$n" -v P="$procs" -v w="$wall" -v h="$horizon_s" -v m="$median" -v p="$p99" -v x="$max" -v a="$agent_mib" -v pl="$plant_mib" \
    -v st=$((s1 - s0)) -v tt=$((t1 - t0)) \
    'BEGIN { printf "%-16s %9d %7d %11.3f %9.1f %11.0f %10.0f %10.0f %12.1f %12.1f %8.1f\n", s, n, P, w / h, h / w, m, p, x, a, pl, (tt > 0 ? 100 * st / tt : 0) }'
}
runs=${SWARM_BENCH_RUNS:-1}
only=${SWARM_BENCH_ONLY:-}
case "$only" in
  "" | paper | ring_20 | random_20 | ring_50 | random_50) ;;
  *) echo "bench-dds.sh: SWARM_BENCH_ONLY='$only': expected paper, ring_20, random_20, ring_50 or random_50" >&2; exit 2 ;;
esac
if [ -z "$only" ] || [ "$only" = paper ]; then
  for layout in "${layouts[@]}"; do
    for _ in $(seq "$runs"); do run paper "$root/scenarios/paper.pbtxt" "$layout"; done
  done
fi
for n in 20 50; do
  for g in ring random; do
    [ -z "$only" ] || [ "$only" = "${g}_$n" ] || continue
    "$swarm" generate --vehicles "$n" --graph "$g" --seed 1 --horizon "$horizon" --out "$work/gen_${g}_$n.pbtxt"
    for layout in "${layouts[@]}"; do
      for _ in $(seq "$runs"); do run "${g}_$n" "$work/gen_${g}_$n.pbtxt" "$layout"; done
    done
  done
done
