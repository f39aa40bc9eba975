#!/usr/bin/python3
"""check_disk_full.py DB PROBE_JSON: checks a log written by disk_full_probe onto a full
filesystem, in place (the filesystem still full): the file opens read-only as a valid SQLite
database; each table holds exactly the rows the writer reports committed, seq 0..n-1 without a
hole; every row pushed is committed or lost (none dropped); the loss record, in _meta, names
the cause and the path and matches the counts, its first lost row being the one right after the
last committed row."""
import json
import os
import sqlite3
import sys

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def main():
    db_path, probe_json = sys.argv[1], sys.argv[2]
    probe = json.loads(probe_json)
    print("probe:", json.dumps(probe, indent=1))
    check(probe["failure"] == "disk full", f"the writer reports disk full, not {probe['failure']!r}")
    db = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True)
    check(db.execute("PRAGMA integrity_check").fetchone()[0] == "ok", "integrity_check ok")
    meta = dict(db.execute("SELECT key, value FROM _meta"))
    check(meta.get("format") == "hdrive-log 1", "_meta format survives")
    for name, t in probe["tables"].items():
        seqs = [r[0] for r in db.execute(f'SELECT seq FROM "{name}" ORDER BY rowid')]
        print(f"{name}: pushed {t['pushed']}, committed {t['committed']}, lost {t['lost']}, "
              f"in the file {len(seqs)}, last seq {seqs[-1] if seqs else None}")
        check(t["dropped"] == 0, f"{name}: no row dropped by a full ring ({t['dropped']})")
        check(t["pushed"] == t["committed"] + t["lost"], f"{name}: pushed = committed + lost")
        check(t["committed"] > 0 and t["lost"] > 0, f"{name}: the disk filled mid-run (rows before and after)")
        check(len(seqs) == t["committed"], f"{name}: the file holds the committed rows ({len(seqs)} vs {t['committed']})")
        check(seqs == list(range(len(seqs))), f"{name}: seq contiguous from 0")
    gaps = db.execute("SELECT count(*) FROM _gaps").fetchone()[0]
    loss = probe["loss"]
    check(gaps + loss["gaps_lost"] == probe["gaps_pushed"], f"gaps: {gaps} in the file + {loss['gaps_lost']} lost = "
                                                           f"{probe['gaps_pushed']} pushed")
    check(loss["cause"] == "disk full" and db_path in loss["error"], "the loss names the cause and the path")
    check(loss["rows_lost"] == sum(t["lost"] for t in probe["tables"].values()), "rows_lost is the sum")
    for name, t in probe["tables"].items():
        lt = loss["tables"][name]
        check(lt["committed"] == t["committed"] and lt["lost"] == t["lost"], f"{name}: loss record counts")
        check(lt["first_lost_seq"] == t["committed"], f"{name}: the first lost row follows the last committed one")
    # Nothing else writes to this filesystem: the room the reserve file gives back is there.
    check(probe["loss_recorded"] and "storage_loss" in meta, "the loss record is in _meta")
    if "storage_loss" in meta:
        check(json.loads(meta["storage_loss"]) == loss, "_meta storage_loss is the writer's loss record")
    check(not os.path.exists(db_path + "-reserve"), "the reserve file is gone")
    print("OK" if not failures else f"{len(failures)} check(s) failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
