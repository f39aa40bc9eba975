#!/usr/bin/python3
"""Issue 14: `hdrive log play` of a lockstep run (`hdrive simulate`, whose logs equal a lockstep
graph's: services.periodic_lockstep), recorded again by hdrive-logger, gives the same fast-path
tables, value for value. Without --include-commands the topics that drive the rig stay out; an
unknown table is a usage error.

  test_log_play.py BIN WORK DOMAIN
"""
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from graph_lib import Checks, Graph, Log, wait_until, write_config  # noqa: E402

FAST_PATH = ("measured_state", "plant_truth", "current_command", "servo_setpoint", "servo_telemetry", "supervisor_telemetry")


def record_replay(g, c, src, name, play_args):
    db = os.path.join(g.work, name + ".db")
    cfg = write_config(os.path.join(g.work, name + ".yaml"), g.domain, "realtime", log=db, services=("logger",))
    g.service("logger", cfg, label="logger-" + name, args=("--shm", "off"))
    wait_until("the logger", lambda: "recording to" in g.output("logger-" + name), 30, poll=0.1)
    code, out = g.hdrive("log", "play", src, "--shm", "off", *play_args, timeout=120)
    c.check(code == 0, "%s: hdrive log play exit 0 (%s)" % (name, out.strip()[-300:]))
    time.sleep(0.5)
    g.procs["logger-" + name].send_signal(signal.SIGINT)
    g.procs["logger-" + name].wait(timeout=30)
    return Log(db)


def main():
    bin_dir, work, domain = sys.argv[1], sys.argv[2], int(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    g = Graph(bin_dir, work, domain)
    c = Checks("log_play")
    try:
        src = os.path.join(work, "run.db")
        subprocess.run([os.path.join(bin_dir, "hdrive"), "simulate", "--duration", "1", "--out", src, "--quiet"], check=True, timeout=60)
        orig = Log(src)
        # The whole run at twice its pace, commands included: the same six tables.
        again = record_replay(g, c, src, "all", ("--include-commands", "--speed", "2"))
        for table in FAST_PATH:
            a, b = orig.table_rows(table), again.table_rows(table)
            c.check(len(a) == 2000 and a == b, "%s: recorded again identical (%d of %d rows, %d differ)" % (
                table, len(b), len(a), sum(1 for x, y in zip(a, b) if x != y) + abs(len(a) - len(b))))
        c.check(again.gaps() == [], "no sequence gap in the replay's recording (%d)" % len(again.gaps()))
        # As fast as possible, without --include-commands: everything but the rig's commands.
        safe = record_replay(g, c, src, "safe", ("--speed", "0"))
        for table in ("measured_state", "plant_truth", "servo_telemetry", "supervisor_telemetry"):
            c.check(safe.table_rows(table) == orig.table_rows(table), "--speed 0: %s identical" % table)
        for table in ("current_command", "servo_setpoint"):
            n = safe.one('SELECT COUNT(*) FROM "%s"' % table)
            c.check(n == 0, "--speed 0 without --include-commands: no %s replayed (%d rows)" % (table, n))
        code, out = g.hdrive("log", "play", src, "--topics", "current_command", "--shm", "off", "--match-timeout", "0")
        c.check(code == 1 and "left out (it drives the rig): add --include-commands" in out,
                "asking for current_command alone without --include-commands: exit 1, says why (%s)" % out.strip()[-200:])
        code, out = g.hdrive("log", "play", src, "--topics", "nonexistent", "--shm", "off")
        c.check(code == 2 and "has no table nonexistent" in out, "an unknown table: exit 2 naming it (%s)" % out.strip())
    except Exception as e:  # noqa: BLE001 - report, clean up, fail
        c.check(False, "%s: %s" % (type(e).__name__, e))
    finally:
        g.close()
    return c.finish()


if __name__ == "__main__":
    sys.exit(main())
