#!/usr/bin/env bash
# DDS lockstep benchmark (docs/benchmarks.md): the paper scenario and generated
# scenarios of 20 to 1000 vehicles, each as separate processes on this machine
# (loopback only), and the in-process engine on the same scenarios. Prints, per
# run: the whole `swarm run`'s wall time (start-up, run, outputs and report)
# and its real-time factor, the lockstep loop's own factor and step times
# (plant), start-up (launch to the plant's first step), peak memory per process
# and in total (launcher, from wait4), and the CPU time the hypervisor stole
# from this VM during the run (/proc/stat "steal", share of both cores): on a
# shared host that, not the code, moves the figures.
# Layouts: "auto" (swarm run's default), "n" (one process per agent; up to
# 50 vehicles: with 100, 104 participants on one host did not all discover each other
# within the 60 s start-up), or a number P (the controllers spread over P processes).
# SWARM_BENCH_SECURITY="plain encrypt sign": also (or only) runs under DDS-Security
# (swarm run --secure / --secure=sign, docs/security.md), named NAME/enc and
# NAME/sign; key generation counts in the wall time and the start-up.
# Usage: [SWARM_BENCH_RUNS=R] [SWARM_BENCH_SIZES="5 20 ..."] [SWARM_BENCH_PLOT=FILE.png]
#        [SWARM_BENCH_SECURITY="plain encrypt sign"]
#        tools/bench-dds.sh [HORIZON_S [LAYOUT...]]
#   HORIZON_S: of the generated scenarios, default 20 (the paper's is 100 s);
#   LAYOUT default: auto n; R runs of each (default 1), one line each; sizes
#   default "5 20 50 100 200 500 1000" (5 is the paper scenario; 20-100 a ring
#   and a random connected graph, 200-1000 a grid formation with its 4 nearest
#   neighbours). SWARM_BENCH_PLOT: also draw wall time per simulated second
#   against vehicle count, log-log, per layout and for the in-process engine.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
swarm="$root/build/cli/swarm"
[ -x "$swarm" ] || "$root/tools/build.sh"
horizon=${1:-20}
shift || true
layouts=("$@")
[ ${#layouts[@]} -gt 0 ] || layouts=(auto n)
sizes=${SWARM_BENCH_SIZES:-5 20 50 100 200 500 1000}
runs=${SWARM_BENCH_RUNS:-1}
securities=${SWARM_BENCH_SECURITY:-plain}
work=$(mktemp -d /tmp/swarm-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
points="$work/points.dat"  # vehicles layout wall_per_sim_s
: > "$points"
printf '%-14s %6s %6s %9s %8s %8s %9s %9s %9s %9s %9s %8s\n' scenario vehicles procs "wall s" "x real" "loop x" "start s" "median us" "p99 us" "max MiB" "sum MiB" "steal %"
echo "(wall: the whole swarm run; loop: the plant's lockstep loop; start: launch to step 0; procs: agent processes)"
# Steal ticks and all ticks of every CPU so far (/proc/stat, first line).
cpu_ticks() { awk '/^cpu / { t = 0; for (i = 2; i <= NF; ++i) t += $i; print $9, t }' /proc/stat; }
count=0
run() {
  local name=$1 file=$2 layout=$3 security=${4:-plain}
  local n k secure=()
  case "$security" in
    plain) ;;
    encrypt) secure=(--secure=encrypt); name="$name/enc" ;;
    sign) secure=(--secure=sign); name="$name/sign" ;;
    *) echo "SWARM_BENCH_SECURITY: expected plain, encrypt or sign, got '$security'" >&2; exit 2 ;;
  esac
  n=$(grep -c '^vehicle' "$file" || true)
  case "$layout" in
    auto) k=auto ;;
    n) k=1; [ "$n" -le 50 ] || { printf '%-14s %6d %6s   (one process per agent: not beyond 50 vehicles, see docs/benchmarks.md)\n' "$name" "$n" n; return 0; } ;;
    *) k=$(( (n + layout - 1) / layout )) ;;
  esac
  local s0 t0 s1 t1
  read -r s0 t0 < <(cpu_ticks)
  count=$((count + 1))
  local out="$work/$count-${name//\//-}"
  local start_ns end_ns
  start_ns=$(date +%s%N)
  "$swarm" run "$file" --agents-per-process "$k" "${secure[@]}" --csv-every 10 --out "$out" > "$out.log" 2>&1 ||
    { local kept; kept=$(mktemp -d /tmp/swarm-bench-failed.XXXXXX); cp -r "$out" "$out.log" "$kept/" 2>/dev/null || true
      echo "$name ($n, $layout): run failed (logs kept in $kept)"; tail -n 3 "$out.log"; return 0; }
  end_ns=$(date +%s%N)
  read -r s1 t1 < <(cpu_ticks)
  local plant="$out/logs/plant.log" res="$out/logs/resources.txt"
  local loop_wall horizon_s procs first_step
  procs=$(ls "$out"/logs/agent*.log | wc -l)
  loop_wall=$(sed -n 's/.* steps in \([0-9.e+-]*\) s wall.*/\1/p' "$plant")
  horizon_s=$(awk -F, 'END { print $1 }' "$out/timeseries.csv")
  # Start-up: from launch to the plant's "running" (its first step follows at once).
  first_step=$(python3 - "$plant" "$start_ns" <<'EOF'
import datetime, re, sys
start = int(sys.argv[2]) / 1e9
for line in open(sys.argv[1]):
    m = re.match(r'(\S+)Z info plant: (lockstep|real time) from step 0', line)
    if m:
        t = datetime.datetime.strptime(m.group(1), "%Y-%m-%dT%H:%M:%S.%f").replace(tzinfo=datetime.timezone.utc).timestamp()
        print(f"{t - start:.2f}")
        break
else:
    print("nan")
EOF
)
  read -r median p99 < <(sed -n 's/.*median \([0-9.e+-]*\) us, p99 \([0-9.e+-]*\) us.*/\1 \2/p' "$plant")
  local max_mib sum_mib
  read -r max_mib sum_mib < <(awk '/peak RSS/ { for (i = 1; i <= NF; ++i) if ($i == "MiB" || $i == "MiB,") { v = $(i - 1); } }
      /peak RSS agents: max/ { m = $5; mean = $8; cnt = $11; s += mean * cnt; if (m > mx) mx = m; next }
      /peak RSS/ { s += $4; if ($4 > mx) mx = $4 } END { printf "%.1f %.1f\n", mx, s }' "$res")
  awk -v s="$name" -v n="$n" -v P="$procs" -v w="$(( (end_ns - start_ns) / 1000000 ))" -v lw="$loop_wall" -v h="$horizon_s" \
    -v fs="$first_step" -v m="$median" -v p="$p99" -v mx="$max_mib" -v sm="$sum_mib" -v st=$((s1 - s0)) -v tt=$((t1 - t0)) \
    'BEGIN { printf "%-14s %6d %6d %9.2f %8.1f %8.1f %9s %9.0f %9.0f %9.1f %9.1f %8.1f\n", s, n, P, w / 1000, h / (w / 1000), h / lw, fs, m, p, mx, sm, (tt > 0 ? 100 * st / tt : 0) }'
  if [ "$security" = plain ]; then
    echo "$n $layout $(awk -v w="$(( (end_ns - start_ns) / 1000000 ))" -v h="$horizon_s" 'BEGIN { print w / 1000 / h }')" >> "$points"
  fi
}
# The in-process engine on the same scenario: wall time of `swarm sim`
# (outputs included) and UAV-RK4-steps per second.
sim() {
  local name=$1 file=$2 n steps t0 t1 h
  n=$(grep -c '^vehicle' "$file" || true)
  t0=$(date +%s%N)
  "$swarm" sim "$file" --csv-every 10 --out "$work/sim-$name" > /dev/null
  t1=$(date +%s%N)
  h=$(awk -F, 'END { print $1 }' "$work/sim-$name/timeseries.csv")
  awk -v s="$name" -v n="$n" -v w="$(( (t1 - t0) / 1000000 ))" -v h="$h" \
    'BEGIN { printf "%-14s %6d %6s %9.2f %8.1f   in-process engine: %.2f M UAV-RK4-steps/s (outputs included)\n", s, n, "-", w / 1000, h / (w / 1000), n * h / 0.001 / (w / 1000) / 1e6 }'
  echo "$n engine $(awk -v w="$(( (t1 - t0) / 1000000 ))" -v h="$h" 'BEGIN { print w / 1000 / h }')" >> "$points"
}
for n in $sizes; do
  if [ "$n" = 5 ]; then
    files=("paper:$root/scenarios/paper.pbtxt")
  elif [ "$n" -le 100 ]; then
    "$swarm" generate --vehicles "$n" --graph ring --horizon "$horizon" --out "$work/ring_$n.pbtxt" 2>/dev/null
    "$swarm" generate --vehicles "$n" --graph random --seed 1 --horizon "$horizon" --out "$work/random_$n.pbtxt" 2>/dev/null
    files=("ring_$n:$work/ring_$n.pbtxt" "random_$n:$work/random_$n.pbtxt")
  else
    "$swarm" generate --vehicles "$n" --formation grid --graph knn --horizon "$horizon" --out "$work/knn_$n.pbtxt" 2>/dev/null
    files=("knn_$n:$work/knn_$n.pbtxt")
  fi
  for entry in "${files[@]}"; do
    name=${entry%%:*} file=${entry#*:}
    sim "$name" "$file"
    for layout in "${layouts[@]}"; do
      for security in $securities; do
        for _ in $(seq "$runs"); do run "$name" "$file" "$layout" "$security"; done
      done
    done
  done
done
if [ -n "${SWARM_BENCH_PLOT:-}" ]; then
  for l in engine auto n; do awk -v l="$l" '$2 == l { print $1, $3 }' "$points" > "$work/points_$l.dat"; done
  gnuplot <<EOF
set terminal pngcairo size 900,600 font ',10'
set output '${SWARM_BENCH_PLOT}'
set logscale xy
set grid
set key top left
set xlabel 'vehicles'
set ylabel 'wall time per simulated second [s]'
set title 'Whole swarm run (start-up, run, outputs, report) and the in-process engine'
plot '$work/points_engine.dat' using 1:2 with linespoints lw 2 title 'in-process engine (swarm sim)', \
     '$work/points_auto.dat' using 1:2 with linespoints lw 2 title 'DDS, default layout (auto)', \
     '$work/points_n.dat' using 1:2 with linespoints lw 2 title 'DDS, one process per agent', \
     1 with lines dt 2 lc black title 'real time'
EOF
  echo "plot: $SWARM_BENCH_PLOT"
fi
