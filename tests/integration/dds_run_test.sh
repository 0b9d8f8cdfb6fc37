#!/usr/bin/env bash
# Integration test of the DDS system (issue: leader, plant, agents, monitor as
# separate processes). Usage: dds_run_test.sh BUILD_DIR SOURCE_DIR
# Checks, on the paper scenario:
#   1. `swarm run` completes (exit 0) and writes timeseries.csv and summary.json;
#   2. its timeseries.csv equals the in-process engine's within 1e-9 (every cell);
#   2a. the monitor writes report.md, PNG figures, run.swlog (reading back to the
#       same samples) and a summary showing the LPF-SMC's chattering >= 50x below
#       the unfiltered SMC's with |e| < 0.15 m over 80-100 s; swarm compare works;
#   2b. invalid samples from a rogue participant are rejected, counted, never used;
#   2d. `swarm export --mcap` of a sim and a DDS run reads back (independent reader);
#   3. each agent received error samples from exactly its graph neighbours;
#   3a. the same, and the same result, with several controllers per process;
#   4. a bad scenario makes every process exit 2 with a FILE:LINE message and write nothing;
#   5. killing agent 3 mid-run ends the run with an error naming it, leaving no process;
#   5a. the same without the launcher: the plant names vehicle 3 after --step-timeout;
#   5b. Ctrl-C (SIGINT) to `swarm run` stops every child;
#   5c. the leader can forward a real vehicle's state (non-virtual leader);
#   5d. a slow start-up (one agent 5 s late) is not taken for a stall;
#   6. a NaN command is rejected and counted by the plant and never flown
#      (as an agent's first command, the run fails at the step timeout, named);
#   7. real-time mode is paced by the wall clock, and at a pace the agents
#      cannot follow the run still completes, counting missed commands;
#   8. eth0 sent no packet during the DDS runs (loopback-only profile);
#   9. run integrity: two runs on one domain never mix (9a); a process with
#      another scenario is refused (9b); an agent frozen in lockstep longer
#      than the silence limit blames nobody on waking (9c0); a frozen agent in
#      real time makes the run degraded, exit 3 (9c), and one frozen longer
#      than its own step watchdog rejoins (9c1), and one frozen past the end says
#      on waking that the run is over by the clock (9c2); kill -9 of the plant, leader or monitor is
#      named, by the launcher and by hand (9d, 9e); SIGTERM is said (9f);
#      out-of-range input is exit 2 (9g); in real time a killed agent is a
#      lost vehicle, the run goes on degraded (9h), and with --restart-agents
#      a new agent process rejoins it (9i); a full disk fails the run,
#      naming the file and the cause, with no result left (9j);
#  10. imperfect networks and lost vehicles in lockstep (docs/network.md):
#      paper_lossy and paper_vehicle_loss over DDS equal the engine bit for
#      bit (timeseries, network figures, network.csv), with one agent per
#      process and with all five in one; the faults are logged as they happen;
#      Dryden turbulence (paper_turbulence) equals the engine bit for bit (10b),
#      as do noisy sensors (paper_sensors, 10d), actuator limits (10e) and
#      wind fixed in NED (10f),
#      and so does the implicit super-twisting controller (10c).
set -u
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
swarm="$build/cli/swarm"
tmp=$(mktemp -d /tmp/swarm-it.XXXXXX)
fails=0
passes=0
launched=()
cleanup() {
  for p in "${launched[@]}"; do kill -TERM "$p" 2>/dev/null; done
  eth0_watch_stop
  mountpoint -q "$tmp/full" 2>/dev/null && umount "$tmp/full"
  rm -rf "$tmp"
}
trap cleanup EXIT
ok() { echo "PASS: $*"; passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
# Start of a process's log line: its time and level (engine/cmdline/log.h), for grep -E.
L='^([0-9]{4}-[0-9-]+T[0-9:.]+Z [a-z]+ )?'
# shellcheck source=eth0_watch.sh
. "$(dirname "$0")/eth0_watch.sh"

scenario="$src/scenarios/paper.pbtxt"
sed 's/horizon_s: 100/horizon_s: 3/' "$scenario" > "$tmp/short.pbtxt"
eth0_watch_start

# 1-2. Complete run, equal to the in-process engine.
"$swarm" sim "$scenario" --out "$tmp/sim" >/dev/null || bad "swarm sim failed"
if "$swarm" run "$scenario" --agents-per-process 1 --out "$tmp/dds" > "$tmp/run.log" 2>&1; then
  ok "swarm run completed"
else
  bad "swarm run failed: $(tail -n 3 "$tmp/run.log")"
fi
if [ -f "$tmp/dds/timeseries.csv" ] && [ -f "$tmp/dds/summary.json" ]; then
  ok "run folder has timeseries.csv and summary.json"
else
  bad "run folder lacks timeseries.csv or summary.json"
fi
# shellcheck source=csv_differs.sh
. "$(dirname "$0")/csv_differs.sh"
if [ -f "$tmp/dds/timeseries.csv" ]; then
  result=$(differs "$tmp/sim/timeseries.csv" "$tmp/dds/timeseries.csv")
  rows=$(wc -l < "$tmp/dds/timeseries.csv")
  if [ -z "$result" ] && [ "$rows" -eq 10002 ]; then
    ok "DDS timeseries equals the in-process engine within 1e-9 ($rows lines)"
  else
    bad "DDS timeseries differs from the in-process engine: $result ($rows lines)"
  fi
fi

# 2a. The monitor's outputs (issue: monitor report): report, figures, log.
for f in report.md run.swlog summary.json timeseries.csv fig4_trajectory_3d.png fig4_trajectory_top.png \
         fig5_errors.png fig6_coupled_errors.png fig7_control.png fig7_control_steady.png sliding.png; do
  [ -s "$tmp/dds/$f" ] || bad "run folder lacks $f"
done
pngs_ok=1
for f in "$tmp"/dds/*.png; do
  size=$(stat -c %s "$f")
  magic=$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')
  # A PNG signature, and more than 20 kB: an empty 1100x800 plot is about 10 kB.
  if [ "$magic" != "89504e470d0a1a0a" ] || [ "$size" -lt 20000 ]; then pngs_ok=0; bad "$f: not a PNG of non-trivial size ($magic, $size bytes)"; fi
done
[ $pngs_ok = 1 ] && ok "figures are PNG images of non-trivial size ($(ls "$tmp"/dds/*.png | wc -l) files)"
rolling=$(($(wc -l < "$tmp/dds/chattering_rolling.csv") - 1))
if [ "$rolling" -eq 100 ]; then ok "chattering_rolling.csv has one row per simulated second (100)"; else bad "chattering_rolling.csv has $rolling rows, expected 100"; fi
if "$swarm" log "$tmp/dds/run.swlog" --csv > "$tmp/fromlog.csv" && cmp -s "$tmp/fromlog.csv" "$tmp/dds/timeseries.csv"; then
  ok "run.swlog reads back to exactly the samples of timeseries.csv ($("$swarm" log "$tmp/dds/run.swlog" | wc -l) records)"
else
  bad "run.swlog does not read back to timeseries.csv"
fi
# jq FILTER of a summary.json: jq_of FILE FILTER.
jq_of() { jq -r "$2" "$1" 2>/dev/null; }
json() { jq_of "$1" ".fleet.$2"; }
"$swarm" run "$src/scenarios/paper_smc.pbtxt" --agents-per-process 1 --out "$tmp/dds_smc" > "$tmp/smc.log" 2>&1 || bad "SMC run failed: $(tail -n 2 "$tmp/smc.log")"
tv_lpf=$(json "$tmp/dds/summary.json" mean_tv_tau_per_s)
tv_smc=$(json "$tmp/dds_smc/summary.json" mean_tv_tau_per_s)
emax=$(json "$tmp/dds/summary.json" max_abs_e_tail_m)
if awk -v a="$tv_lpf" -v b="$tv_smc" -v e="$emax" 'BEGIN { exit !(b >= 50 * a && e < 0.15) }'; then
  ok "DDS summaries: TV(tau) SMC $tv_smc >= 50 x LPF-SMC $tv_lpf; LPF-SMC max |e| over 80-100 s = $emax m < 0.15"
else
  bad "DDS summaries: TV(tau) LPF-SMC $tv_lpf, SMC $tv_smc, max |e| $emax"
fi
if "$swarm" compare --out "$tmp/cmp" "$tmp/dds" "$tmp/dds_smc" > /dev/null && grep -q "TV(tau)" "$tmp/cmp/compare.md" &&
   [ -s "$tmp/cmp/compare_control.png" ]; then
  ok "swarm compare wrote compare.md with the metrics table and overlays"
else
  bad "swarm compare failed"
fi

# 2c. summary.json (in-process and DDS) against docs/summary.schema.json, with
#     an independent validator (Debian's python3-jsonschema).
if /usr/bin/python3 -c 'import jsonschema' 2>/dev/null; then
  if schema_out=$(/usr/bin/python3 - "$src/docs/summary.schema.json" "$tmp/sim/summary.json" "$tmp/dds/summary.json" "$tmp/dds_smc/summary.json" 2>&1 <<'PY'
import json, sys, jsonschema
schema = json.load(open(sys.argv[1]))
jsonschema.Draft7Validator.check_schema(schema)
for path in sys.argv[2:]:
    jsonschema.validate(json.load(open(path)), schema)
# The schema is not vacuous: a summary without its fleet figures, or a
# DDS summary without health, is refused.
bad = json.load(open(sys.argv[3])); del bad["health"]
try:
    jsonschema.validate(bad, schema); sys.exit("a DDS summary without health passed")
except jsonschema.ValidationError:
    pass
PY
  ); then
    ok "summary.json of swarm sim and of two DDS runs valid against docs/summary.schema.json (python3-jsonschema)"
  else
    bad "summary.json does not match docs/summary.schema.json: $(echo "$schema_out" | tail -n 3)"
  fi
else
  echo "SKIP: no python3-jsonschema for the summary.json schema check"
fi

# 2b. Invalid samples from a rogue participant (unknown id, stale step, NaN)
#     are rejected and counted, and the result is still exactly the engine's.
domain=$(( 150 + $$ % 50 ))
"$swarm" run "$scenario" --agents-per-process 1 --domain $domain --run-id rogue-$$ --out "$tmp/rogue" > "$tmp/rogue.log" 2>&1 &
launcher=$!
launched+=("$launcher")
"$build/tests/dds/rogue_publisher" $domain 2 rogue-$$ > "$tmp/rogue_pub.log" 2>&1
rogue_rc=$?
wait "$launcher"
rc=$?
# Rejected samples make the run degraded (exit 3), whatever the result.
if [ $rc -eq 3 ] && [ $rogue_rc -eq 0 ] && cmp -s "$tmp/sim/timeseries.csv" "$tmp/rogue/timeseries.csv" &&
   grep -q '"status": "degraded"' "$tmp/rogue/summary.json" && grep -q "the run is DEGRADED" "$tmp/rogue.log"; then
  ok "with a rogue publisher the run is still identical to the engine, and says it is degraded (exit 3) ($(cat "$tmp/rogue_pub.log"))"
else
  bad "rogue run: exit $rc, rogue exit $rogue_rc ($(cat "$tmp/rogue_pub.log")), results identical: $(cmp -s "$tmp/sim/timeseries.csv" "$tmp/rogue/timeseries.csv" && echo yes || echo no)"
fi
plant_rej=$(sed -n 's/.*rejected commands \([0-9]*\), late commands \([0-9]*\).*/\1 \2/p' "$tmp/rogue/logs/plant.log")
a2=$(sed -n 's/.*rejected samples \([0-9]*\);.*/\1/p' "$tmp/rogue/logs/agent2.log")
a3=$(sed -n 's/.*rejected samples \([0-9]*\);.*/\1/p' "$tmp/rogue/logs/agent3.log")
read -r prej plate <<< "$plant_rej"
if [ "${prej:-0}" -gt 0 ] && [ "${plate:-0}" -gt 0 ] && [ "${a2:-0}" -gt 0 ] && [ "${a3:-0}" -gt 0 ]; then
  ok "counted: plant rejected $prej unknown-id and $plate stale commands; agents 2 and 3 rejected $a2 and $a3 NaN errors"
else
  bad "rejections not counted: plant '$plant_rej', agent 2 '$a2', agent 3 '$a3'"
fi
# Agents 1, 4 and 5 read no swarm/error/1: what they rejected are the empty
# and NaN leader blocks. The monitor counts the wrong-id telemetry batches and
# the NaN records of vehicle 2.
a1=$(sed -n 's/.*rejected samples \([0-9]*\);.*/\1/p' "$tmp/rogue/logs/agent1.log")
a4=$(sed -n 's/.*rejected samples \([0-9]*\);.*/\1/p' "$tmp/rogue/logs/agent4.log")
a5=$(sed -n 's/.*rejected samples \([0-9]*\);.*/\1/p' "$tmp/rogue/logs/agent5.log")
batches=$(jq_of "$tmp/rogue/summary.json" .health.telemetry_batches_rejected)
fleets=$(jq_of "$tmp/rogue/summary.json" .health.fleet_rejected)
t2=$(jq_of "$tmp/rogue/summary.json" '.health.vehicles[] | select(.id == 2) | .telemetry_rejected')
if [ "${a1:-0}" -gt 0 ] && [ "${a4:-0}" -gt 0 ] && [ "${a5:-0}" -gt 0 ] && [ "${batches:-0}" -gt 0 ] && [ "${t2:-0}" -gt 0 ] && [ "${fleets:-0}" -gt 0 ]; then
  ok "counted: agents 1, 4, 5 rejected $a1, $a4, $a5 bad leader samples; the monitor $batches wrong-id telemetry batches, $t2 NaN records and $fleets partial fleet samples"
else
  bad "leader/telemetry/fleet rejections not counted: agents 1, 4, 5 '$a1' '$a4' '$a5', batches '$batches', vehicle 2 records '$t2', fleet '$fleets'"
fi

# 2d. MCAP export (swarm export --mcap), read back by an independent reader
#     (PyPI's mcap, tools/py-venv.sh): of the engine's run (from
#     timeseries.csv) and of the rogue DDS run (from run.swlog, with its
#     rejected samples); CRCs, channels, schemas, counts and values checked by
#     tests/tools/mcap_check.py. A folder that is no run is refused, nothing written.
if py=$("$src/tools/py-venv.sh" "$build/pyvenv" 2> "$tmp/pyvenv.log"); then
  for run in sim rogue; do
    if "$swarm" export "$tmp/$run" --mcap --out "$tmp/$run.mcap" > "$tmp/export_$run.log" 2>&1 &&
       "$py" "$src/tests/tools/mcap_check.py" "$tmp/$run" "$tmp/$run.mcap" "$swarm" > "$tmp/mcap_$run.log" 2>&1; then
      ok "MCAP export of the $run run: $(cut -d: -f2- < "$tmp/export_$run.log" | head -c 90); $(grep -c '^ok' "$tmp/mcap_$run.log") reader checks passed"
    else
      bad "MCAP export of the $run run: $(tail -n 3 "$tmp/export_$run.log" "$tmp/mcap_$run.log" | tr '\n' ' ')"
    fi
  done
  mkdir -p "$tmp/norun"
  "$swarm" export "$tmp/norun" --mcap > "$tmp/norun.log" 2>&1
  rc=$?
  if [ $rc -ne 0 ] && grep -q "neither run.swlog nor timeseries.csv" "$tmp/norun.log" && [ -z "$(ls -A "$tmp/norun")" ]; then
    ok "export of a folder without a run: exit $rc, '$(head -c 100 "$tmp/norun.log")', nothing written"
  else
    bad "export of a folder without a run: exit $rc, $(cat "$tmp/norun.log"), left: $(ls "$tmp/norun")"
  fi
else
  bad "no Python environment for the MCAP reader: $(tail -n 3 "$tmp/pyvenv.log")"
fi

# 3. Neighbour-restricted subscriptions (Fig. 3 graph).
declare -A expect=([1]="2 3" [2]="1 3 4" [3]="1 2 5" [4]="2" [5]="3")
for i in 1 2 3 4 5; do
  line=$(grep "error samples received from neighbours:" "$tmp/dds/logs/agent$i.log" 2>/dev/null)
  got=$(echo "${line#*neighbours:}" | tr ' ' '\n' | grep '=' | cut -d= -f1 | tr '\n' ' ' | sed 's/ $//')
  counts=$(echo "${line#*neighbours:}" | tr ' ' '\n' | grep '=' | cut -d= -f2 | sort -u | tr '\n' ' ' | sed 's/ $//')
  if [ "$got" = "${expect[$i]}" ] && [ "$counts" = "10001" ]; then
    ok "agent $i received errors from exactly {${expect[$i]}}, 10001 each"
  else
    bad "agent $i received errors from {$got} (counts $counts), expected {${expect[$i]}}"
  fi
done

# 3a. Several controllers per process (--agents-per-process 3: agents 1-3 and
#     4-5): the same result within 1e-9, each still hearing only its neighbours.
if "$swarm" run "$scenario" --agents-per-process 3 --out "$tmp/grouped" > "$tmp/grouped.log" 2>&1 &&
   [ -s "$tmp/grouped/logs/agents1-3.log" ] && [ -s "$tmp/grouped/logs/agents4-5.log" ] &&
   [ ! -e "$tmp/grouped/logs/agent1.log" ]; then
  result=$(differs "$tmp/sim/timeseries.csv" "$tmp/grouped/timeseries.csv")
  if [ -z "$result" ]; then ok "2 agent processes (1-3, 4-5): timeseries equals the engine within 1e-9"; else bad "grouped run differs: $result"; fi
  wrong=""
  for i in 1 2 3 4 5; do
    line=$(grep -hE "${L}agent $i: done.*error samples received from neighbours:" "$tmp"/grouped/logs/agents*.log)
    got=$(echo "${line#*neighbours:}" | tr ' ' '\n' | grep '=' | cut -d= -f1 | tr '\n' ' ' | sed 's/ $//')
    counts=$(echo "${line#*neighbours:}" | tr ' ' '\n' | grep '=' | cut -d= -f2 | sort -u | tr '\n' ' ' | sed 's/ $//')
    [ "$got" = "${expect[$i]}" ] && [ "$counts" = "10001" ] || wrong="$wrong agent $i: {$got} ($counts);"
  done
  if [ -z "$wrong" ]; then ok "grouped: each agent received errors from exactly its neighbours, 10001 each"; else bad "grouped:$wrong"; fi
  # Neighbours in the same process are heard on the local bus, the others over DDS.
  declare -A split=([1]="{} {2 3}" [2]="{4} {1 3}" [3]="{5} {1 2}" [4]="{2} {}" [5]="{3} {}")
  wrong=""
  for i in 1 2 3 4 5; do
    line=$(grep -hE "${L}agent $i: neighbours over DDS" "$tmp"/grouped/logs/agents*.log)
    got=$(echo "$line" | sed -n 's/.*over DDS \({[0-9 ]*}\), on the local bus \({[0-9 ]*}\)/\1 \2/p')
    [ "$got" = "${split[$i]}" ] || wrong="$wrong agent $i: '$line';"
  done
  if [ -z "$wrong" ]; then
    ok "grouped: neighbours in the same process on the local bus (agent 2: DDS {4}, bus {1 3}), the others over DDS"
  else
    bad "grouped: DDS/bus split wrong:$wrong"
  fi
else
  bad "grouped run failed or its logs are not agents1-3.log, agents4-5.log: $(tail -n 3 "$tmp/grouped.log")"
fi

# 3b. The default layout (--agents-per-process auto: on this machine all five
#     controllers in one process, README): bit for bit the engine's result.
if "$swarm" run "$scenario" --out "$tmp/auto" > "$tmp/auto.log" 2>&1 && [ -s "$tmp/auto/logs/agents1-5.log" ] &&
   cmp -s "$tmp/sim/timeseries.csv" "$tmp/auto/timeseries.csv"; then
  ok "default layout (auto: one agent process, 1-5): timeseries identical to the engine's"
else
  bad "default layout run failed, or not agents1-5, or differs: $(ls "$tmp/auto/logs" 2>/dev/null | tr '\n' ' ') $(tail -n 3 "$tmp/auto.log")"
fi

# 3c. 100 vehicles (random connected graph, 2 s) in two agent processes
#     (1-50, 51-100): the result equals the engine within 1e-9; each process
#     heard over DDS exactly its vehicles' neighbours in the other process
#     (201 samples each, one a step), and each controller exactly its own
#     neighbours.
"$swarm" generate --vehicles 100 --graph random --seed 3 --horizon 2 --out "$tmp/g100.pbtxt" 2>/dev/null
"$swarm" sim "$tmp/g100.pbtxt" --out "$tmp/g100-sim" > /dev/null
if "$swarm" run "$tmp/g100.pbtxt" --agents-per-process 50 --out "$tmp/g100" > "$tmp/g100.log" 2>&1; then
  result=$(differs "$tmp/g100-sim/timeseries.csv" "$tmp/g100/timeseries.csv")
  if [ -z "$result" ]; then ok "100 vehicles in 2 agent processes: timeseries equals the engine within 1e-9"; else bad "100 vehicles differ: $result"; fi
  if verdict=$(python3 - "$tmp/g100.pbtxt" "$tmp/g100/logs" <<'EOF'
import re, sys
edges = [(int(a), int(b)) for a, b in re.findall(r"edge \{ a: (\d+) b: (\d+) \}", open(sys.argv[1]).read())]
nb = {v: set() for v in range(1, 101)}
for a, b in edges:
    nb[a].add(b); nb[b].add(a)
group = lambda v: 1 if v <= 50 else 51
wrong, heard = [], {}
for g, log in ((1, "agents1-50.log"), (51, "agents51-100.log")):
    text = open(f"{sys.argv[2]}/{log}").read()
    m = re.search(r"error samples received over DDS from vehicles: ([0-9= ]+); refused (\d+)", text)
    if not m:
        wrong.append(f"{log}: no line of what it heard"); continue
    got = dict(map(int, p.split("=")) for p in m.group(1).split())
    want = {u for v in range(1, 101) if group(v) == g for u in nb[v] if group(u) != g}
    if set(got) != want or set(got.values()) != {201} or m.group(2) != "0":
        wrong.append(f"{log}: heard {sorted(got)} (counts {sorted(set(got.values()))}, refused {m.group(2)}), expected {sorted(want)}")
    heard[g] = len(got)
    for v in range(g, g + 50):
        c = re.search(rf"agent {v}: done.*error samples received from neighbours:([0-9= ]*)", text)
        per = dict(map(int, p.split("=")) for p in c.group(1).split()) if c else {}
        if set(per) != nb[v] or set(per.values()) != {201}:
            wrong.append(f"agent {v}: {per}, expected {sorted(nb[v])}")
print("; ".join(wrong[:5]) if wrong else f"process 1-50 heard {heard.get(1)} vehicles of 51-100 and process 51-100 {heard.get(51)} of 1-50, exactly their neighbours, 201 each; every controller its own neighbours")
sys.exit(1 if wrong else 0)
EOF
  ); then
    ok "100 vehicles: $verdict"
  else
    bad "100 vehicles, neighbour restriction: $verdict"
  fi
else
  bad "100-vehicle run failed: $(tail -n 3 "$tmp/g100.log")"
fi

# 4. A bad scenario: every process exits 2 with FILE:LINE: FIELD, writes nothing.
sed 's/position_m: \[20, -30, -100\]/position_m: [20, -30]/' "$scenario" > "$tmp/bad.pbtxt"
line=$(grep -n 'position_m: \[20, -30\]' "$tmp/bad.pbtxt" | cut -d: -f1)
want="bad.pbtxt:$line: vehicle\[1\].position_m: expected 3 values"
check_bad() {
  local name=$1; shift
  "$@" > "$tmp/out.txt" 2> "$tmp/err.txt"
  local rc=$?
  if [ $rc -eq 2 ] && grep -q "$want" "$tmp/err.txt"; then
    ok "$name exits 2 on a bad scenario with the message"
  else
    bad "$name: exit $rc, stderr: $(head -c 300 "$tmp/err.txt")"
  fi
}
check_bad swarm_leader "$build/leader/swarm_leader" --run-id bad --domain 231 "$tmp/bad.pbtxt"
check_bad swarm_plant "$build/plant/swarm_plant" --run-id bad --domain 231 "$tmp/bad.pbtxt"
check_bad swarm_agent "$build/agents/swarm_agent" --run-id bad --domain 231 --id 1 "$tmp/bad.pbtxt"
check_bad swarm_monitor "$build/monitor/swarm_monitor" --run-id bad --domain 231 --out "$tmp/badmon" "$tmp/bad.pbtxt"
check_bad "swarm run" "$swarm" run "$tmp/bad.pbtxt" --out "$tmp/badrun"
check_bad "swarm sim" "$swarm" sim "$tmp/bad.pbtxt" --out "$tmp/badsim"
for d in badmon badrun badsim; do
  if [ -e "$tmp/$d" ]; then bad "$d was created for a bad scenario"; else ok "nothing written for a bad scenario ($d)"; fi
done

# 5. Kill agent 3 mid-run.
"$swarm" run "$scenario" --agents-per-process 1 --out "$tmp/kill" --step-timeout 5 > "$tmp/kill.log" 2>&1 &
launcher=$!
launched+=("$launcher")
for _ in $(seq 1 600); do
  grep -q "t =   10" "$tmp/kill.log" 2>/dev/null && break
  sleep 0.1
done
children=$(pgrep -P "$launcher" | tr '\n' ' ')
victim=$(pgrep -P "$launcher" -f 'swarm_agent --id 3 ')
if [ -z "$victim" ]; then
  bad "could not find agent 3 among the launcher's children ($children)"
else
  kill -KILL "$victim"
  wait "$launcher"
  rc=$?
  if [ $rc -eq 1 ] && grep -q "agent 3" "$tmp/kill.log"; then
    ok "killing agent 3 ends the run with exit 1 naming it: $(grep 'swarm run: agent 3' "$tmp/kill.log" | head -1)"
  else
    bad "after killing agent 3: exit $rc, log tail: $(tail -n 3 "$tmp/kill.log")"
  fi
  sleep 0.5
  left=""
  for p in $children; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
  if [ -z "$left" ]; then ok "no process left behind"; else bad "processes left behind:$left"; fi
  if [ ! -e "$tmp/kill/timeseries.csv" ]; then ok "no half-written timeseries.csv after the failure"; else bad "timeseries.csv written by a failed run"; fi
fi

# 5a. Started by hand (no launcher): when agent 3 dies, nothing comes from it
#     (every process sends status heartbeats) and after 3 s of silence the
#     plant or the monitor stops, naming agent 3 alone; every other process
#     follows, quoting that reason. The step timeout (6 s) is longer than the
#     3 s + 1.2 s it takes.
domain=$(( 100 + $$ % 50 ))
mkdir -p "$tmp/hand"
export SWARM_RUN_ID=hand-$$
pids=()
"$build/plant/swarm_plant" --domain $domain --step-timeout 6 "$scenario" > "$tmp/hand/plant.log" 2>&1 & pids+=($!)
for i in 1 2 3 4 5; do
  "$build/agents/swarm_agent" --domain $domain --id $i --step-timeout 6 "$scenario" > "$tmp/hand/agent$i.log" 2>&1 &
  pids+=($!)
done
"$build/leader/swarm_leader" --domain $domain --step-timeout 6 "$scenario" > "$tmp/hand/leader.log" 2>&1 & pids+=($!)
"$build/monitor/swarm_monitor" --domain $domain --step-timeout 6 --out "$tmp/hand/out" "$scenario" > "$tmp/hand/monitor.log" 2>&1 & pids+=($!)
launched+=("${pids[@]}")
for _ in $(seq 1 600); do
  grep -q "t =   10" "$tmp/hand/monitor.log" 2>/dev/null && break
  sleep 0.1
done
kill -KILL "${pids[3]}"  # agent 3
codes=""
for k in 0 1 2 4 5 6 7; do
  wait "${pids[$k]}"
  codes="$codes $?"
done
unnamed=""
for f in plant leader monitor agent1 agent2 agent4 agent5; do
  grep -E "${L}swarm_[a-z]+: failed: .*(agent 3 is gone|the agent of vehicle 3 is gone)" "$tmp/hand/$f.log" |
    grep -qvE "vehicle [0-9, ]*[1245]" || unnamed="$unnamed $f"
done
if [ -z "$unnamed" ] && [ "$codes" = " 1 1 1 1 1 1 1" ]; then
  ok "by hand: agent 3 killed -> $(tail -n 1 "$tmp/hand/plant.log"); all others exit 1 naming agent 3 alone"
else
  bad "by hand: exit codes$codes; not naming agent 3 alone:$unnamed; plant: $(tail -n 1 "$tmp/hand/plant.log")"
fi
unset SWARM_RUN_ID

# 5d. A slow start is not a stall: by hand, with a 2 s step timeout, agent 5
#     starts 5 s after the others. Agents 1, 2 and 4 (not its neighbours) are
#     ready at once and then wait, past their step timeout, for the plant's
#     first state (the plant waits for agent 5); their step timeout counts
#     from that first state, not from their own start, so the run completes
#     and equals the engine. (Before that fix an agent failed when its 50 ms
#     watch happened to look between its first state and its first step.)
"$swarm" sim "$tmp/short.pbtxt" --out "$tmp/slow-sim" >/dev/null || bad "swarm sim of the short scenario failed"
domain=$(( 200 + $$ % 20 ))
mkdir -p "$tmp/slow"
export SWARM_RUN_ID=slow-$$
export SWARM_LAYOUT=1-3  # agents 1-3 in one process: every process is told
pids=()
"$build/plant/swarm_plant" --domain $domain --step-timeout 2 "$tmp/short.pbtxt" > "$tmp/slow/plant.log" 2>&1 & pids+=($!)
"$build/leader/swarm_leader" --domain $domain --step-timeout 2 "$tmp/short.pbtxt" > "$tmp/slow/leader.log" 2>&1 & pids+=($!)
"$build/monitor/swarm_monitor" --domain $domain --step-timeout 2 --out "$tmp/slow/out" "$tmp/short.pbtxt" > "$tmp/slow/monitor.log" 2>&1 &
pids+=($!)
"$build/agents/swarm_agent" --domain $domain --id 1-3 --step-timeout 2 "$tmp/short.pbtxt" > "$tmp/slow/agents1-3.log" 2>&1 & pids+=($!)
"$build/agents/swarm_agent" --domain $domain --id 4 --step-timeout 2 "$tmp/short.pbtxt" > "$tmp/slow/agent4.log" 2>&1 & pids+=($!)
launched+=("${pids[@]}")
sleep 5
"$build/agents/swarm_agent" --domain $domain --id 5 --step-timeout 2 "$tmp/short.pbtxt" > "$tmp/slow/agent5.log" 2>&1 &
pids+=($!)
launched+=("$!")
codes=""
for p in "${pids[@]}"; do
  wait "$p"
  codes="$codes $?"
done
if [ "$codes" = " 0 0 0 0 0 0" ] && [ -z "$(differs "$tmp/slow-sim/timeseries.csv" "$tmp/slow/out/timeseries.csv")" ]; then
  ok "slow start (agent 5 5 s late, step timeout 2 s): every process exits 0, result equals the engine"
else
  bad "slow start: exit codes$codes; $(tail -qn 1 "$tmp"/slow/*.log | tr '\n' ' ')"
fi
unset SWARM_RUN_ID SWARM_LAYOUT

# 5b. Ctrl-C (SIGINT) to the launcher stops every child.
"$swarm" run "$scenario" --agents-per-process 1 --out "$tmp/int" > "$tmp/int.log" 2>&1 &
launcher=$!
launched+=("$launcher")
for _ in $(seq 1 600); do
  grep -q "t =    5" "$tmp/int.log" 2>/dev/null && break
  sleep 0.1
done
children=$(pgrep -P "$launcher" | tr '\n' ' ')
kill -INT "$launcher"
wait "$launcher"
rc=$?
sleep 0.5
left=""
for p in $children; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
if [ $rc -eq 130 ] && [ -n "$children" ] && [ -z "$left" ]; then
  ok "SIGINT to swarm run: exit 130, its $(echo $children | wc -w) children stopped"
else
  bad "SIGINT to swarm run: exit $rc, children '$children', left '$left'"
fi

# 5c. Non-virtual leader: the leader forwards a vehicle's state topic (here
#     vehicle 1's own plant state, so the check is exact): with vehicle 1's
#     clearance zero in x, p^d_1x at step k is p_1x at step k-1.
if "$swarm" run "$tmp/short.pbtxt" --agents-per-process 1 --leader-follow swarm/state/1 --out "$tmp/follow" > "$tmp/follow.log" 2>&1; then
  mism=$(awk -F, 'NR > 2 { if ($5 != prev) bad++ } NR > 1 { prev = $2 } END { print bad + 0 }' "$tmp/follow/timeseries.csv")
  if [ "$mism" = 0 ]; then ok "the leader forwarded vehicle 1's state at every step"; else bad "leader --follow: $mism steps differ"; fi
else
  bad "run with --leader-follow failed: $(tail -n 2 "$tmp/follow.log")"
fi

# 5e. A leader that follows a vehicle whose state gives no leader state (it
#     hovers: no course) fails the run with that reason, named; it does not
#     stall silently inside its DDS listener.
"$swarm" run "$tmp/short.pbtxt" --agents-per-process 1 --leader-follow swarm/hover --run-id hover-$$ --domain $(( 20 + $$ % 20 )) \
  --out "$tmp/hover" > "$tmp/hover.log" 2>&1 &
launcher=$!
launched+=("$launcher")
"$build/tests/dds/rogue_publisher" hover $(( 20 + $$ % 20 )) hover-$$ swarm/hover > "$tmp/hover_pub.log" 2>&1 &
hover=$!
launched+=("$hover")
wait "$launcher"
rc=$?
kill "$hover" 2>/dev/null; wait "$hover" 2>/dev/null
if [ $rc -eq 1 ] && grep -q "^swarm run: leader exited with code 1: leader: cannot compute the leader state for step [0-9]*: leader horizontal speed is zero" "$tmp/hover.log"; then
  ok "a followed vehicle without a course: the leader fails the run naming why ($(grep '^swarm run: leader' "$tmp/hover.log" | cut -c1-120))"
else
  bad "a followed vehicle without a course: exit $rc, $(grep '^swarm run:' "$tmp/hover.log" | head -n 1)"
fi

# 6. A NaN command (test hook) is rejected and counted, and never reaches the
#    plant; the run says it is degraded, and --allow-degraded makes that exit 0.
"$swarm" run "$tmp/short.pbtxt" --agents-per-process 1 --inject-nan-at 2:50 --out "$tmp/nan-strict" > "$tmp/nan-strict.log" 2>&1
rc=$?
if [ $rc -eq 3 ] && grep -q '"status": "degraded"' "$tmp/nan-strict/summary.json" &&
   grep -q "swarm run: the run is DEGRADED: 1 commands rejected by the plant" "$tmp/nan-strict.log"; then
  ok "a rejected command makes the run degraded: exit 3, health in summary.json and on the console"
else
  bad "NaN command without --allow-degraded: exit $rc, $(grep -i degraded "$tmp/nan-strict.log" | tail -n 1)"
fi
if "$swarm" run "$tmp/short.pbtxt" --agents-per-process 1 --inject-nan-at 2:50 --allow-degraded --out "$tmp/nan" > "$tmp/nan.log" 2>&1; then
  nan_health="\"plant_rejected_commands\": $(jq_of "$tmp/nan/summary.json" '.health.vehicles[] | select(.id == 2) | .plant_rejected_commands')"
  if grep -q "rejected commands 1," "$tmp/nan/logs/plant.log" && ! grep -qi nan "$tmp/nan/timeseries.csv" &&
     [ "$nan_health" = '"plant_rejected_commands": 1' ]; then
    ok "the NaN command of agent 2 was rejected and counted (summary.json: $nan_health); every logged value stayed finite"
  else
    bad "NaN command: plant says '$(tail -n 1 "$tmp/nan/logs/plant.log")'"
  fi
else
  bad "run with a NaN command failed: $(tail -n 2 "$tmp/nan.log")"
fi
# All five agents in one process (one command writer for five vehicles): the
# same NaN is rejected, counted and answered with vehicle 2's inputs held,
# and the run is otherwise unchanged (degraded, completed).
"$swarm" run "$tmp/short.pbtxt" --agents-per-process 5 --inject-nan-at 2:50 --allow-degraded --out "$tmp/nan5" > "$tmp/nan5.log" 2>&1
rc=$?
if [ $rc -eq 0 ] && grep -q "vehicle 2's agent sent an invalid command for step 50" "$tmp/nan5/logs/plant.log" &&
   [ "$(jq_of "$tmp/nan5/summary.json" '.health.vehicles[] | select(.id == 2) | .plant_rejected_commands')" = 1 ]; then
  ok "one writer for five vehicles: agent 2's NaN at step 50 answers with its inputs held, counted once"
else
  bad "NaN with five agents in one process: exit $rc, $(grep 'invalid command' "$tmp/nan5/logs/plant.log" | head -n 1)"
fi
# A NaN as an agent's very first command: no writer has answered for the
# vehicle yet, so the plant cannot tell it from anyone else's; the run fails
# at the step timeout, naming the vehicle and why.
"$swarm" run "$tmp/short.pbtxt" --agents-per-process 1 --inject-nan-at 2:0 --step-timeout 2 --out "$tmp/nan0" > "$tmp/nan0.log" 2>&1
rc=$?
if [ $rc -eq 1 ] && grep -q "no command for step 0 within 2 s from vehicle 2 (only invalid commands" "$tmp/nan0.log"; then
  ok "a NaN first command fails the run at the step timeout, named: $(grep -o 'plant: no command.*' "$tmp/nan0.log" | head -n 1)"
else
  bad "a NaN first command: exit $rc, $(grep '^swarm run:' "$tmp/nan0.log" | sed -n 2p)"
fi

# 7. Real-time mode.
start_ms=$(( $(date +%s%N) / 1000000 ))
# (--allow-degraded: this checks the pacing; a late command on a loaded
# machine is reported, not a failure here.)
if "$swarm" run "$tmp/short.pbtxt" --agents-per-process 1 --realtime=1 --allow-degraded --out "$tmp/rt1" > "$tmp/rt1.log" 2>&1; then
  wall_ms=$(( $(date +%s%N) / 1000000 - start_ms ))
  # 3 s simulated at 1x cannot take less than 3 s of wall time (2.9 s allows for timer granularity).
  if [ "$wall_ms" -ge 2900 ] && grep -q '"mode": "dds-realtime"' "$tmp/rt1/summary.json"; then
    ok "real time at 1x took $wall_ms ms for 3 s simulated"
  else
    bad "real time at 1x took $wall_ms ms (expected >= 2900) or the summary lacks its mode"
  fi
else
  bad "real-time run at 1x failed: $(tail -n 2 "$tmp/rt1.log")"
fi
"$swarm" run "$tmp/short.pbtxt" --agents-per-process 1 --realtime=200 --out "$tmp/rt200" > "$tmp/rt200.log" 2>&1
rc=$?
if [ $rc -eq 3 ]; then
  missed=$(sed -n 's/.*missed commands \([0-9]*\).*/\1/p' "$tmp/rt200/logs/plant.log")
  incomplete=$(jq_of "$tmp/rt200/summary.json" .health.incomplete_steps)
  if [ "${missed:-0}" -gt 0 ] && [ "${incomplete:-0}" -gt 0 ] && grep -q '"status": "degraded"' "$tmp/rt200/summary.json"; then
    ok "real time at 200x completes degraded (exit 3), counting $missed missed commands, $incomplete incomplete steps"
  else
    bad "real time at 200x: missed '${missed}', incomplete '${incomplete}'"
  fi
else
  bad "real-time run at 200x: exit $rc (expected 3, degraded): $(tail -n 2 "$tmp/rt200.log")"
fi

# 7b. A process stuck in its shutdown after the run (seen once in Fast DDS's
#     teardown): agent 2 is wrapped to hang after it finishes; the launcher
#     gives up 20 s after plant and monitor are done, names it, kills it.
mkdir -p "$tmp/stuckbin"
for b in plant/swarm_plant leader/swarm_leader monitor/swarm_monitor; do ln -s "$build/$b" "$tmp/stuckbin/"; done
cat > "$tmp/stuckbin/swarm_agent" <<EOS
#!/bin/sh
"$build/agents/swarm_agent" "\$@"
case " \$* " in *" --id 2 "*) echo \$\$ > "$tmp/stuck.pid"; exec sleep 300 ;; esac
EOS
chmod +x "$tmp/stuckbin/swarm_agent"
start=$(date +%s)
if SWARM_BIN_DIR="$tmp/stuckbin" "$swarm" run "$tmp/short.pbtxt" --agents-per-process 1 --out "$tmp/stuck" > "$tmp/stuck.log" 2>&1; then
  bad "a process stuck in its shutdown: the run still exited 0"
