"""Checks `swarm export RUN_DIR --mcap` against the run, with an independent
MCAP reader (the `mcap` and `mcap-protobuf-support` packages from PyPI):

- every CRC (chunks, data section, summary) is right;
- the channels and schemas are the ones docs/output-format.md lists;
- each channel holds exactly the run's messages: one telemetry message per
  vehicle and row of timeseries.csv (a `swarm sim` run), or, from run.swlog,
  each record the monitor logged on its channel (counted from `swarm log`);
- vehicle 1's telemetry decodes to the very numbers of timeseries.csv;
- /scene has one update per scene period with every UAV where it was.

usage: mcap_check.py RUN_DIR FILE.mcap SWARM [SCENE_RATE_HZ]
Prints one line per check; exits 1 on the first failure.
"""
import collections
import csv
import os
import struct
import subprocess
import sys
import zlib

from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap_protobuf.decoder import DecoderFactory


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    run_dir, path, swarm = sys.argv[1:4]
    rate = float(sys.argv[4]) if len(sys.argv) > 4 else 10.0
    log = os.path.join(run_dir, "run.swlog")
    from_log = os.path.exists(log)

    with open(os.path.join(run_dir, "timeseries.csv")) as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    n = (len(header) - 1) // 27
    col = {name: k for k, name in enumerate(header)}

    # CRCs: a linear pass checks every chunk and the data section; the
    # summary's CRC (footer) is checked here by hand.
    records = list(StreamReader(open(path, "rb"), validate_crcs=True).records)
    data = open(path, "rb").read()
    summary_start, offsets_start, summary_crc = struct.unpack("<QQI", data[-8 - 20:-8])
    if summary_crc == 0 or zlib.crc32(data[summary_start:-8 - 4]) != summary_crc:
        fail("summary CRC wrong or missing")
    print("ok: %d records, CRCs of chunks, data section and summary right" % len(records))

    reader = make_reader(open(path, "rb"), decoder_factories=[DecoderFactory()], validate_crcs=True)
    s = reader.get_summary()
    if s is None:
        fail("no summary")
    topics = {ch.topic: (cid, s.schemas[ch.schema_id]) for cid, ch in s.channels.items()}
    want = {"/uav%d/telemetry" % i: "swarm.runlog.Telemetry" for i in range(1, n + 1)}
    want.update({"/scene": "foxglove.SceneUpdate", "/tf": "foxglove.FrameTransforms"})
    if from_log:
        want.update({"/uav%d/state" % i: "swarm.runlog.VehicleState" for i in range(1, n + 1)})
        want.update({"/status": "swarm.runlog.Status", "/rejected": "swarm.runlog.Record"})
    got = {t: sch.name for t, (cid, sch) in topics.items()}
    if got != want:
        fail("channels %s, expected %s" % (sorted(got.items()), sorted(want.items())))
    if any(sch.encoding != "protobuf" for cid, sch in topics.values()):
        fail("a schema not in protobuf encoding")
    print("ok: %d channels with their protobuf schemas" % len(got))

    counts = s.statistics.channel_message_counts
    count = {t: counts.get(cid, 0) for t, (cid, sch) in topics.items()}
    if sum(count.values()) != s.statistics.message_count:
        fail("statistics: channel counts do not add up to the message count")
    if from_log:
        # What the monitor logged, by record type, counted from `swarm log`.
        expect = collections.Counter()
        out = subprocess.run([swarm, "log", log], check=True, capture_output=True, text=True).stdout
        for line in out.splitlines()[1:]:
            if 'rejected: "' in line:
                expect["/rejected"] += 1
            elif "telemetry {" in line or "state {" in line:
                kind = "telemetry" if "telemetry {" in line else "state"
                vid = int(line.split(kind + " { id: ")[1].split()[0])
                expect["/uav%d/%s" % (vid, kind)] += 1
            elif "status {" in line:
                expect["/status"] += 1
            else:
                fail("unexpected record: " + line[:120])
        for t in want:
            if t in ("/scene", "/tf"):
                continue
            if count[t] != expect[t]:
                fail("%s holds %d messages, run.swlog has %d" % (t, count[t], expect[t]))
        print("ok: every record of run.swlog on its channel (%d telemetry, %d states, %d statuses, %d rejected)" % (
            sum(v for k, v in expect.items() if k.endswith("telemetry")),
            sum(v for k, v in expect.items() if k.endswith("state")), expect["/status"], expect["/rejected"]))
    else:
        for i in range(1, n + 1):
            if count["/uav%d/telemetry" % i] != len(rows):
                fail("/uav%d/telemetry holds %d messages, timeseries.csv has %d rows" % (
                    i, count["/uav%d/telemetry" % i], len(rows)))
        print("ok: %d telemetry messages per vehicle, one per row of timeseries.csv" % len(rows))

    # Vehicle 1's telemetry is timeseries.csv's numbers, exactly.
    by_step = {}
    for _, ch, msg, t in reader.iter_decoded_messages(topics=["/uav1/telemetry"]):
        if msg.log_time != round(t.t_s * 1e9):
            fail("telemetry step %d stamped %d ns, t_s = %r" % (t.step, msg.log_time, t.t_s))
        by_step[t.step] = t
    fields = ["p_m", "pd_m", "e_m", "ec_m", "s", "tau_mps2", "tau_s_mps2", "tau_f_mps2", "u_mps2", "tau_applied_mps2"]
    columns = ["p", "pd", "e", "ec", "s", "tau", "tau_s", "tau_f", "u", "tau_a"]
    for k, row in enumerate(rows):
        t = by_step.get(k)
        if t is None:
            fail("no telemetry of UAV 1 at step %d" % k)
        if float(row[0]) != t.t_s:
            fail("step %d: t %r against %r" % (k, t.t_s, row[0]))
        for fld, c in zip(fields, columns):
            v = getattr(t, fld)
            for a in "xyz":
                if getattr(v, a) != float(row[col["%s1_%s" % (c, a)]]):
                    fail("step %d: %s.%s = %r, timeseries.csv %s" % (k, fld, a, getattr(v, a), row[col["%s1_%s" % (c, a)]]))
    print("ok: UAV 1's telemetry equals timeseries.csv in all %d rows, bit for bit" % len(rows))

    # The scene: one update per scene period and the last step, each UAV at p.
    period = float(rows[1][0]) - float(rows[0][0])
    stride = max(1, round(1.0 / (min(rate, 1.0 / period) * period)))
    steps = [k for k in range(len(rows)) if k % stride == 0 or k == len(rows) - 1]
    scenes = list(reader.iter_decoded_messages(topics=["/scene"]))
    if len(scenes) != len(steps):
        fail("/scene holds %d updates, expected %d" % (len(scenes), len(steps)))
    for (_, _, msg, upd), k in zip(scenes, steps):
        row = rows[k]
        if msg.log_time != round(float(row[0]) * 1e9):
            fail("scene update at %d ns, expected step %d" % (msg.log_time, k))
        ids = [e.id for e in upd.entities]
        if ids != ["uav%d" % i for i in range(1, n + 1)]:
            fail("scene entities %s" % ids)
        for i, e in enumerate(upd.entities, 1):
            p = e.spheres[0].pose.position
            if e.frame_id != "ned" or (p.x, p.y, p.z) != tuple(float(row[col["p%d_%s" % (i, a)]]) for a in "xyz"):
                fail("step %d: UAV %d drawn at %s in %s" % (k, i, (p.x, p.y, p.z), e.frame_id))
            if not e.lines or len(e.lines[0].points) < 1 or not e.cubes or not e.texts:
                fail("step %d: UAV %d without trail, desired position or label" % (k, i))
    tf = list(reader.iter_decoded_messages(topics=["/tf"]))
    if len(tf) != 1 or tf[0][3].transforms[0].child_frame_id != "ned" or tf[0][3].transforms[0].rotation.x != 1.0:
        fail("/tf is not the one world -> ned transform")
    print("ok: %d scene updates (every %d steps), every UAV at its position; /tf world -> ned" % (len(scenes), stride))


if __name__ == "__main__":
    main()
