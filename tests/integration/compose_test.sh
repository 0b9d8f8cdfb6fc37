#!/usr/bin/env bash
# Compose test: builds the base image (docker/make-base-image.sh, where no
# registry is reachable) and the project image, runs the paper scenario with
# docker compose (plant, leader, 5 agents, monitor in separate containers on an
# internal network), and checks that the command's exit status is 0, that the
# monitor's report and results land on the host, and that the result equals
# the in-process engine's, and that the discovery server stops on SIGTERM (exit
# 0, not killed after compose's 10 s). The same run under DDS-Security
# (docker/compose.secure.yaml, keys made on the host with `swarm keys`,
# unicast discovery between the services): exit 0, the engine's result, nothing
# out of eth0. Then, for the plant, the leader, agent 3
# and the monitor: its process killed with -9 mid-run makes `compose up` exit
# non-zero, with the monitor's last words (or compose's own line, for the
# monitor) naming it, and no complete outputs. Cleans up its containers and
# network, even on failure.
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
export SWARM_RUN_ID="compose-$$"
# shellcheck source=eth0_watch.sh
. "$(dirname "$0")/eth0_watch.sh"
cleanup() {
  eth0_watch_stop
  for p in $(docker ps -aq --filter "label=com.docker.compose.project=$project"); do docker rm -f "$p" >/dev/null 2>&1; done
  SWARM_KEYS="$tmp/keys" SWARM_RUN_DIR="$tmp/secure" "${compose[@]}" -p "$project"s -f "$src/docker/compose.yaml" \
    -f "$src/docker/compose.secure.yaml" down -v --remove-orphans >/dev/null 2>&1
  for pr in "$project" "$project"k; do
    SWARM_RUN_DIR="$tmp/run" "${compose[@]}" -p "$pr" -f "$src/docker/compose.yaml" down -v --remove-orphans >/dev/null 2>&1
  done
  [ -n "${KEEP_TMP:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT

"$src/docker/make-base-image.sh" || { bad "base image"; echo "$passes passed, $fails failed"; exit 1; }
# Without link-time optimisation: the image builds in less time, and its
# binaries compute the same results (checked below against the engine).
if docker build -q --build-arg SWARM_LTO=OFF -f "$src/docker/Dockerfile" -t swarm:latest "$src" > "$tmp/build.log" 2>&1; then
  ok "image swarm:latest built ($(docker image inspect swarm:latest --format '{{.Size}}' | awk '{ printf "%.0f MB", $1 / 1e6 }'))"
else
  bad "docker build failed: $(tail -n 5 "$tmp/build.log")"
  echo "$passes passed, $fails failed"
  exit 1
fi
"$build/cli/swarm" sim "$src/scenarios/paper.pbtxt" --out "$tmp/sim" >/dev/null
mkdir -p "$tmp/run"
eth0_watch_start
SWARM_RUN_DIR="$tmp/run" timeout 600 "${compose[@]}" -p "$project" -f "$src/docker/compose.yaml" up \
  --exit-code-from monitor > "$tmp/up.log" 2>&1
rc=$?
sent=$(eth0_watch_count) what=$(eth0_watch_what)
eth0_watch_stop
if [ $rc -eq 0 ]; then ok "compose up --exit-code-from monitor exited 0"; else bad "compose up exited $rc: $(tail -n 5 "$tmp/up.log")"; fi
for f in report.md summary.json timeseries.csv run.swlog fig4_trajectory_3d.png; do
  [ -s "$tmp/run/$f" ] || bad "the monitor's $f did not land on the host"
done
if cmp -s "$tmp/run/timeseries.csv" "$tmp/sim/timeseries.csv"; then
  ok "the containers' result equals the in-process engine's"
else
  bad "the containers' timeseries.csv differs from the in-process engine's"
fi
if [ "$sent" = none ] || [ "$sent" = 0 ]; then
  ok "no packet left by eth0 while the containers ran ($what)"
else
  bad "$sent $what during compose up"
fi
published=$(docker ps -a --filter "label=com.docker.compose.project=$project" --format '{{.Ports}}' | tr -d '\n')
[ -z "$published" ] && ok "no container port is published to the host" || bad "published ports: $published"
disc=$("${compose[@]}" -p "$project" -f "$src/docker/compose.yaml" ps -q discovery 2>/dev/null)
disc_rc=$(docker inspect -f '{{.State.ExitCode}}' "$disc" 2>/dev/null)
if [ "$disc_rc" = 0 ]; then
  ok "the discovery server stopped on compose's SIGTERM (exit 0)"
else
  bad "the discovery server's exit code is '$disc_rc' (137: it ignored SIGTERM and was killed)"
fi
SWARM_RUN_DIR="$tmp/run" "${compose[@]}" -p "$project" -f "$src/docker/compose.yaml" down -v --remove-orphans >/dev/null 2>&1

# DDS-Security: the keys of this run, made on the host (as a user would), and
# both compose files.
secure_files=(-f "$src/docker/compose.yaml" -f "$src/docker/compose.secure.yaml")
export SWARM_RUN_ID="compose-secure-$$"
mkdir -p "$tmp/secure"
if "$build/cli/swarm" keys "$src/scenarios/paper.pbtxt" --out "$tmp/keys" --run-id "$SWARM_RUN_ID" --domain 0 \
     > "$tmp/keys.log" 2>&1; then
  eth0_watch_start
  SWARM_KEYS="$tmp/keys" SWARM_RUN_DIR="$tmp/secure" timeout 600 "${compose[@]}" -p "$project"s "${secure_files[@]}" up \
    --exit-code-from monitor > "$tmp/secure-up.log" 2>&1
  rc=$?
  sent=$(eth0_watch_count) what=$(eth0_watch_what)
  eth0_watch_stop
  if [ $rc -eq 0 ] && cmp -s "$tmp/secure/timeseries.csv" "$tmp/sim/timeseries.csv"; then
    ok "compose under DDS-Security (compose.secure.yaml, swarm keys): exit 0, equal to the in-process engine"
  else
    bad "secure compose: exit $rc, equal: $(cmp -s "$tmp/secure/timeseries.csv" "$tmp/sim/timeseries.csv" && echo yes || echo no): $(grep -E 'failed:|exited with' "$tmp/secure-up.log" | tail -n 3)"
  fi
  started=$(grep -o "lockstep from step 0.*" "$tmp/secure-up.log" | head -n 1)
  if [[ $started == *"DDS swarm_unicast, DDS-Security identity 'plant'"* ]]; then
    ok "the secure run's plant ran with its identity: $started"
  else
    bad "the secure run's plant did not say it ran secure: '$started'"
  fi
  if [ "$sent" = none ] || [ "$sent" = 0 ]; then
    ok "no packet left by eth0 during the secure compose run ($what)"
  else
    bad "$sent $what during the secure compose run"
  fi
  SWARM_KEYS="$tmp/keys" SWARM_RUN_DIR="$tmp/secure" "${compose[@]}" -p "$project"s "${secure_files[@]}" down -v \
    --remove-orphans >/dev/null 2>&1
else
  bad "swarm keys failed: $(cat "$tmp/keys.log")"
fi

# kill -9 of one role's process (the container's main program, a child of the
# entrypoint) at t = 5 s of a 20 s scenario.
mkdir -p "$tmp/scen"
sed 's/horizon_s: 100/horizon_s: 20/' "$src/scenarios/paper.pbtxt" > "$tmp/scen/p20.pbtxt"
kp="${project}k"
for role in plant leader agent3 monitor; do
  run_dir="$tmp/k-$role"
  mkdir -p "$run_dir"
  export SWARM_RUN_ID="compose-$role-$$"
  SWARM_RUN_DIR="$run_dir" SWARM_SCENARIOS="$tmp/scen" SWARM_SCENARIO=p20.pbtxt timeout 300 \
    "${compose[@]}" -p "$kp" -f "$src/docker/compose.yaml" up --exit-code-from monitor > "$tmp/k-$role.log" 2>&1 &
  up=$!
  mon=""
  for _ in $(seq 1 600); do
    mon=$(SWARM_RUN_DIR="$run_dir" "${compose[@]}" -p "$kp" -f "$src/docker/compose.yaml" ps -q monitor 2>/dev/null)
    [ -n "$mon" ] && docker logs "$mon" 2>&1 | grep -q "t =    5" && break
    sleep 0.2
  done
  ctr=$(SWARM_RUN_DIR="$run_dir" "${compose[@]}" -p "$kp" -f "$src/docker/compose.yaml" ps -q "$role" 2>/dev/null)
  init=$(docker inspect -f '{{.State.Pid}}' "$ctr" 2>/dev/null)
  victim=$(pgrep -P "$init" -f swarm_ | head -n 1)
  if [ -n "$victim" ]; then kill -KILL "$victim"; fi
  wait "$up"
  rc=$?
  case $role in
    agent3) want="agent 3 is gone" ;;
    monitor) want="monitor.* exited with code 137" ;;
    *) want="the $role is gone" ;;
  esac
  if [ -n "$victim" ] && [ $rc -ne 0 ] && grep -qE "$want" "$tmp/k-$role.log" && [ ! -e "$run_dir/summary.json" ] &&
     [ ! -e "$run_dir/timeseries.csv" ]; then
    ok "compose, $role's process killed -9: 'compose up' exits $rc, naming it: $(grep -E "$want" "$tmp/k-$role.log" | tail -n 1 | cut -c1-150)"
  else
    bad "compose, $role killed -9 (pid '$victim'): exit $rc; $(grep -E 'failed:|exited with' "$tmp/k-$role.log" | tail -n 3)"
  fi
  SWARM_RUN_DIR="$run_dir" "${compose[@]}" -p "$kp" -f "$src/docker/compose.yaml" down -v --remove-orphans >/dev/null 2>&1
done
echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