elif grep -q "agent 2 did not exit within 20 s after the run ended" "$tmp/stuck.log" && [ -s "$tmp/stuck.pid" ] &&
     ! kill -0 "$(cat "$tmp/stuck.pid")" 2>/dev/null; then
  ok "a process stuck after the run is named and killed after $(( $(date +%s) - start )) s"
else
  bad "a process stuck in its shutdown: $(tail -n 2 "$tmp/stuck.log"); the hung process $(cat "$tmp/stuck.pid" 2>/dev/null) $(kill -0 "$(cat "$tmp/stuck.pid" 2>/dev/null)" 2>/dev/null && echo "is still there" || echo "is gone")"
fi

# 9. Run integrity.
sed 's/horizon_s: 100/horizon_s: 20/' "$scenario" > "$tmp/p20.pbtxt"
sed 's/kp: 0.0625/kp: 0.07/' "$tmp/p20.pbtxt" > "$tmp/p20kp.pbtxt"
"$swarm" sim "$tmp/p20.pbtxt" --out "$tmp/p20-sim" >/dev/null
"$swarm" sim "$tmp/p20kp.pbtxt" --out "$tmp/p20kp-sim" >/dev/null
# Starts the 8 processes of a run by hand: hand_run DIR RUN_ID DOMAIN SCENARIO
# [AGENT3_SCENARIO]; their PIDs in hand_pids (plant leader monitor agent1..5).
hand_run() {
  local dir=$1 id=$2 dom=$3 sc=$4 sc3=${5:-$4}
  mkdir -p "$dir"
  hand_pids=()
  "$build/plant/swarm_plant" --run-id "$id" --domain "$dom" "$sc" > "$dir/plant.log" 2>&1 & hand_pids+=($!)
  "$build/leader/swarm_leader" --run-id "$id" --domain "$dom" "$sc" > "$dir/leader.log" 2>&1 & hand_pids+=($!)
  "$build/monitor/swarm_monitor" --run-id "$id" --domain "$dom" --out "$dir/out" "$sc" > "$dir/monitor.log" 2>&1 &
  hand_pids+=($!)
  for i in 1 2 3 4 5; do
    local f=$sc
    [ $i = 3 ] && f=$sc3
    "$build/agents/swarm_agent" --run-id "$id" --domain "$dom" --id $i "$f" > "$dir/agent$i.log" 2>&1 & hand_pids+=($!)
  done
  launched+=("${hand_pids[@]}")
}
# Waits for hand_pids but index $1 (-1: none); their exit codes in `codes`
# as " c c c ..." (not $(...): a subshell cannot wait for these processes).
hand_wait() {
  codes=""
  local k
  for k in 0 1 2 3 4 5 6 7; do
    [ "$k" = "$1" ] && continue
    wait "${hand_pids[$k]}" 2>/dev/null
    codes="$codes $?"
  done
}
# Waits until file $1 shows simulated time $2 (as printed: "t =    5").
wait_for_t() { for _ in $(seq 1 600); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }
# Runs `swarm run` of p20 with one process per agent and the extra flags
# $4..., output in $tmp/$1; at t = 5 s freezes agent $2 for $3 s (SIGSTOP,
# then SIGCONT). Sets `victim` (its pid, empty if not found) and `rc`.
freeze_agent_run() {
  local name=$1 id=$2 seconds=$3
  shift 3
  "$swarm" run "${freeze_scenario:-$tmp/p20.pbtxt}" --agents-per-process 1 "$@" --out "$tmp/$name" > "$tmp/$name.log" 2>&1 &
  local launcher=$!
  launched+=("$launcher")
  wait_for_t "$tmp/$name.log" "t =    5"
  victim=$(pgrep -P "$launcher" -f "swarm_agent --id $id ")
  if [ -n "$victim" ]; then kill -STOP "$victim"; sleep "$seconds"; kill -CONT "$victim"; fi
  wait "$launcher"
  rc=$?
}
# "vehicle 3 lost from t = 5.1 s (...), back at t = 9.4 s" from a launcher's log $1.
lost_and_back_of() { grep -oE 'vehicle 3 lost from t = [0-9.]+ s( \([^)]*\))?, back at t = [0-9.]+ s' "$1"; }
# No outputs that pretend to be complete. `swarm run` also removes the *.partial
# files a killed monitor leaves; by hand they stay, named as such.
no_outputs() { [ ! -e "$1/timeseries.csv" ] && [ ! -e "$1/summary.json" ] && [ ! -e "$1/report.md" ]; }
no_partials() { [ -z "$(ls "$1"/*.partial 2>/dev/null)" ]; }

