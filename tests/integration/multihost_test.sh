#!/usr/bin/env bash
# Multi-host test: the paper scenario with its processes spread over three
# "hosts", network namespaces made here (veth pairs into a bridge inside a
# fourth, switch namespace, 10.77.<n>.0/24, no route out), each with its own
# /dev/shm so DDS must cross the network:
#   host 1: plant, leader, monitor (and the discovery server); host 2: agents 1-2;
#   host 3: agents 3-5.
# Checks, each against the in-process engine:
#   1. multicast discovery on the hosts' interface: identical result;
#   2. Fast DDS discovery server (fastdds-tools): identical result;
#   2a. the same with agents 3-5 as one process on host 3 (swarm_agent --id 3-5);
#   1a. unicast discovery (swarm_unicast, SWARM_DDS_PEERS, no multicast): identical;
#   2b. DDS-Security (docs/security.md) with unicast discovery: keys made once
#      with `swarm keys`, every process given --security: identical result, and
#      a participant without keys on host 2 for the whole run matches nothing and
#      receives nothing. A start-up that fails (every process stops at its
#      start-up limit, naming what it waited for: Fast DDS 2.9.1 leaves a
#      handshake unfinished in about one secure start in ten across hosts,
#      docs/known-issues.md) is started once more, as the docs tell a user to,
#      and the PASS line says so; any other failure, or two, fails.
#      MULTIHOST_SECURE=0 skips the case; MULTIHOST_SECURE_PROFILE=swarm_multicast
#      (or swarm_discovery_server) tries another discovery;
#   3. 20% random packet loss on host 3's link (nftables, numgen): lockstep
#      still identical, and how much slower;
#   4. the same loss in real-time mode: completes, late/missed commands reported;
#   5. host 3's link cut mid-run: the run ends with an error naming vehicles 3-5,
#      and no process is left;
#   6. kill -9 of the plant, the leader and the monitor on host 1: every other
#      process, on every host, exits 1 naming the killed one; no outputs.
# Needs root, iproute2 (ip netns) and nftables; says SKIP otherwise.
# Usage: multihost_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null || ! command -v nft >/dev/null || ! command -v unshare >/dev/null; then
  echo "SKIP: multi-host test needs root, ip, nft and unshare"
  echo "0 passed, 0 failed, 1 skipped"
  exit 0
