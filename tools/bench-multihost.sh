#!/usr/bin/env bash
# Many vehicles across hosts (docs/benchmarks.md): N vehicles (a grid
# formation, 4 nearest neighbours, HORIZON s) split over HOSTS agent hosts,
# each host's controllers in one agent process, with the plant, the leader,
# the monitor and Fast DDS's discovery server on one more host. The hosts are
# network namespaces joined by a bridge, each with its own /dev/shm, with no
# route out (as tests/integration/multihost_test.sh, which runs the short
# version: 5 vehicles, agents 3-5 as one process on host 3). Prints the whole
# run's wall time, the lockstep loop's real-time factor and whether the result
# equals the in-process engine bit for bit.
# Usage (root): tools/bench-multihost.sh [N [HOSTS [HORIZON_S]]]   default 1000 2 10
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build"
n=${1:-1000}
hosts=${2:-2}
horizon=${3:-10}
[ "$(id -u)" -eq 0 ] || { echo "bench-multihost.sh: needs root (network namespaces)" >&2; exit 2; }
[ -x "$build/cli/swarm" ] || "$root/tools/build.sh"
tag="bm$$"
net="10.78.$(( $$ % 200 + 20 ))"
tmp=$(mktemp -d /tmp/swarm-bm.XXXXXX)
pids=()
# shellcheck source=tests/integration/netns_hosts.sh
. "$root/tests/integration/netns_hosts.sh"
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  netns_cleanup $((hosts + 1))
  [ -n "${KEEP_TMP:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT
# Host 1: the plant, the leader, the monitor and the discovery server; hosts 2..: agents.
netns_hosts $((hosts + 1)) || { echo "bench-multihost.sh: cannot create network namespaces" >&2; exit 1; }
"$build/cli/swarm" generate --vehicles "$n" --formation grid --graph knn --horizon "$horizon" --out "$tmp/s.pbtxt" 2>/dev/null
"$build/cli/swarm" sim "$tmp/s.pbtxt" --csv-every 10 --out "$tmp/sim" > /dev/null
per=$(( (n + hosts - 1) / hosts ))
layout="chunks:$per"
id=$("$build/cli/swarm" run-id)
envs() {
  echo "SWARM_RUN_ID=$id SWARM_LAYOUT=$layout SWARM_DDS_PROFILE=swarm_discovery_server SWARM_DDS_INTERFACE=$net.$1 SWARM_DDS_DISCOVERY_SERVER=$net.1:11811"
}
mkdir -p "$tmp/run/logs"
on h1 fast-discovery-server -i 0 -l "$net.1" -p 11811 > "$tmp/run/logs/server.log" 2>&1 &
server=$!
pids+=("$server")
sleep 0.5
start=$(date +%s%N)
started=()
on h1 $(envs 1) "$build/monitor/swarm_monitor" --domain 7 --csv-every 10 --out "$tmp/run" "$tmp/s.pbtxt" > "$tmp/run/logs/monitor.log" 2>&1 & started+=($!)
on h1 $(envs 1) "$build/plant/swarm_plant" --domain 7 "$tmp/s.pbtxt" > "$tmp/run/logs/plant.log" 2>&1 & started+=($!)
on h1 $(envs 1) "$build/leader/swarm_leader" --domain 7 "$tmp/s.pbtxt" > "$tmp/run/logs/leader.log" 2>&1 & started+=($!)
for k in $(seq 1 "$hosts"); do
  first=$(( (k - 1) * per + 1 )) last=$(( k * per < n ? k * per : n ))
  on "h$((k + 1))" $(envs $((k + 1))) "$build/agents/swarm_agent" --domain 7 --id "$first-$last" "$tmp/s.pbtxt" \
    > "$tmp/run/logs/agents$first-$last.log" 2>&1 & started+=($!)
done
pids+=("${started[@]}")
codes=""
for p in "${started[@]}"; do wait "$p"; codes="$codes $?"; done
end=$(date +%s%N)
kill -TERM "$server" 2>/dev/null; wait "$server" 2>/dev/null
loop=$(sed -n 's/.*(\([0-9.]*\)x real time).*/\1/p' "$tmp/run/logs/plant.log")
same=no
cmp -s "$tmp/sim/timeseries.csv" "$tmp/run/timeseries.csv" && same=yes
echo "$n vehicles on $hosts agent hosts (+1 for plant, leader, monitor, discovery server), ${horizon} s: exit codes$codes," \
  "whole run $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", (b - a) / 1e9 }') s, loop ${loop:-?}x real time," \
  "timeseries.csv identical to swarm sim: $same"
case "$codes" in *[1-9]*) [ -n "${KEEP_TMP:-}" ] || { for f in "$tmp"/run/logs/*.log; do echo "== $f"; tail -n 3 "$f"; done; }; exit 1 ;; esac
[ "$same" = yes ]