# 9a. Two runs on one domain at once, one by the launcher and one by hand,
#     with different scenarios (k_p), and a publisher of invalid samples on the
#     same domain outside both runs: each run is healthy (exit 0) and equals
#     its own engine result.
domain=$(( 60 + $$ % 20 ))
"$swarm" run "$tmp/p20.pbtxt" --agents-per-process 1 --domain $domain --out "$tmp/mixA" > "$tmp/mixA.log" 2>&1 &
launcher=$!
launched+=("$launcher")
hand_run "$tmp/mixB" "mixB-$$" $domain "$tmp/p20kp.pbtxt"
"$build/tests/dds/rogue_publisher" $domain 3 > "$tmp/mix_rogue.log" 2>&1 &
rogue=$!
launched+=("$rogue")
wait "$launcher"
rcA=$?
hand_wait -1
codesB=$codes
kill "$rogue" 2>/dev/null; wait "$rogue" 2>/dev/null
if [ $rcA -eq 0 ] && [ "$codesB" = " 0 0 0 0 0 0 0 0" ] && cmp -s "$tmp/p20-sim/timeseries.csv" "$tmp/mixA/timeseries.csv" &&
   cmp -s "$tmp/p20kp-sim/timeseries.csv" "$tmp/mixB/out/timeseries.csv" && grep -q '"status": "ok"' "$tmp/mixA/summary.json" &&
   grep -q '"status": "ok"' "$tmp/mixB/out/summary.json"; then
  ok "two runs on domain $domain at once (launcher + by hand, different k_p) and a foreign publisher: each healthy and equal to its engine"