fi
tag="sw$$"
net="10.77.$(( $$ % 200 + 20 ))"
tmp=$(mktemp -d /tmp/swarm-mh.XXXXXX)
fails=0
passes=0
pids=()
ok() { echo "PASS: $*"; passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
# Start of a process's log line: its time and level (engine/cmdline/log.h), for grep -E.
L='^([0-9]{4}-[0-9-]+T[0-9:.]+Z [a-z]+ )?'
# shellcheck source=tests/integration/netns_hosts.sh
. "$src/tests/integration/netns_hosts.sh"
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  netns_cleanup 3
  [ -n "${KEEP_TMP:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT

# The hosts: network namespaces with their own /dev/shm (netns_hosts.sh).
netns_hosts 3 || { bad "cannot create network namespaces"; echo "0 passed, 1 failed"; exit 1; }

scenario="$src/scenarios/paper.pbtxt"
sed 's/horizon_s: 100/horizon_s: 20/' "$scenario" > "$tmp/p20.pbtxt"
"$build/cli/swarm" sim "$scenario" --out "$tmp/sim" >/dev/null
"$build/cli/swarm" sim "$tmp/p20.pbtxt" --out "$tmp/sim20" >/dev/null

# run NAME SCENARIO PROFILE [extra options...]: start every process on its host, wait.
run() {
  local name=$1 scen=$2 profile=$3; shift 3
  local out="$tmp/$name" envs=()
  mkdir -p "$out/logs"
  local layout=()
  [ -n "${GROUPED:-}" ] && layout=(--layout 3-5)  # every process is told the groups
  [ -n "${SECURE:-}" ] && layout+=(--security "$SECURE")  # the key folder every host was given
  local common=(--run-id "${RUN_ID:-mh-$name-$$}" --domain 7 --step-timeout 8 --startup-timeout 60 "${layout[@]}" "$@" "$scen")
  envs_for() {
    echo "SWARM_DDS_PROFILE=$profile SWARM_DDS_INTERFACE=$net.$1 SWARM_DDS_DISCOVERY_SERVER=$net.1:11811 SWARM_DDS_PEERS=$net.1,$net.2,$net.3"
  }
  local started=()
  if [ "$profile" = swarm_discovery_server ]; then
    on h1 fast-discovery-server -i 0 -l "$net.1" -p 11811 > "$out/logs/server.log" 2>&1 &
    server=$!
    pids+=("$server")
    sleep 0.5
  fi
  on h1 $(envs_for 1) "$build/monitor/swarm_monitor" --out "$out" "${common[@]}" > "$out/logs/monitor.log" 2>&1 & started+=($!)
  on h1 $(envs_for 1) "$build/plant/swarm_plant" "${common[@]}" > "$out/logs/plant.log" 2>&1 & started+=($!)
  on h1 $(envs_for 1) "$build/leader/swarm_leader" "${common[@]}" > "$out/logs/leader.log" 2>&1 & started+=($!)
  # GROUPED=1: agents 3-5 as one process on host 3.
  local ids="1 2 3 4 5"
  [ -n "${GROUPED:-}" ] && ids="1 2 3-5"
  for i in $ids; do
    local host=h2
    [ "${i%-*}" -ge 3 ] && host=h3
    on $host $(envs_for ${host#h}) "$build/agents/swarm_agent" --id $i "${common[@]}" > "$out/logs/agent$i.log" 2>&1 &
    started+=($!)
  done
  pids+=("${started[@]}")
  if [ -n "${CUT_AFTER:-}" ]; then
    for _ in $(seq 1 600); do grep -q "t =   $CUT_AFTER" "$out/logs/monitor.log" 2>/dev/null && break; sleep 0.1; done
    ip -n "$tag-h3" link set eth0 down
  fi
  # KILL=0|1|2: kill -9 the monitor, the plant or the leader at t = 5 s.
  if [ -n "${KILL:-}" ]; then
    for _ in $(seq 1 600); do grep -q "t =    5" "$out/logs/monitor.log" 2>/dev/null && break; sleep 0.1; done
    kill -KILL "${started[$KILL]}"
  fi
  codes=""
  for p in "${started[@]}"; do
    wait "$p"
    codes="$codes $?"
  done
  if [ "$profile" = swarm_discovery_server ]; then kill -TERM "$server" 2>/dev/null; wait "$server" 2>/dev/null; fi
  echo "$codes"
}

same_as() {  # same_as RUN REFERENCE
  cmp -s "$tmp/$1/timeseries.csv" "$tmp/$2/timeseries.csv"
}
wall() { sed -n 's/.* steps in \([0-9.]*\) s wall.*/\1/p' "$tmp/$1/logs/plant.log"; }

# ONLY=name runs a single case (debugging).
want() { [ -z "${ONLY:-}" ] || [ "$ONLY" = "$1" ]; }

# expect_identical NAME CODES WANT_CODES WHAT: PASS if every process exited as
# WANT_CODES says and NAME's result is the in-process engine's, FAIL saying why.
expect_identical() {
  local name=$1 codes=$2 want_codes=$3 what=$4
  if [ "$codes" = "$want_codes" ] && same_as "$name" sim; then
    ok "$what: identical to the in-process engine ($(wall "$name") s wall)"
  else
    bad "$what: exit codes$codes; identical: $(same_as "$name" sim && echo yes || echo no); plant: $(tail -n 2 "$tmp/$name/logs/plant.log")$(unexpected_exits "$name" "$codes" "$want_codes")"
  fi
}
# The last lines of the log of each process that did not exit as wanted
# (monitor plant leader agent1 ... in the order of `run`'s codes).
unexpected_exits() {
  local name=$1 codes=($2) want=($3) roles=(monitor plant leader agent1 agent2 agent3 agent4 agent5) k
  for k in "${!codes[@]}"; do
    [ "${codes[$k]}" = "${want[$k]:-}" ] && continue
    local log="$tmp/$name/logs/${roles[$k]}.log"
    [ -f "$log" ] || log=$(ls "$tmp/$name/logs/"agent3*.log 2>/dev/null | head -n 1)
    printf '\n  %s exited %s; its log ends: %s' "${roles[$k]}" "${codes[$k]}" "$(tail -n 4 "$log" 2>/dev/null | cut -c1-300 | tr '\n' ' ')"
  done
}
all8=" 0 0 0 0 0 0 0 0"

# 1. Multicast discovery.
if want multicast; then
  expect_identical multicast "$(run multicast "$scenario" swarm_multicast)" "$all8" "multicast discovery across 3 hosts"
fi

# 1a. Unicast discovery (no multicast at all): each process is given the hosts' addresses.
if want unicast; then
  expect_identical unicast "$(run unicast "$scenario" swarm_unicast)" "$all8" \
    "unicast discovery across 3 hosts (SWARM_DDS_PEERS)"
fi

# 2. Discovery server.
if want server; then
  expect_identical server "$(run server "$scenario" swarm_discovery_server)" "$all8" "discovery server across 3 hosts"
fi

# 2a. Several controllers in one process on a host: the same result.
if want grouped; then
  expect_identical grouped "$(GROUPED=1 run grouped "$scenario" swarm_discovery_server)" " 0 0 0 0 0 0" \
    "agents 3-5 as one process on host 3"
fi

# 2b. Secure: one key folder made for the run (as a user would copy it to
#     every machine), and an outsider without keys on host 2.
if [ "${MULTIHOST_SECURE:-1}" != 0 ] && want secure; then
  sec_id="mh-secure-$$"
  if "$build/cli/swarm" keys "$scenario" --out "$tmp/keys" --run-id "$sec_id" --domain 7 > "$tmp/keys.log" 2>&1; then
    sec_profile=${MULTIHOST_SECURE_PROFILE:-swarm_unicast}
    on h2 SWARM_DDS_PROFILE=$sec_profile SWARM_DDS_INTERFACE=$net.2 SWARM_DDS_PEERS=$net.1,$net.2,$net.3 \
      SWARM_DDS_DISCOVERY_SERVER=$net.1:11811 \
      "$build/tests/dds/rogue_publisher" probe 7 "$sec_id" 12 \
      > "$tmp/probe.log" 2>&1 &
    probe=$!
    pids+=("$probe")
    codes=$(SECURE="$tmp/keys" RUN_ID="$sec_id" run secure "$scenario" "$sec_profile")
    wait "$probe"; probe_rc=$?
    name=secure again=""
    # A start-up that never completed: every process out with 1, one of them
    # (and the others relaying it) at its start-up limit. Started once more,
    # with a new run id and keys, as docs/security.md tells a user.
    if [ "$codes" = " 1 1 1 1 1 1 1 1" ] && grep -q "timed out after 60 s waiting for" "$tmp/secure/logs/"*.log &&
       "$build/cli/swarm" keys "$scenario" --out "$tmp/keys2" --run-id "$sec_id-2" --domain 7 > "$tmp/keys.log" 2>&1; then
      again=" (on a second start: the first stopped at start-up, $(grep -ho "[a-z0-9 ]*: timed out after 60 s waiting for [^;(]*" "$tmp/secure/logs/"*.log | sed 's/^ *//; s/ *$//' | sort -u | head -n 2 | paste -sd ';' -))"
      name=secure2
      codes=$(SECURE="$tmp/keys2" RUN_ID="$sec_id-2" run secure2 "$scenario" "$sec_profile")
    fi
    expect_identical "$name" "$codes" "$all8" "DDS-Security across 3 hosts ($sec_profile, swarm keys, --security)$again"
    if [ "$probe_rc" -eq 0 ]; then
      ok "an outsider without keys on host 2 during the secure run: $(tail -n 1 "$tmp/probe.log")"
    else
      bad "an outsider without keys on host 2 got in (exit $probe_rc): $(tail -n 1 "$tmp/probe.log")"
    fi
  else
    bad "swarm keys failed: $(cat "$tmp/keys.log")"
  fi
fi

# 3-4. 20% random packet loss on host 3's link, both directions.
if want loss; then
  codes=$(run clean20 "$tmp/p20.pbtxt" swarm_multicast)   # reference wall time, no loss
  ip netns exec "$tag-h3" nft -f - <<NFT
table inet swarm_loss {
  chain in { type filter hook input priority 0; policy accept; iifname "eth0" numgen random mod 100 < 20 counter drop; }
  chain out { type filter hook output priority 0; policy accept; oifname "eth0" numgen random mod 100 < 20 counter drop; }
}
NFT
  codes_loss=$(run loss "$tmp/p20.pbtxt" swarm_multicast)
  drops=$(ip netns exec "$tag-h3" nft list table inet swarm_loss | grep -o 'packets [0-9]*' | awk '{ s += $2 } END { print s + 0 }')
  if [ "$codes_loss" = " 0 0 0 0 0 0 0 0" ] && same_as loss sim20 && [ "$drops" -gt 0 ]; then
    ok "20% packet loss on host 3, lockstep: identical to the engine, $(wall loss) s wall for 20 s simulated (no loss: $(wall clean20) s; $drops packets dropped)"
  else
    bad "20% loss lockstep: exit codes$codes_loss; identical: $(same_as loss sim20 && echo yes || echo no); $(tail -n 1 "$tmp/loss/logs/plant.log")"
  fi
  codes=$(run loss_rt "$tmp/p20.pbtxt" swarm_multicast --realtime=1)
  late=$(sed -n 's/.*late commands \([0-9]*\), missed commands \([0-9]*\).*/\1 late, \2 missed/p' "$tmp/loss_rt/logs/plant.log")
  # The monitor (first) exits 3 when the run is degraded (late or missed
  # commands), else 0; summary.json says which.
  health=$(jq -r .health.status "$tmp/loss_rt/summary.json" 2>/dev/null)
  want_codes=" 0 0 0 0 0 0 0 0"
  [ "$health" = degraded ] && want_codes=" 3 0 0 0 0 0 0 0"
  if [ "$codes" = "$want_codes" ] && [ -n "$late" ] && [ -n "$health" ] && grep -q '"mode": "dds-realtime"' "$tmp/loss_rt/summary.json"; then
    ok "20% packet loss on host 3, real time: completed, plant reports $late commands; health $health (monitor exit ${codes:1:1})"
  else
    bad "20% loss real time: exit codes$codes; plant: $(tail -n 1 "$tmp/loss_rt/logs/plant.log")"
  fi
  ip netns exec "$tag-h3" nft delete table inet swarm_loss
fi

# 5a. (before 5, which leaves host 3 cut off) kill -9 of a process on host 1: the others, on every host, name it.
if want kill; then
  k=0
  for role in monitor plant leader; do
    codes=$(KILL=$k run "kill-$role" "$tmp/p20.pbtxt" swarm_discovery_server)
    unnamed=""
    for f in monitor plant leader agent1 agent2 agent3 agent4 agent5; do
      [ $f = $role ] && continue
      grep -qE "${L}swarm_[a-z]+: failed: .*the $role is gone" "$tmp/kill-$role/logs/$f.log" || unnamed="$unnamed $f"
    done
    want_codes=$(echo " 1 1 1 1 1 1 1 1" | awk -v k=$k '{ $(k + 1) = "137"; print " " $0 }')
    if [ "$codes" = "$want_codes" ] && [ -z "$unnamed" ] && [ ! -e "$tmp/kill-$role/summary.json" ]; then
      ok "across hosts, $role killed -9: every other process exits 1 naming the $role (exit codes$codes)"
    else
      said=""
      for f in $unnamed; do said="$said; $f: $(grep -E "${L}swarm_[a-z]+: failed: " "$tmp/kill-$role/logs/$f.log" | tail -n 1)"; done
      bad "across hosts, $role killed -9: exit codes$codes (want$want_codes); not naming it:$unnamed$said"
    fi
    k=$((k + 1))
  done
fi

# 5. Cut host 3's link at t = 5 s.
if want cut; then
  codes=$(CUT_AFTER=5 run cut "$scenario" swarm_multicast)
  reason=$(grep -h "gone\|failed\|no command" "$tmp/cut/logs/plant.log" | tail -n 1)
  left=""
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
  if echo "$codes" | grep -qv ' 0 0 0 0 0 0 0 0' && echo "$reason" | grep -qE "vehicles 3-5 are gone|agent 3, agent 4, agent 5 are gone" &&
     [ -z "$left" ]; then
    ok "link of host 3 cut: every process stopped (exit codes$codes); plant: $reason"
  else
    bad "link cut: exit codes$codes; plant: $reason; left:$left"
  fi
fi

for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
sleep 0.5
left=""
for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
[ -z "$left" ] && ok "no process of the test left" || bad "processes left:$left"
echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
