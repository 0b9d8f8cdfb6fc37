#!/usr/bin/env bash
# Integration test of DDS-Security (docs/security.md), on the paper scenario.
# Usage: security_test.sh BUILD_DIR SOURCE_DIR
#   1. `swarm run --secure` (payloads encrypted, default layout): exit 0,
#      timeseries.csv equal to the in-process engine within 1e-9; the key
#      folder is 0700 and its files 0600;
#   2. a participant without keys, and one with keys of another CA, on the
#      secure run's domain and partition for the whole run: neither matches
#      anything nor receives a sample, and the run stays healthy and equal to
#      the engine; the same probe without keys does match a plain run (so the
#      probe can see what it is meant to see);
#   2f. a flooding participant (rogue_publisher flood) on every topic of a
#      plain run of one process per agent, for the whole run, as fast as it
#      can: out-of-range, NaN, wrong-id, full-bound and replayed samples, a
#      forged clock and other runs' statuses, and NaN commands and holds for
#      the step the plant waits on while agent 2 is frozen for 1.5 s (longer
#      than any grace a timing rule could give). The run completes equal to the
#      engine bit for bit, says it is degraded (exit 3), and summary.json
#      counts rejections of every kind; against a --secure=sign run of one
#      process per agent the same flood never matches, and that run is
#      healthy (exit 0) and equal to the engine within 1e-9;
#   3. processes started by hand with `swarm keys`: a plant whose permissions
#      were tampered with is refused at start (exit 1, DDS-Security named); an
#      agent process whose grant lacks a topic its group needs (keys made for
#      another layout) is denied that topic and says so (exit 1);
#   4. `swarm keys` bad input: an existing folder, a bad --protection, a CA
#      key without its certificate: exit 2, nothing written;
#   5. eth0 sent no DDS packet.
set -u
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
swarm="$build/cli/swarm"
rogue="$build/tests/dds/rogue_publisher"
tmp=$(mktemp -d /tmp/swarm-sec.XXXXXX)
fails=0
passes=0
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  eth0_watch_stop
  rm -rf "$tmp"
}
trap cleanup EXIT
ok() { echo "PASS: $*"; passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
# shellcheck source=eth0_watch.sh
. "$(dirname "$0")/eth0_watch.sh"
# shellcheck source=csv_differs.sh
. "$(dirname "$0")/csv_differs.sh"
scenario="$src/scenarios/paper.pbtxt"
eth0_watch_start
"$swarm" sim "$scenario" --out "$tmp/sim" >/dev/null || bad "swarm sim failed"

# 1. Secure runs equal the engine.
for variant in "encrypt auto"; do  # sign, one process per agent: the secure flood below
  read -r prot k <<< "$variant"
  out="$tmp/run_$prot"
  if "$swarm" run "$scenario" --secure="$prot" --agents-per-process "$k" --out "$out" > "$out.log" 2>&1; then
    result=$(differs "$tmp/sim/timeseries.csv" "$out/timeseries.csv")
    rows=$(wc -l < "$out/timeseries.csv")
    if [ -z "$result" ] && [ "$rows" -eq 10002 ]; then
      ok "swarm run --secure=$prot (agents per process: $k): exit 0, equal to the engine within 1e-9 ($rows lines; $(sed -n 's/.*done in \([0-9.]*\) s wall.*/\1 s wall/p' "$out.log"))"
    else
      bad "--secure=$prot differs from the engine: $result ($rows lines)"
    fi
  else
    bad "swarm run --secure=$prot failed: $(tail -n 3 "$out.log")"
  fi
done
keys="$tmp/run_encrypt/keys"
modes=$(stat -c '%a' "$keys" "$keys"/* 2>/dev/null | sort | uniq -c | tr -s ' ' | tr '\n' ';')
nfiles=$(find "$keys" -type f | wc -l)
if [ "$(stat -c '%a' "$keys")" = 700 ] && [ -z "$(find "$keys" -type f ! -perm 600)" ] && [ "$nfiles" -eq 14 ] &&
   ! grep -l "PRIVATE KEY" "$keys"/ca.* >/dev/null 2>&1; then
  ok "key folder: 0700, $nfiles files all 0600 (CA, governance, plant, leader, monitor, agent-1), no CA key ($modes)"
else
  bad "key folder modes or contents: $modes, $nfiles files; $(ls "$keys")"
fi
if grep -q "O=swarm,CN=agent-1" "$keys/agent-1.permissions.p7s" && grep -q "<data_protection_kind>ENCRYPT" "$keys/governance.p7s"; then
  ok "governance: payloads ENCRYPT for --secure"
else
  bad "governance protection kind is not what was asked for"
fi

# 2. Outsiders never get in. The probes join before the run starts and stay
#    for all of it (a lockstep run of the paper takes about 2 s here).
domain=$(( 100 + $$ % 50 ))
run_id="sec-$$"
"$swarm" keys "$scenario" --out "$tmp/foreign" > "$tmp/foreign.log" 2>&1 || bad "swarm keys failed: $(cat "$tmp/foreign.log")"
"$rogue" probe $domain "$run_id" 8 > "$tmp/probe_plain.log" 2>&1 &
p1=$!
"$rogue" probe $domain "$run_id" 8 "$tmp/foreign" plant > "$tmp/probe_foreign.log" 2>&1 &
p2=$!
pids+=("$p1" "$p2")
sleep 1
"$swarm" run "$scenario" --secure --domain $domain --run-id "$run_id" --out "$tmp/guarded" > "$tmp/guarded.log" 2>&1
rc=$?
wait "$p1"; rc1=$?
wait "$p2"; rc2=$?
result=$(differs "$tmp/sim/timeseries.csv" "$tmp/guarded/timeseries.csv" 2>&1)
if [ $rc -eq 0 ] && [ -z "$result" ] && grep -q '"status": "ok"' "$tmp/guarded/summary.json"; then
  ok "secure run with two outsiders on its domain and partition: exit 0, healthy, equal to the engine"
else
  bad "secure run with outsiders: exit $rc, $result; $(tail -n 2 "$tmp/guarded.log")"
fi
if [ $rc1 -eq 0 ]; then ok "a participant without keys: $(cat "$tmp/probe_plain.log")"; else bad "a participant without keys got in (exit $rc1): $(tail -n 1 "$tmp/probe_plain.log")"; fi
if [ $rc2 -eq 0 ]; then ok "a participant of another CA: $(tail -n 1 "$tmp/probe_foreign.log")"; else bad "a participant of another CA got in (exit $rc2): $(tail -n 1 "$tmp/probe_foreign.log")"; fi
# The control: the same probe sees a plain run.
sed 's/horizon_s: 100/horizon_s: 20/' "$scenario" > "$tmp/short.pbtxt"
"$rogue" probe $domain "$run_id-plain" 6 > "$tmp/probe_control.log" 2>&1 &
p3=$!
pids+=("$p3")
sleep 1
"$swarm" run "$tmp/short.pbtxt" --domain $domain --run-id "$run_id-plain" --out "$tmp/plain" > "$tmp/plain.log" 2>&1
wait "$p3"; rc3=$?
if [ $rc3 -eq 3 ]; then ok "control: the same probe matches a plain run ($(cat "$tmp/probe_control.log"))"; else bad "control probe saw nothing of a plain run (exit $rc3): $(cat "$tmp/probe_control.log")"; fi

# 2f. The flood.
flood_domain=$(( 100 + ($$ + 25) % 50 ))
# SWARM_DDS_TRACE: Fast DDS's warnings go to the logs, so that a regenerated
# shared-memory port (below) is seen.
SWARM_DDS_TRACE=1 "$swarm" run "$scenario" --agents-per-process 1 --domain $flood_domain --run-id "flood-$$" --out "$tmp/flooded" > "$tmp/flooded.log" 2>&1 &
launcher=$!
pids+=("$launcher")
"$rogue" flood $flood_domain "flood-$$" 300 > "$tmp/flood.log" 2>&1 &
flooder=$!
pids+=("$flooder")
# Meanwhile agent 2 freezes for 1.5 s (less than the 3 s after which a silent
# process is named gone): the plant then waits on its command while the flood
# sends NaN commands and holds for that very step. None may answer for it,
# however late the real one comes (a 1 s grace once let one: the result
# changed under a flood on a loaded CI host).
frozen=""
for _ in $(seq 1 100); do
  sleep 0.1
  frozen=$(pgrep -P "$launcher" -f 'swarm_agent --id 2 ')
  [ -n "$frozen" ] && grep -q "lockstep from step 0" "$tmp/flooded/logs/plant.log" 2>/dev/null && break
done
sleep 2
if [ -n "$frozen" ] && kill -STOP "$frozen" 2>/dev/null; then
  sleep 1.5
  kill -CONT "$frozen"
else
  frozen=""
fi
wait "$launcher"; rc=$?
# The flooder ends when it sees the run's last step; a run that failed would
# leave it flooding for all of its 300 s.
for _ in $(seq 1 100); do kill -0 "$flooder" 2>/dev/null || break; sleep 0.1; done
kill "$flooder" 2>/dev/null
wait "$flooder"; flood_rc=$?
# A port of the frozen agent marked broken by the others and regenerated by
# Fast DDS (its health check was 1 s): under the flood that once left agent 2
# deaf to its neighbours (CI, 2026-12-25). The profiles give 30 s.
regenerated=$(grep -l -E "SHM Port [0-9]+ failure|SHM Listener on port [0-9]+ failure|NOT Healthy" "$tmp"/flooded/logs/*.log 2>/dev/null | xargs -r -n1 basename | tr '\n' ' ')
j() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['health'][sys.argv[2]])" "$tmp/flooded/summary.json" "$1" 2>/dev/null; }
counts=""
missing=""
for field in plant_rejected_commands plant_late_commands agents_rejected_samples monitor_rejected_samples telemetry_batches_rejected \
             fleet_rejected leader_rejected_samples status_samples_rejected; do
  v=$(j $field)
  counts="$counts $field=$v"
  [ "${v:-0}" -gt 0 ] 2>/dev/null || missing="$missing $field"
done
sent=$(sed -n 's/.*flood: \([0-9]*\) samples written.*/\1/p' "$tmp/flood.log")
if [ -n "$frozen" ] && [ $rc -eq 3 ] && [ $flood_rc -eq 0 ] && cmp -s "$tmp/sim/timeseries.csv" "$tmp/flooded/timeseries.csv" && [ -z "$missing" ] &&
   [ "${sent:-0}" -gt 10000 ] && [ -z "$regenerated" ] && grep -q '"status": "degraded"' "$tmp/flooded/summary.json"; then
  ok "flooded plain run, agent 2 frozen 1.5 s in it: exit 3 (degraded), identical to the engine, no shared-memory port regenerated; $(cut -d: -f2 "$tmp/flood.log" | cut -d, -f1-2); counted:$counts"
else
  bad "flooded plain run: agent 2 frozen: ${frozen:-no (not found)}, exit $rc, flood exit $flood_rc ($(cat "$tmp/flood.log")), identical: $(cmp -s "$tmp/sim/timeseries.csv" "$tmp/flooded/timeseries.csv" && echo yes || echo no), shared-memory port regenerated in: ${regenerated:-none}, not counted:$missing;$counts; $(grep -E '^swarm run:' "$tmp/flooded.log" | tail -n 3 | cut -c1-300)"
  # The processes' own last words (the folder goes with $tmp): what each
  # waited for when the run stopped (a stall at step 0 was seen once, 2026-12-24).
  for f in "$tmp"/flooded/logs/*.log; do
    echo "--- $(basename "$f"), last lines:"
    grep -a -v 'RTPS_' "$f" | tail -n 6 | cut -c1-300
    grep -a 'RTPS_TRANSPORT_SHM' "$f" | tail -n 3 | cut -c1-300
  done
fi
"$swarm" run "$scenario" --secure=sign --agents-per-process 1 --domain $flood_domain --run-id "sflood-$$" --out "$tmp/sflooded" > "$tmp/sflooded.log" 2>&1 &
launcher=$!
pids+=("$launcher")
"$rogue" flood $flood_domain "sflood-$$" 30 > "$tmp/sflood.log" 2>&1
flood_rc=$?
wait "$launcher"; rc=$?
if [ $rc -eq 0 ] && [ $flood_rc -eq 1 ] && grep -q "0 matches" "$tmp/sflood.log" && [ -z "$(differs "$tmp/sim/timeseries.csv" "$tmp/sflooded/timeseries.csv")" ] &&
   grep -q '"status": "ok"' "$tmp/sflooded/summary.json" && grep -q "<metadata_protection_kind>SIGN" "$tmp/sflooded/keys/governance.p7s" &&
   grep -q "<data_protection_kind>NONE" "$tmp/sflooded/keys/governance.p7s"; then
  ok "the same flood against a --secure=sign run of one process per agent (submessages, with their payloads, signed): it never matched ($(cut -d: -f2 "$tmp/sflood.log" | cut -c1-90)); the run is healthy (exit 0) and equal to the engine within 1e-9 ($(sed -n 's/.*done in \([0-9.]*\) s wall.*/\1 s wall/p' "$tmp/sflooded.log"))"
else
  bad "flood against a secure run: run exit $rc, flood exit $flood_rc ($(cat "$tmp/sflood.log")); $(tail -n 1 "$tmp/sflooded.log")"
fi

# 3. By hand: tampered permissions, and a grant that lacks a topic.
hand="$tmp/hand_keys"
"$swarm" keys "$scenario" --out "$hand" --domain $domain --run-id hand-$$ > "$tmp/hand_keys.log" 2>&1 || bad "swarm keys (by hand) failed: $(cat "$tmp/hand_keys.log")"
sed -i 's#<topic>swarm/clock</topic>#<topic>*</topic>#' "$hand/plant.permissions.p7s"
timeout 30 "$build/plant/swarm_plant" --run-id hand-$$ --domain $domain --security "$hand" --startup-timeout 5 "$scenario" > "$tmp/plant_tampered.log" 2>&1
rc=$?
if [ $rc -eq 1 ] && grep -q "DDS-Security identity 'plant'" "$tmp/plant_tampered.log"; then
  ok "tampered permissions: the plant is refused at start, exit 1 ($(grep -o "create_participant.*failed" "$tmp/plant_tampered.log" | head -n 1))"
else
  bad "tampered permissions: plant exit $rc: $(tail -n 2 "$tmp/plant_tampered.log")"
fi
# Keys for one process per vehicle, an agent process for 1-3: agent-1's grant
# has no swarm/errors/1/4 (vehicles 2-4 and 3-5 are neighbours).
timeout 30 "$build/agents/swarm_agent" --id 1-3 --layout 1-3/4-5 --run-id hand-$$ --domain $domain --security "$hand" \
  --startup-timeout 5 "$scenario" 2>&1 | sed 's/\x1b\[[0-9;]*m//g' > "$tmp/agent_denied.log"
rc=${PIPESTATUS[0]}
if [ $rc -eq 1 ] && grep -q "swarm/errors/1/4.*denied by the permissions of identity 'agent-1'" "$tmp/agent_denied.log"; then
  ok "an agent process is denied a topic its grant lacks: exit 1 ($(grep -o "create_datawriter.*" "$tmp/agent_denied.log" | head -n 1 | cut -c1-160))"
else
  bad "agent with a narrower grant: exit $rc: $(tail -n 2 "$tmp/agent_denied.log")"
fi

# 4. swarm keys: bad input is exit 2 and writes nothing.
"$swarm" keys "$scenario" --out "$hand" > "$tmp/k1.log" 2>&1; r1=$?
"$swarm" keys "$scenario" --out "$tmp/k2" --protection none > "$tmp/k2.log" 2>&1; r2=$?
"$swarm" keys "$scenario" --out "$tmp/k3" --ca-key "$hand/plant.key.pem" > "$tmp/k3.log" 2>&1; r3=$?
if [ $r1 -eq 2 ] && [ $r2 -eq 2 ] && [ $r3 -eq 2 ] && [ ! -e "$tmp/k2" ] && [ ! -e "$tmp/k3" ] &&
   grep -q "exists already" "$tmp/k1.log" && grep -q "expected 'encrypt' or 'sign'" "$tmp/k2.log" &&
   [ -z "$(ls -a "$tmp" | grep '\.tmp-')" ]; then
  ok "swarm keys: an existing folder, --protection none, a CA key alone: exit 2, nothing written"
else
  bad "swarm keys bad input: exits $r1 $r2 $r3: $(cat "$tmp/k1.log" "$tmp/k2.log" "$tmp/k3.log")"
fi

# 5. Nothing left the machine.
sent=$(eth0_watch_count)
if [ "$sent" = 0 ]; then ok "eth0: no DDS packet sent ($eth0_watch_mode)"; else bad "eth0: $sent DDS packets sent"; fi
echo "security integration: $passes passed, $fails failed"
[ $fails -eq 0 ]