else
  bad "two runs on one domain: launcher exit $rcA, by hand$codesB; A $(tail -n 1 "$tmp/mixA.log"); B $(tail -qn 1 "$tmp"/mixB/monitor.log)"
fi
if [ "$(jq_of "$tmp/mixB/out/summary.json" .run_id)" = "mixB-$$" ] &&
   [ "$(jq_of "$tmp/mixB/out/summary.json" '.processes_agreed.processes | join(",")')" = "agent 1,agent 2,agent 3,agent 4,agent 5,leader,plant,monitor" ] &&
   [ "$(jq_of "$tmp/mixB/out/summary.json" .processes_agreed.scenario_fnv1a64)" = "$(jq_of "$tmp/p20kp-sim/summary.json" .scenario.fnv1a64)" ]; then
  ok "summary.json records the run id and the 8 processes that agreed on its scenario hash"
else
  bad "summary.json lacks the run id or the agreeing processes: $(grep -E 'run_id|processes_agreed' "$tmp/mixB/out/summary.json")"
fi

# 9b. One process with another scenario (agent 3: k_p differs): refused at
#     start-up, every process exits 1 naming agent 3 and both hashes, nothing runs.
hash_ok=$(jq_of "$tmp/p20-sim/summary.json" .scenario.fnv1a64)
hash_kp=$(jq_of "$tmp/p20kp-sim/summary.json" .scenario.fnv1a64)
[ -n "$hash_ok" ] && [ -n "$hash_kp" ] && [ "$hash_ok" != "$hash_kp" ] || bad "cannot read the two scenario hashes ('$hash_ok', '$hash_kp')"
hand_run "$tmp/mism" "mism-$$" $(( 80 + $$ % 20 )) "$tmp/p20.pbtxt" "$tmp/p20kp.pbtxt"
hand_wait -1
unnamed=""
for f in plant leader monitor agent1 agent2 agent3 agent4 agent5; do
  line=$(grep -E "${L}swarm_[a-z]+: failed: .*scenario mismatch" "$tmp/mism/$f.log" | tail -n 1)
  { [[ "$line" == *"agent 3"* ]] && [[ "$line" == *"$hash_ok"* ]] && [[ "$line" == *"$hash_kp"* ]]; } || unnamed="$unnamed $f"
