#!/usr/bin/python3
"""tests/log: `hdrive log export --format mcap` read back by an independent reader (@mcap/core
from npm, tests/js/mcap_read.mjs: chunk, summary and data-section CRCs, indexed and streamed reads
agreeing) equals the SQLite log: every table a channel with its JSON Schema, every row one message
with every value identical (NaN as null), log time the row's t, the run's _meta and events as
metadata. Two logs: `hdrive simulate` (1 s at 2 kHz: several chunks) and make_mcap_fixture (NaN,
TEXT with a quote and a newline, events).

  test_mcap_export.py HDRIVE MAKE_FIXTURE NODE READER_JS WORKDIR
"""
import json
import math
import os
import shutil
import sqlite3
import subprocess
import sys

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def read_mcap(node, reader, path):
    r = subprocess.run([node, reader, path], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise RuntimeError("mcap_read.mjs failed: " + r.stderr.strip()[-2000:])
    return json.loads(r.stdout)


def same(a, b):
    """A logged value against the decoded one: NULL (a NaN) is null; numbers bit for bit."""
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, float) or isinstance(b, float):
        return float(a) == float(b) or (math.isnan(float(a)) and math.isnan(float(b)))
    return a == b


def compare(db_path, mcap, label):
    db = sqlite3.connect("file:%s?mode=ro" % db_path, uri=True)
    tables = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE '\\_%' ESCAPE '\\' ORDER BY rowid")]
    check(sorted("hdrive/" + t for t in tables) == sorted(mcap["topics"]), "%s: one channel per table (%s)" % (label, sorted(mcap["topics"])))
    total = 0
    for table in tables:
        topic = mcap["topics"].get("hdrive/" + table)
        if topic is None:
            continue
        cols = [r[0] for r in db.execute("SELECT name FROM _columns WHERE topic = ? ORDER BY rowid", (table,))]
        rows = db.execute("SELECT %s FROM \"%s\" ORDER BY rowid" % (", ".join('"%s"' % c for c in cols), table)).fetchall()
        msgs = topic["messages"]
        total += len(msgs)
        check(topic["messageEncoding"] == "json" and topic["schemaEncoding"] == "jsonschema" and
              list(topic["schema"]["properties"]) == cols, "%s: %s: JSON with a JSON Schema of its %d columns" % (label, table, len(cols)))
        check(len(msgs) == len(rows), "%s: %s: %d messages for %d rows" % (label, table, len(msgs), len(rows)))
        bad = [i for i, (row, m) in enumerate(zip(rows, msgs))
               if list(m["data"]) != cols or not all(same(v, m["data"][c]) for v, c in zip(row, cols))]
        check(not bad, "%s: %s: every value identical (%d rows differ, first %s)" % (label, table, len(bad), bad[:3]))
        times = [int(m["logTime"]) for m in msgs]
        want = [round(r[0] * 1e9) if r[0] is not None and r[0] > 0 else 0 for r in rows]
        check(times == want, "%s: %s: log time = t in ns" % (label, table))
    check(int(mcap["statistics"]["messageCount"]) == total, "%s: statistics count %s messages (%d read)" % (label, mcap["statistics"]["messageCount"], total))
    crc = mcap["dataSectionCrc"]
    check(crc["stored"] != 0 and crc["stored"] == crc["computed"], "%s: the data section's CRC matches (%s)" % (label, crc))
    meta = dict(db.execute("SELECT key, value FROM _meta"))
    check(mcap["metadata"].get("hdrive_run") == meta, "%s: the run's _meta as metadata hdrive_run (%d keys)" % (label, len(meta)))
    if "event" in tables:
        events = [r[0] for r in db.execute("SELECT message FROM event ORDER BY rowid")]
        got = [v for _, v in sorted(mcap["metadata"].get("hdrive_events", {}).items())]
        check(got == events, "%s: the events as metadata hdrive_events (%d)" % (label, len(events)))
    db.close()
    return mcap


def main():
    hdrive, make_fixture, node, reader, work = sys.argv[1:6]
    modules = os.path.join(os.path.dirname(reader), "node_modules", "@mcap", "core")
    if not os.path.isdir(modules) or not shutil.which(node):
        print("FAIL no node or no %s: scripts/setup installs nodejs and runs npm ci in tests/js" % modules)
        return 1
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    sim_db = os.path.join(work, "sim.db")
    subprocess.run([hdrive, "simulate", "--duration", "1", "--out", sim_db, "--quiet"], check=True, timeout=120)
    fixture_db = os.path.join(work, "fixture.db")
    subprocess.run([make_fixture, fixture_db], check=True, timeout=60)
    for label, db in (("simulate", sim_db), ("fixture", fixture_db)):
        out = os.path.join(work, label + ".mcap")
        subprocess.run([hdrive, "log", "export", db, "--format", "mcap", "--out", out], check=True, timeout=120)
        mcap = compare(db, read_mcap(node, reader, out), label)
        if label == "simulate":
            check(mcap["chunks"] > 1, "simulate: the messages span several chunks (%d), each indexed" % mcap["chunks"])
        if label == "fixture":
            nulls = [m for m in mcap["topics"]["hdrive/measured_state"]["messages"] if m["data"]["theta"] is None]
            check(len(nulls) == 1 and nulls[0]["data"]["seq"] == 7, "fixture: the NaN sample decodes as null (%d)" % len(nulls))
    # Usage errors say what to do.
    r = subprocess.run([hdrive, "log", "export", sim_db], capture_output=True, text=True)
    check(r.returncode == 2 and "--topic is required for csv and mat" in r.stderr, "csv without --topic: exit 2 and says why")
    print("mcap_export: %d failed" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
