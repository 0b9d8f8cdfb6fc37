#!/usr/bin/env bash
# Compose test: builds the base image (docker/make-base-image.sh, where no
# registry is reachable) and the project image, runs the paper scenario with
# docker compose (plant, leader, 5 agents, monitor in separate containers on an
# internal network), and checks that the command's exit status is 0, that the
# monitor's report and results land on the host, and that the result equals
# the in-process engine's. Cleans up its containers and network, even on failure.
# Skips where no Docker engine answers.
# Usage: compose_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
if ! command -v docker >/dev/null || ! docker info >/dev/null 2>&1; then
  echo "SKIP: no Docker engine"
  echo "0 passed, 0 failed, 1 skipped"
  exit 0
fi
if docker compose version >/dev/null 2>&1; then
  compose=(docker compose)
elif command -v docker-compose >/dev/null; then
  compose=(docker-compose)
else
  echo "SKIP: neither 'docker compose' nor docker-compose"
  echo "0 passed, 0 failed, 1 skipped"
  exit 0
fi
tmp=$(mktemp -d /tmp/swarm-compose.XXXXXX)
project="swarmtest$$"
passes=0
fails=0
ok() { echo "PASS: $*"; passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
cleanup() {
  SWARM_RUN_DIR="$tmp/run" "${compose[@]}" -p "$project" -f "$src/docker/compose.yaml" down -v --remove-orphans >/dev/null 2>&1
  [ -n "${KEEP_TMP:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT

"$src/docker/make-base-image.sh" || { bad "base image"; echo "$passes passed, $fails failed"; exit 1; }
if docker build -q -f "$src/docker/Dockerfile" -t swarm:latest "$src" > "$tmp/build.log" 2>&1; then
  ok "image swarm:latest built ($(docker image inspect swarm:latest --format '{{.Size}}' | awk '{ printf "%.0f MB", $1 / 1e6 }'))"
else
  bad "docker build failed: $(tail -n 5 "$tmp/build.log")"
  echo "$passes passed, $fails failed"
  exit 1
fi
"$build/cli/swarm" sim "$src/scenarios/paper.pbtxt" --out "$tmp/sim" >/dev/null
mkdir -p "$tmp/run"
tx0=$(cat /sys/class/net/eth0/statistics/tx_packets 2>/dev/null || echo none)
SWARM_RUN_DIR="$tmp/run" timeout 600 "${compose[@]}" -p "$project" -f "$src/docker/compose.yaml" up \
  --exit-code-from monitor > "$tmp/up.log" 2>&1
rc=$?
tx1=$(cat /sys/class/net/eth0/statistics/tx_packets 2>/dev/null || echo none)
if [ $rc -eq 0 ]; then ok "compose up --exit-code-from monitor exited 0"; else bad "compose up exited $rc: $(tail -n 5 "$tmp/up.log")"; fi
for f in report.md summary.json timeseries.csv run.swlog fig4_trajectory_3d.png; do
  [ -s "$tmp/run/$f" ] || bad "the monitor's $f did not land on the host"
done
if cmp -s "$tmp/run/timeseries.csv" "$tmp/sim/timeseries.csv"; then
  ok "the containers' result equals the in-process engine's"
else
  bad "the containers' timeseries.csv differs from the in-process engine's"
fi
if [ "$tx0" = none ] || [ "$tx0" = "$tx1" ]; then
  ok "eth0 sent nothing while the containers ran ($tx0)"
else
  bad "eth0 tx_packets moved from $tx0 to $tx1 during compose up"
fi
published=$(docker ps -a --filter "label=com.docker.compose.project=$project" --format '{{.Ports}}' | tr -d '\n')
[ -z "$published" ] && ok "no container port is published to the host" || bad "published ports: $published"
echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