done
if [ "$codes" = " 1 1 1 1 1 1 1 1" ] && [ -z "$unnamed" ] && no_outputs "$tmp/mism/out" &&
   ! grep -qE "${L}agent 3: done" "$tmp/mism/agent3.log" && ! grep -q "plant: done" "$tmp/mism/plant.log"; then
  ok "a process with another scenario is refused: all 8 exit 1 naming agent 3, $hash_ok and $hash_kp; nothing ran"
else
  first=$(echo $unnamed | cut -d' ' -f1)
  bad "scenario mismatch: exit codes$codes; not naming agent 3 and both hashes ($hash_ok, $hash_kp):$unnamed; $first: $(tail -n 2 "$tmp/mism/$first.log" 2>/dev/null | head -c 400)"
fi

# 9c0. A frozen agent in lockstep (SIGSTOP for 4.5 s, more than the 3 s after
#      which a silent process is named gone): on waking it must not name the
#      plant, the leader or the monitor gone (it heard nothing because it was
#      frozen itself: runtime::kOwnStallSlack); the run either goes on, equal
#      to the engine, or fails naming agent 2, and nobody else is blamed.
freeze_agent_run frozenls 2 4.5
# Blame: a "gone" verdict whose list of names holds anyone but agent 2
# ("agent 2: the plant, the leader, the monitor are gone", "the agents of
# vehicles 1, 2 are gone"). What each process waited for when the launcher
# stopped it ("(at the stop: ... agent 1 is gone)": it had been stopped by
# then) is a report, not blame.
blamed=$(grep -hE "(is|are) gone" "$tmp/frozenls/logs/"*.log "$tmp/frozenls.log" 2>/dev/null | grep -v "(at the stop: " |
         grep -oE "(((the (plant|leader|monitor))|agent [0-9]+)(, )?)+ (is|are) gone|vehicles? [0-9, -]+ (is|are) gone" |
         grep -vE "^(agent 2|vehicle 2) is gone$" | head -n 2 | tr '\n' ';')
blamed_lines=$(grep -hE "(is|are) gone" "$tmp/frozenls/logs/"*.log 2>/dev/null | grep -v "(at the stop: " | cut -c1-200 | head -n 3)
outcome=""
if [ $rc -eq 1 ] && grep -qE "^swarm run: .*(agent 2 is gone|agent of vehicle 2 is gone|vehicle 2 lost)" "$tmp/frozenls.log"; then
  outcome="failed naming agent 2"
elif { [ $rc -eq 0 ] || [ $rc -eq 3 ]; } && cmp -s "$tmp/p20-sim/timeseries.csv" "$tmp/frozenls/timeseries.csv"; then
  outcome="went on, equal to the engine"
fi
if [ -n "$victim" ] && [ -n "$outcome" ] && [ -z "$blamed" ]; then
  ok "an agent frozen 4.5 s in lockstep blames nobody on waking: the run $outcome (exit $rc)"
else
  bad "an agent frozen 4.5 s in lockstep (pid ${victim:-not found}): exit $rc; blamed: ${blamed:-nobody} ($blamed_lines); $(grep -E '^swarm run:' "$tmp/frozenls.log" | tail -n 2 | cut -c1-300)"
fi

# 9c. A frozen agent in real time (SIGSTOP for 1.5 s at 5x): the run completes,
#     says it is degraded on the console and in summary.json, and exits 3; the
#     plant counts vehicle 3 lost while frozen and takes it back after SIGCONT.
freeze_agent_run frozen 3 1.5 --realtime=5
missed=$(jq_of "$tmp/frozen/summary.json" .health.plant_missed_commands)
if [ $rc -eq 3 ] && grep -q '"status": "degraded"' "$tmp/frozen/summary.json" && [ "${missed:-0}" -gt 0 ] &&
   grep -q "swarm run: the run is DEGRADED: .*commands missed by the plant" "$tmp/frozen.log" &&
   grep -q "swarm run: the run is DEGRADED: .*vehicle 3 lost from t = [0-9.]* s.*, back at t = " "$tmp/frozen.log" &&
   grep -qE "${L}plant: vehicle 3 back at step" "$tmp/frozen/logs/plant.log"; then
  ok "an agent frozen 1.5 s at 5x real time: exit 3, degraded ($missed missed commands; $(lost_and_back_of "$tmp/frozen.log")) on the console and in summary.json"
else
  bad "frozen agent: exit $rc, missed '$missed', $(grep -E 'DEGRADED|swarm run:' "$tmp/frozen.log" | tail -n 2)"
fi

# 9c1. The same at 1x for 12 s, longer than the agent's own step watchdog
#      (10 s + 1 s): on waking it does not fail by that watchdog (its own
#      stall restarts it, runtime::WatchOnce) but rejoins; exit 3, vehicle 3
#      lost and back, nobody failed. Over 30 s, not 20: frozen from t = 5 s
#      it wakes at about 17 s and must catch up 12 s of samples before it is
#      back; on a loaded CI host the 3 s a 20 s horizon left were once not
#      enough (the run ended first, and the agent named the others gone).
sed 's/horizon_s: 100/horizon_s: 30/' "$scenario" > "$tmp/p30.pbtxt"
freeze_scenario="$tmp/p30.pbtxt"
freeze_agent_run frozen12 3 12 --realtime=1
unset freeze_scenario
if [ -n "$victim" ] && [ $rc -eq 3 ] && grep -q "swarm run: the run is DEGRADED: .*vehicle 3 lost from t = [0-9.]* s.*, back at t = " "$tmp/frozen12.log" &&
   grep -qE "${L}agent 3: own stall: its heartbeat thread woke [0-9]+ ms late" "$tmp/frozen12/logs/agent3.log" &&
   ! grep -qE "${L}swarm_[a-z]+: failed:" "$tmp/frozen12/logs/"*.log; then
  ok "an agent frozen 12 s at 1x real time rejoins, not failed by its own watchdog: exit 3 ($(lost_and_back_of "$tmp/frozen12.log"))"
else
  bad "agent frozen 12 s at 1x (pid ${victim:-not found}): exit $rc; $(grep -hE 'failed:|^swarm run:' "$tmp/frozen12.log" "$tmp/frozen12/logs/"*.log 2>/dev/null | tail -n 3 | cut -c1-300); agent 3: $(grep -E 'own stall|silent for|gone' "$tmp/frozen12/logs/agent3.log" | head -n 4 | cut -c1-200 | tr '\n' ' ')"
fi

# 9c2. Frozen past the end: at 1x over 10 s, agent 3 frozen from t = 5 s for
#      8 s wakes after the plant, the leader and the monitor have finished
#      and left (their done statuses came while it could not hear). It must
#      say that the run is over by the clock, not that the others are gone
#      as if they had failed; the run itself is degraded (exit 3), vehicle 3
#      lost.
sed 's/horizon_s: 100/horizon_s: 10/' "$scenario" > "$tmp/p10.pbtxt"
freeze_scenario="$tmp/p10.pbtxt"
freeze_agent_run frozen_past 3 8 --realtime=1
unset freeze_scenario
if [ -n "$victim" ] && [ $rc -eq 3 ] && grep -q "swarm run: the run is DEGRADED: .*vehicle 3 lost from t = " "$tmp/frozen_past.log" &&
   grep -qE "${L}swarm_agent: failed: agent 3: the run is over by the clock \(its last step, t = 10.00 s, was due [0-9.]+ s ago at 1x real time\), and .* left without a done this agent heard" "$tmp/frozen_past/logs/agent3.log" &&
   ! grep -qE "${L}swarm_[a-z]+: failed:" "$tmp/frozen_past/logs/"{plant,leader,monitor,agent1,agent2,agent4,agent5}.log; then
  ok "an agent frozen past the end of the run says on waking that the run is over by the clock: exit 3 ($(grep -oE 'was due [0-9.]+ s ago' "$tmp/frozen_past/logs/agent3.log"))"
else
  bad "agent frozen past the end (pid ${victim:-not found}): exit $rc; agent 3: $(grep -E 'failed|gone|over by' "$tmp/frozen_past/logs/agent3.log" 2>/dev/null | tail -n 2 | cut -c1-300 | tr '\n' ' ')"
fi

# 9h. Real time: kill -9 of agent 3 mid-run. The run goes on without it (the
#     plant holds its last command), its neighbours stop waiting for it within
#     50 ms and drop its edge, the plant counts it lost after 0.3 s without a
#     command; the run ends at the horizon, degraded (exit 3), naming vehicle
#     3 and when it was lost; the survivors are 1, 2, 4, 5; no process is left.
#     With --fatal-loss the same kill ends the run (exit 1) naming agent 3.
# Runs the 20 s scenario at F x real time with the given options into
# $tmp/NAME, kills agent 3 with SIGKILL at t = 5 s; sets rc (the launcher's
# exit) and children. Usage: kill_agent3_at_5s NAME F [OPTION...]
kill_agent3_at_5s() {
  local name=$1 factor=$2
  shift 2
  "$swarm" run "${KILL_SCENARIO:-$tmp/p20.pbtxt}" --agents-per-process 1 --realtime="$factor" "$@" --out "$tmp/$name" > "$tmp/$name.log" 2>&1 &
  launcher=$!
  launched+=("$launcher")
  wait_for_t "$tmp/$name.log" "t =    5"
  children=$(pgrep -P "$launcher" | tr '\n' ' ')
  kill -KILL "$(pgrep -P "$launcher" -f 'swarm_agent --id 3 ')"
  wait "$launcher"
  rc=$?
}
kill_agent3_at_5s rtkill 2
sleep 0.5
left=""
for p in $children; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
survivors=$(python3 -c "import json; print(json.load(open('$tmp/rtkill/summary.json'))['network']['survivors'])" 2>/dev/null)
if [ $rc -eq 3 ] && [ -z "$left" ] && [ "$survivors" = "[1, 2, 4, 5]" ] &&
   grep -q "swarm run: agent 3 was killed by signal 9 .*the run goes on without it" "$tmp/rtkill.log" &&
   grep -q "swarm run: the run is DEGRADED: .*vehicle 3 lost from t = " "$tmp/rtkill.log" &&
   grep -qE "${L}plant: vehicle 3 lost at step [0-9]+ .* the run goes on" "$tmp/rtkill/logs/plant.log" &&
   grep -qE "${L}agent 1: edge to 3 dropped at step" "$tmp/rtkill/logs/agent1.log" &&
   [ "$(wc -l < "$tmp/rtkill/timeseries.csv")" -gt 1500 ]; then
  ok "real time, agent 3 killed -9: the run goes on to the horizon, exit 3 naming vehicle 3 lost ($(grep -o 'vehicle 3 lost from t = [0-9.]* s' "$tmp/rtkill.log")), survivors $survivors, no process left"
else
  bad "real time, agent 3 killed -9: exit $rc, left '$left', survivors '$survivors'; $(grep -E '^swarm run:' "$tmp/rtkill.log" | tail -n 3)"
fi
kill_agent3_at_5s rtfatal 2 --fatal-loss
if [ $rc -eq 1 ] && grep -q "swarm run: agent 3 was killed by signal 9" "$tmp/rtfatal.log" && [ ! -e "$tmp/rtfatal/timeseries.csv" ]; then
  ok "real time with --fatal-loss, agent 3 killed -9: exit 1 naming agent 3, no outputs"
else
  bad "--fatal-loss: exit $rc; $(grep -E '^swarm run:' "$tmp/rtfatal.log" | tail -n 2)"
fi

# 9i. Real time with --restart-agents: agent 3 killed -9 is started again by
#     swarm run and rejoins the running simulation (a new controller); the
#     plant takes it back at its first command; exit 3 naming the loss and the
#     return; vehicle 3 controls again to the horizon. With the actuator
#     limits (docs/actuators.md): the restarted agent starts its rate limits
#     from the inputs the plant holds (its state reports them), so the plant
#     never has to cut one of its commands.
{ cat "$tmp/p20.pbtxt"; echo "actuators { anti_windup: true }"; } > "$tmp/p20act.pbtxt"
KILL_SCENARIO="$tmp/p20act.pbtxt" kill_agent3_at_5s rtre 1 --restart-agents  # 1x: 15 s of wall time to rejoin on a busy host
tail_ok=$(python3 - "$tmp/rtre/timeseries.csv" <<'PY'
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1])))
i = rows[0].index("e3_x")
last = rows[-1]
print("yes" if not math.isnan(float(last[i])) else "no")
PY
)
# The plant counts a vehicle lost after 0.3 s without a command: a restart
# faster than that is no loss to it (only missed commands), and is fine too.
lost_and_back=no
if grep -q "swarm run: the run is DEGRADED: .*vehicle 3 lost from t = [0-9.]* s.*, back at t = " "$tmp/rtre.log" &&
   grep -qE "${L}plant: vehicle 3 back at step" "$tmp/rtre/logs/plant.log"; then
  lost_and_back=yes
elif ! grep -q "vehicle 3 lost" "$tmp/rtre/logs/plant.log" 2>/dev/null && grep -q "swarm run: the run is DEGRADED: .*commands missed" "$tmp/rtre.log"; then
  lost_and_back="never lost (restarted within the plant's loss limit)"
fi
if [ $rc -eq 3 ] && grep -q "swarm run: agent 3 restarted" "$tmp/rtre.log" && [ "$lost_and_back" != no ] && [ "$tail_ok" = yes ] &&
   ! grep -q "beyond the actuator limits" "$tmp/rtre/logs/plant.log"; then
  ok "real time, --restart-agents: agent 3 killed -9, restarted, back ($(lost_and_back_of "$tmp/rtre.log" || echo "$lost_and_back")), controlling at the horizon, no command cut by the plant; exit 3"
else
  bad "--restart-agents: exit $rc, vehicle 3 at the end: $tail_ok, lost and back: $lost_and_back; plant: $(grep -E 'actuator|vehicle 3 (lost|back)' "$tmp/rtre/logs/plant.log" | tr '\n' ' '); $(grep -E '^swarm run:' "$tmp/rtre.log" | tail -n 3)"
fi

# 9d. kill -9 of the plant, the leader and the monitor under the launcher:
#     exit 1 naming the killed process, no process left, no outputs; what the
#     monitor logged before the failure is kept (run.swlog.incomplete) and reads.
for role in plant leader monitor; do
  "$swarm" run "$tmp/p20.pbtxt" --agents-per-process 1 --out "$tmp/k-$role" > "$tmp/k-$role.log" 2>&1 &
  launcher=$!
  launched+=("$launcher")
  wait_for_t "$tmp/k-$role.log" "t =    5"
  children=$(pgrep -P "$launcher" | tr '\n' ' ')
  kill -KILL "$(pgrep -P "$launcher" -f "swarm_$role ")"
  wait "$launcher"
  rc=$?
  sleep 0.3
  left=""
  for p in $children; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
  kept=$("$swarm" log "$tmp/k-$role/run.swlog.incomplete" 2>/dev/null | grep -c telemetry)
  if [ $rc -eq 1 ] && grep -q "^swarm run: $role was killed by signal 9 (SIGKILL)" "$tmp/k-$role.log" && [ -z "$left" ] &&
     no_outputs "$tmp/k-$role" && no_partials "$tmp/k-$role" && [ "${kept:-0}" -gt 100 ]; then
    ok "swarm run, $role killed -9: exit 1, '$(grep "^swarm run: $role" "$tmp/k-$role.log" | cut -c1-90)...', no process left, no outputs, $kept telemetry records kept in run.swlog.incomplete"
  else
    bad "swarm run, $role killed -9: exit $rc, left '$left', $(grep '^swarm run:' "$tmp/k-$role.log" | tail -n 2)"
  fi
done

# 9e. kill -9 of the plant, the leader and the monitor by hand: every other
#     process exits 1 within a few seconds, its last words naming the killed one.
k=0
for role in plant leader monitor; do
  hand_run "$tmp/hk-$role" "hk-$role-$$" $(( 40 + k + $$ % 15 )) "$tmp/p20.pbtxt"
  wait_for_t "$tmp/hk-$role/monitor.log" "t =    5"
  start=$(date +%s%N)
  kill -KILL "${hand_pids[$k]}"
  hand_wait $k
  took=$(( ($(date +%s%N) - start) / 1000000 ))
  unnamed=""
  for f in plant leader monitor agent1 agent2 agent3 agent4 agent5; do
    [ $f = $role ] && continue
    grep -qE "${L}swarm_[a-z]+: failed: .*the $role is gone" "$tmp/hk-$role/$f.log" || unnamed="$unnamed $f"
  done
  # When each named it, from its log's time stamp (runtime::Fail logs where
  # the failure arises, before it publishes and tears down): the first names
  # a dead process 4.2 s after its last heartbeat, 3.2-4.3 s after the kill
  # (measured 3.7-4.3 s); the others relay it at once, or, when they had
  # finished their steps first, after waiting 2 s for the dead monitor to
  # acknowledge their last samples (measured 5.9 s). 8 s leaves a loaded
  # host 2 s more. Exiting takes the teardown on top (acknowledgement waits
  # of up to 2 s each), which a loaded host stretches (9 s in one CI run):
  # 15 s only asks that nobody hangs on.
  named=$(python3 - "$start" "$role" "$tmp/hk-$role" <<'PY'
import datetime, os, re, sys
start_ms, role, d = int(sys.argv[1]) // 1000000, sys.argv[2], sys.argv[3]
worst, who = -1, ""
for f in ["plant", "leader", "monitor"] + ["agent%d" % i for i in range(1, 6)]:
    if f == role: continue
    for line in open(os.path.join(d, f + ".log"), errors="replace"):
        m = re.match(r"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d+)Z \w+ swarm_\w+: failed: .*the %s is gone" % role, line)
        if m:
            t = datetime.datetime.fromisoformat(m.group(1)).replace(tzinfo=datetime.timezone.utc).timestamp() * 1000
            if t - start_ms > worst: worst, who = int(t - start_ms), f
            break
print(worst, who)
PY
)
  named_ms=${named%% *}
  if [ "$codes" = " 1 1 1 1 1 1 1" ] && [ -z "$unnamed" ] && [ "${named_ms:--1}" -ge 0 ] && [ "$named_ms" -lt 8000 ] && [ $took -lt 15000 ] &&
     no_outputs "$tmp/hk-$role/out"; then
    ok "by hand, $role killed -9: the 7 others name the $role within $named_ms ms (last: ${named#* }) and exit 1 within $took ms; no outputs"
  else
    said=""
    for f in $unnamed; do said="$said; $f: $(grep -E 'failed|stopping|error' "$tmp/hk-$role/$f.log" | tail -n 1 | cut -c1-200)"; done
    bad "by hand, $role killed -9: codes$codes after $took ms, all named it after ${named_ms:-?} ms (last: ${named#* }); not naming it:$unnamed$said"
  fi
  k=$((k + 1))
done

# 9f. SIGTERM to the plant by hand: it says so and exits 143; the others exit 1
#     naming it.
hand_run "$tmp/term" "term-$$" $(( 90 + $$ % 10 )) "$tmp/p20.pbtxt"
wait_for_t "$tmp/term/monitor.log" "t =    5"
kill -TERM "${hand_pids[0]}"
wait "${hand_pids[0]}"
rc_plant=$?
hand_wait 0
if [ $rc_plant -eq 143 ] && grep -qE "${L}swarm_plant: plant: stopped by SIGTERM" "$tmp/term/plant.log" &&
   [ "$codes" = " 1 1 1 1 1 1 1" ] && grep -q "plant failed: plant: stopped by SIGTERM" "$tmp/term/agent3.log"; then
  ok "SIGTERM to the plant: it exits 143 saying so; the others exit 1 naming it"
else
  bad "SIGTERM to the plant: exit $rc_plant, others$codes; $(tail -n 1 "$tmp/term/plant.log"); $(tail -n 1 "$tmp/term/agent3.log")"
fi

# 9g. Bad numbers and flags are bad input (exit 2), with nothing written.
sed 's/horizon_s: 100/horizon_s: 1e308/' "$scenario" > "$tmp/huge.pbtxt"
sed 's/physics_step_s: 0.001/physics_step_s: 1e-300/' "$scenario" > "$tmp/tiny.pbtxt"
sed 's/position_m: \[60, 0, -100\]/position_m: [1e300, 0, -100]/' "$scenario" > "$tmp/far.pbtxt"
touch "$tmp/a-file"
wrong=""
expect2() {
  "$@" > "$tmp/e2.out" 2> "$tmp/e2.err"
  local rc=$?
  [ $rc -eq 2 ] && grep -qE -e "$want2" "$tmp/e2.err" || wrong="$wrong [$* -> $rc: $(head -c 150 "$tmp/e2.err")]"
}
want2="huge.pbtxt:[0-9]+: timing.horizon_s"; expect2 "$swarm" validate "$tmp/huge.pbtxt"
expect2 "$swarm" sim "$tmp/huge.pbtxt" --out "$tmp/e2sim"
want2="tiny.pbtxt:[0-9]+: timing.physics_step_s"; expect2 "$swarm" validate "$tmp/tiny.pbtxt"
want2="far.pbtxt:[0-9]+: vehicle\[0\].position_m\[0\]"; expect2 "$swarm" validate "$tmp/far.pbtxt"
expect2 "$build/plant/swarm_plant" --run-id e2 "$tmp/far.pbtxt"
want2="is a folder"; expect2 "$swarm" validate "$src/scenarios"
want2="--out: .*a-file: exists and is not a folder"; expect2 "$swarm" sim "$scenario" --out "$tmp/a-file"
expect2 "$swarm" run "$scenario" --out "$tmp/a-file"
want2="--realtime: expected"
for v in -1 0 abc 1e9; do expect2 "$swarm" run "$scenario" --realtime=$v --out "$tmp/e2run"; done
want2="--step-timeout: expected"; expect2 "$swarm" run "$scenario" --step-timeout -5 --out "$tmp/e2run"
want2="missing --run-id"; expect2 "$build/agents/swarm_agent" --id 1 "$scenario"
want2="SWARM_DDS_DOMAIN"; expect2 env SWARM_DDS_DOMAIN=abc "$build/leader/swarm_leader" --run-id e2 "$scenario"
if [ -z "$wrong" ] && [ ! -e "$tmp/e2sim" ] && [ ! -e "$tmp/e2run" ]; then
  ok "out-of-range numbers, bad flags and bad --out are bad input: exit 2 with the file, line and field, nothing written"
else
  bad "bad input not refused as expected:$wrong"
fi

# 9j. A full disk: the run fails (exit 1), naming the file and the cause, and
#     leaves neither timeseries.csv nor summary.json (a 1 MiB tmpfs; root).
full="$tmp/full"
mkdir -p "$full"
if mount -t tmpfs -o size=1m swarm-it-full "$full" 2>/dev/null; then
  "$swarm" run "$scenario" --out "$full/run" > "$tmp/full.out" 2>&1
  rc=$?
  if [ $rc -eq 1 ] &&
     grep -qE "cannot write $full/run/(run\.swlog|timeseries\.csv)\.partial: No space left on device" "$tmp/full.out" &&
     [ ! -e "$full/run/timeseries.csv" ] && [ ! -e "$full/run/timeseries.csv.partial" ] &&
     [ ! -e "$full/run/summary.json" ]; then
    ok "a full disk fails the run (exit 1) naming the file and 'No space left on device', with no result left"
  else
    bad "full disk: exit $rc, $(grep -m1 'cannot write' "$tmp/full.out"), files: $(ls "$full/run" | tr '\n' ' ')"
  fi
  umount "$full"
else
  echo "SKIP: 9j (cannot mount a tmpfs here)"
fi

# 10. Impaired scenarios in lockstep: the DDS run equals the engine. Besides
#     the two shipped ones, 20 s of the paper with every impairment at once:
#     jitter (messages overtake), loss, a range shorter than the 2-3 spacing,
#     a bursty link, leader latency (nobody controls at first) and loss, a
#     freeze, a fail and rejoin, a cut and a leader loss.
sed 's/horizon_s: 100/horizon_s: 20/; s/name: "paper"/name: "impaired"/' "$scenario" > "$tmp/impaired.pbtxt"
cat >> "$tmp/impaired.pbtxt" <<'EOF'
network {
  seed: 7
  link { latency_s: 0.03 jitter_s: 0.02 loss: 0.1 range_m: 70 }
  edge { from: 2 to: 4 link { bursty { p_good_bad: 0.05 p_bad_good: 0.3 loss_bad: 0.9 } } }
  leader { latency_s: 0.02 loss: 0.05 }
  leader_to { to: 5 link { latency_s: 0.04 jitter_s: 0.03 } }
  max_age_s: 0.15
}
faults {
  freeze { vehicle: 2 from_s: 3 to_s: 5 }
  fail { vehicle: 4 t_s: 6 }
  rejoin { vehicle: 4 t_s: 9 }
  cut { a: 1 b: 3 from_s: 10 to_s: 12 }
  leader_loss { vehicle: 5 from_s: 13 to_s: 15 }
}
EOF
for sc in paper_lossy paper_vehicle_loss impaired; do
  file="$src/scenarios/$sc.pbtxt"
  [ "$sc" = impaired ] && file="$tmp/impaired.pbtxt"
  "$swarm" sim "$file" --out "$tmp/$sc-sim" > /dev/null 2>&1 || bad "swarm sim $sc failed"
  for layout in 1 5; do
    out="$tmp/$sc-dds$layout"
    "$swarm" run "$file" --agents-per-process $layout --out "$out" > "$out.log" 2>&1
    rc=$?
    same=$(python3 - "$tmp/$sc-sim/summary.json" "$out/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
print("yes" if a["network"] == b["network"] and a["fleet"] == b["fleet"] and a["assumptions"] == b["assumptions"] else "no")
PY
)
    if [ $rc -eq 0 ] && cmp -s "$tmp/$sc-sim/timeseries.csv" "$out/timeseries.csv" &&
       cmp -s "$tmp/$sc-sim/network.csv" "$out/network.csv" && [ "$same" = yes ]; then
      ok "$sc over DDS ($layout agent(s) per process): exit 0, timeseries.csv, network.csv, the network figures and the assumptions' check equal swarm sim's"
    else
      bad "$sc over DDS ($layout per process): exit $rc, network figures equal: $same; $(tail -n 2 "$out.log")"
    fi
  done
done
if python3 - "$src/docs/summary.schema.json" "$tmp/impaired-dds1/summary.json" "$tmp/paper_vehicle_loss-dds5/summary.json" <<'PY'
import json, sys
import jsonschema
schema = json.load(open(sys.argv[1]))
for f in sys.argv[2:]:
    jsonschema.validate(json.load(open(f)), schema)
PY
then
  ok "the network sections of impaired runs' summary.json are valid against docs/summary.schema.json"
else
  bad "an impaired run's summary.json is not valid against docs/summary.schema.json"
fi
# 10b. Dryden turbulence (docs/wind.md): the plant's gusts are the engine's,
# bit for bit (20 s of scenarios/paper_turbulence.pbtxt, the default layout).
# sim_equals_run NAME WHAT: $tmp/NAME.pbtxt by swarm sim and by swarm run
# (default layout): the run exits 0 and its timeseries.csv is sim's bit for bit.
sim_equals_run() {
  local name=$1 what=$2 rc
  "$swarm" sim "$tmp/$name.pbtxt" --out "$tmp/$name-sim" > /dev/null 2>&1 || bad "swarm sim $what failed"
  "$swarm" run "$tmp/$name.pbtxt" --out "$tmp/$name-dds" > "$tmp/$name-dds.log" 2>&1
  rc=$?
  # The check of Eqs. 38-39 (summary.json's assumptions): the monitor's, on
  # the plant's truth, is the engine's.
  local held
  held=$(jq -c '[.assumptions.held, (.assumptions.violations | length)]' "$tmp/$name-dds/summary.json" 2>/dev/null)
  if [ $rc -eq 0 ] && cmp -s "$tmp/$name-sim/timeseries.csv" "$tmp/$name-dds/timeseries.csv" &&
     [ -n "$held" ] && [ "$(jq -S .assumptions "$tmp/$name-sim/summary.json")" = "$(jq -S .assumptions "$tmp/$name-dds/summary.json")" ]; then
    ok "$what over DDS: exit 0, timeseries.csv equal to swarm sim's bit for bit, and the assumptions' check (held, violations: $held)"
  else
    bad "$what over DDS: exit $rc, timeseries equal: $(cmp -s "$tmp/$name-sim/timeseries.csv" "$tmp/$name-dds/timeseries.csv" && echo yes || echo no), assumptions: $held; $(tail -n 2 "$tmp/$name-dds.log")"
  fi
}
sed 's/horizon_s: 100/horizon_s: 20/' "$src/scenarios/paper_turbulence.pbtxt" > "$tmp/turb.pbtxt"
sim_equals_run turb "paper_turbulence (Dryden gusts)"
# 10c. The implicit super-twisting controller (core/implicit_super_twisting.h)
# keeps state across periods and weighs its input by h_ii from the graph:
# over DDS its run is the engine's bit for bit (20 s of the paper scenario).
sed 's/  type: LPF_SMC/  type: IMPLICIT_SUPER_TWISTING/; s/horizon_s: 100/horizon_s: 20/' "$src/scenarios/paper.pbtxt" > "$tmp/ist.pbtxt"
sim_equals_run ist "implicit_super_twisting"
# 10d. Sensor noise, holds and biases (core/sensors.h) are drawn in each agent
# process as in the engine: 20 s of scenarios/paper_sensors.pbtxt bit for bit.
sed 's/horizon_s: 100/horizon_s: 20/' "$src/scenarios/paper_sensors.pbtxt" > "$tmp/sens.pbtxt"
sim_equals_run sens "paper_sensors (noisy, held and biased sensors)"
# 10e. Actuator limits (core/actuators.h): each agent limits its own command
# from its last one and unwinds its controller's state, the plant limits what
# it flies; 20 s of paper_actuators with the super-twisting controller (its
# integral is the state the anti-windup holds; cut 0.9 s per vehicle) equal
# the engine bit for bit, and the plant never had to cut a command itself.
sed 's/  type: LPF_SMC/  type: SUPER_TWISTING/; s/horizon_s: 100/horizon_s: 20/' "$src/scenarios/paper_actuators.pbtxt" > "$tmp/act.pbtxt"
sim_equals_run act "paper_actuators (bounds, rates, anti-windup)"
sat=$(python3 -c "import json; print(json.load(open('$tmp/act-dds/summary.json'))['fleet']['mean_saturated_s'])" 2>&1)
if python3 -c "import sys; sys.exit(0 if float('$sat') > 0.1 else 1)" 2>/dev/null &&
   ! grep -q "beyond the actuator limits" "$tmp/act-dds/logs/plant.log"; then
  ok "paper_actuators over DDS: commands cut $sat s per vehicle, by the agents; the plant cut none"
else
  bad "paper_actuators over DDS: mean_saturated_s '$sat'; plant: $(grep 'actuator' "$tmp/act-dds/logs/plant.log")"
fi
# 10f. Wind fixed in NED (core/wind_field.h): the plant flies every vehicle
# in the steady wind and through the gust at its own position; 20 s of
# paper_wind with the gust's front moved to 500 m (met at 8-10 s) equal the
# engine bit for bit.
sed 's/horizon_s: 100/horizon_s: 20/; s/start_m: 1500/start_m: 500/' "$src/scenarios/paper_wind.pbtxt" > "$tmp/wind.pbtxt"
sim_equals_run wind "paper_wind (steady wind, a gust front crossed by each vehicle)"
vl="$tmp/paper_vehicle_loss-dds1/logs"
if grep -qE "${L}agent 3: failed: .* from step 4000$" "$vl/agent3.log" &&
   grep -qE "${L}agent 3: rejoins .* from step 7000$" "$vl/agent3.log" &&
   grep -qE "${L}agent 1: edge to 3 dropped at step 4010" "$vl/agent1.log" &&
   grep -qE "${L}agent 5: edge to 3 back at step 7000" "$vl/agent5.log" &&
   grep -qE "${L}monitor: the live graph was split" "$vl/monitor.log" &&
   [ "$(grep -c 'rejoins' "$vl/agent3.log")" = 1 ]; then
  ok "paper_vehicle_loss: agent 3's failure and rejoin, its neighbours' edge drops and recoveries and the split graph are logged once each"
else
  bad "paper_vehicle_loss logs: $(grep -hE 'failed|rejoins|edge to 3|split' "$vl"/*.log | head -n 6)"
fi

# 8. Nothing left the machine.
sent=$(eth0_watch_count)
if [ "$sent" = "none" ]; then
  echo "SKIP: no eth0 to watch"
elif [ "$sent" = 0 ]; then
  ok "no packet left by eth0 during the DDS runs ($(eth0_watch_what))"
else
  bad "$sent $(eth0_watch_what) during the DDS runs"
fi
eth0_watch_stop

echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
