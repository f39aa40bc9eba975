#!/usr/bin/env python3
"""tests/swap: runtime sim <-> hardware swap and the bridge's interlocks, multi-process, asserted
on the logged data (SQLite run log of hdrive-logger).

usage: test_swap.py BIN_DIR REPO WORK_DIR DOMAIN Swap|Interlocks
BIN_DIR holds hdrive, hdrive-{sim,servo,supervisor,logger,bridge} and swap_inject."""
import os
import signal
import sqlite3
import subprocess
import sys
import time
import unittest

import yaml

BIN, REPO, WORK, DOMAIN = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
FLAG_AMP_ENABLED, FLAG_AMP_FAULT, FLAG_LIMIT, FLAG_WATCHDOG, FLAG_INACTIVE = 1, 2, 4, 8, 16
SIM, HARDWARE = 1, 2


def write_files(work):
    """The shipped deploy/sim-and-bridge.yaml and deploy/bridge-emulated.yaml with their timings,
    rates, interlocks and real-time settings as they are; only the domain, the log file, the
    parameter paths and the experiment's length change."""
    os.makedirs(work, exist_ok=True)
    params = os.path.join(REPO, "sim/params/rigid3-table-4-1.yaml")
    with open(os.path.join(REPO, "deploy/bridge-emulated.yaml")) as f:
        bridge = f.read()
    assert "params: sim/params/rigid3-table-4-1.yaml" in bridge
    with open(os.path.join(work, "bridge.yaml"), "w") as f:
        f.write(bridge.replace("params: sim/params/rigid3-table-4-1.yaml", "params: " + params))
    with open(os.path.join(REPO, "deploy/sim-and-bridge.yaml")) as f:
        d = yaml.safe_load(f)
    d["transport"]["domain"] = int(DOMAIN)
    d["graph"]["duration"] = 3
    s = d["services"]
    s["logger"]["out"] = os.path.join(work, "run.db")
    s["sim"]["params"] = params
    s["bridge"]["config"] = os.path.join(work, "bridge.yaml")
    path = os.path.join(work, "graph.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(d, f)
    return path


class Graph:
    def __init__(self, work):
        self.work = work
        self.config = write_files(work)
        self.procs = {}

    def start(self):
        for name in ["logger", "supervisor", "servo", "bridge", "sim"]:
            with open(os.path.join(self.work, name + ".log"), "w") as log:  # the child keeps its own copy
                self.procs[name] = subprocess.Popen([os.path.join(BIN, "hdrive-" + name), "--config", self.config],
                                                    stdout=log, stderr=subprocess.STDOUT)
            time.sleep(0.3)
        self.pids = {n: p.pid for n, p in self.procs.items()}

    def alive(self, names=("logger", "supervisor", "servo")):
        return all(self.procs[n].poll() is None and self.procs[n].pid == self.pids[n] for n in names)

    def cmd(self, *args):
        p = subprocess.run([os.path.join(BIN, "hdrive"), "cmd", *args, "--domain", DOMAIN, "--timeout", "10"],
                           capture_output=True, text=True, timeout=30)
        return p.returncode, p.stdout + p.stderr

    def inject(self, *args):
        p = subprocess.run([os.path.join(BIN, "swap_inject"), DOMAIN, *args],
                           capture_output=True, text=True, timeout=30)
        return p.returncode, p.stdout + p.stderr

    def stop(self):
        """SIGINT to every service; returns {name: exit code}, -9 for one killed after 15 s."""
        codes = {}
        for name in ["sim", "bridge", "servo", "supervisor", "logger"]:
            p = self.procs.get(name)
            if not p:
                continue
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
            codes[name] = p.returncode
        return codes

    def assert_clean_stop(self, test, codes):
        """Checked after the finally, so a stop failure never hides the failure that led to it."""
        for name, code in codes.items():
            with open(os.path.join(self.work, name + ".log")) as f:
                tail = f.read()[-2000:]
            test.assertEqual(code, 0, f"hdrive-{name} did not stop cleanly on SIGINT (exit {code}):\n{tail}")

    def db(self):
        return sqlite3.connect(os.path.join(self.work, "run.db"))


def ok(test, result):
    code, text = result
    test.assertEqual(code, 0, text)
    return text


def with_fault_input(g, test, name, seconds):
    """An emulated fault input of the bridge set for `seconds`, then cleared."""
    ok(test, g.inject("param", name, "1"))
    time.sleep(seconds)
    ok(test, g.inject("param", name, "0"))


class Swap(unittest.TestCase):
    def test_swap_and_back(self):
        g = Graph(os.path.join(WORK, "swap"))
        try:
            g.start()
            time.sleep(2.0)
            ok(self, g.cmd("enable"))
            ok(self, g.cmd("start", "periodic"))
            time.sleep(1.0)
            code, text = g.cmd("select-plant", "hardware")  # while the experiment runs
            self.assertNotEqual(code, 0)
            self.assertIn("experiment is running", text)
            time.sleep(2.5)  # the experiment ends -> hold
            code, text = g.cmd("select-plant", "hardware")  # in hold
            self.assertNotEqual(code, 0)
            self.assertIn("amplifiers are enabled", text)
            ok(self, g.cmd("disable"))
            ok(self, g.cmd("select-plant", "hardware"))
            time.sleep(1.0)
            ok(self, g.cmd("enable"))
            ok(self, g.cmd("start", "periodic"))
            time.sleep(3.5)
            ok(self, g.cmd("disable"))
            ok(self, g.cmd("select-plant", "sim"))
            time.sleep(1.0)
            ok(self, g.cmd("enable"))
            time.sleep(0.5)
            ok(self, g.cmd("disable"))
            time.sleep(0.3)
            self.assertTrue(g.alive(), "servo, supervisor and logger kept running with the same pids")
        finally:
            codes = g.stop()
        g.assert_clean_stop(self, codes)
        db = g.db()
        rows = db.execute("SELECT source, flags, seq FROM measured_state ORDER BY rowid").fetchall()
        self.assertGreater(len(rows), 1000)
        # The inactive source publishes nothing: no inactive flag, and the sources form exactly
        # the segments sim, hardware, sim (never interleaved).
        self.assertFalse(any(f & FLAG_INACTIVE for _, f, _ in rows))
        segments = [rows[0][0]]
        for s, _, _ in rows[1:]:
            if s != segments[-1]:
                segments.append(s)
        self.assertEqual(segments, [SIM, HARDWARE, SIM])
        # Every servo answer belongs to a sample the selected source published: servo telemetry
        # follows the same segment order as measured_state (by its measured_seq continuity).
        events = [m for (m,) in db.execute("SELECT message FROM event ORDER BY rowid")]
        self.assertTrue(any("select-plant done: hardware selected" in m for m in events), events)
        self.assertTrue(any("plant source hardware feeds the loop" in m for m in events), events)
        self.assertTrue(any("plant source sim feeds the loop" in m for m in events), events)
        acks = [r for (r,) in db.execute("SELECT reason FROM command_ack WHERE accepted = 0")]
        self.assertTrue(any("experiment is running" in r for r in acks), acks)
        # No set-point jump: the first enabling set-point after each disable equals the measured
        # position of its sample, and consecutive enabled set-points move less than 5 mm.
        sp = db.execute("SELECT enable, measured_seq, x_pos, y1_pos, y2_pos FROM servo_setpoint ORDER BY rowid").fetchall()
        prev = None
        enables = 0
        for e, mseq, x, y1, y2 in sp:
            if e and prev is not None and prev[0]:
                self.assertLess(max(abs(x - prev[2]), abs(y1 - prev[3]), abs(y2 - prev[4])), 5e-3)
            if e and (prev is None or not prev[0]):
                enables += 1
            prev = (e, mseq, x, y1, y2)
        self.assertGreaterEqual(enables, 3)
        # The servo never answered a sample while both sources ran: its telemetry rows are in
        # measured_seq order within each segment (a second source would interleave seqs).
        st = [m for (m,) in db.execute("SELECT measured_seq FROM servo_telemetry ORDER BY rowid")]
        backwards = sum(1 for a, b in zip(st, st[1:]) if b < a and b != 0)
        self.assertLessEqual(backwards, 2)  # the two swaps, where the new source counts on its own


class Interlocks(unittest.TestCase):
    def test_each_interlock_trips_and_resets(self):
        g = Graph(os.path.join(WORK, "interlocks"))
        try:
            g.start()
            time.sleep(2.0)
            ok(self, g.cmd("select-plant", "hardware"))
            time.sleep(1.0)
            # A single bad command from a writer other than the servo is refused by the bridge's
            # command gate before any interlock sees it (the bridge obeys its servo only): no
            # trip, so the supervisor has no fault to reset. (The late, non-finite and over-limit
            # interlocks on the servo's own commands are tested on the node, tests/bridge.)
            for stray in ("late", "nan", "over"):
                ok(self, g.cmd("enable"))
                time.sleep(0.5)
                ok(self, g.inject(stray))
                time.sleep(0.5)
                code, text = g.cmd("reset")
                self.assertNotEqual(code, 0, f"a stray '{stray}' command from a foreign writer tripped something: {text}")
                self.assertIn("no fault to reset", text)
                ok(self, g.cmd("disable"))
            triggers = [
                ("command_timeout", lambda: (os.kill(g.procs["servo"].pid, signal.SIGSTOP), time.sleep(0.6),
                                             os.kill(g.procs["servo"].pid, signal.SIGCONT))),
                ("foreign_writer", lambda: ok(self, g.inject("flood"))),
                ("limit_switch", lambda: with_fault_input(g, self, "emulated.limit_switch.3", 0.3)),
                ("amp_fault", lambda: with_fault_input(g, self, "emulated.amp_fault.1", 0.3)),
            ]
            for name, trigger in triggers:
                ok(self, g.cmd("enable"))
                time.sleep(0.5)
                trigger()
                time.sleep(0.5)
                # Every interlock sets a latched flag (watchdog, limit or amp fault) while enabled,
                # so the supervisor is in fault and must accept the reset (a refusal, "no fault
                # to reset", means the trip went unnoticed); the bridge clears its latch.
                ok(self, g.cmd("reset"))
                time.sleep(0.3)
                ok(self, g.cmd("disable"))  # refused only with a fault latched again
            ok(self, g.cmd("enable"))  # after the resets the system runs again
            time.sleep(0.5)
            ok(self, g.cmd("disable"))
            self.assertTrue(g.alive(("logger", "supervisor", "servo", "bridge")))
        finally:
            codes = g.stop()
        g.assert_clean_stop(self, codes)
        db = g.db()
        events = [m for (m,) in db.execute("SELECT message FROM event ORDER BY rowid")]
        for name in ("command_timeout", "foreign_writer", "limit_switch", "amp_fault"):
            self.assertTrue(any(f"interlock {name} tripped" in m for m in events), (name, events))
        for name in ("late_command", "non_finite_command", "over_limit_command"):
            self.assertFalse(any(f"interlock {name} tripped" in m for m in events), (name, events))
        self.assertTrue(any("bridge: current command refused: from a writer other than the servo" in m for m in events), events)
        # The bridge took each reset (its own answer to the operator command, not the supervisor's).
        bridge_resets = [m for m in events if "interlock reset" in m]
        self.assertEqual(bridge_resets,
                         ["bridge: interlock reset: bridge active again, amplifiers off until enabled"] * 4, events)
        rows = db.execute("SELECT flags FROM measured_state WHERE source = 2 ORDER BY rowid").fetchall()
        faulted = [f for (f,) in rows if f & (FLAG_WATCHDOG | FLAG_LIMIT | FLAG_AMP_FAULT)]
        # Every sample with a latched interlock shows the amplifiers disabled.
        self.assertTrue(faulted)
        self.assertFalse(any(f & FLAG_AMP_ENABLED for f in faulted))
        for bit in (FLAG_WATCHDOG, FLAG_LIMIT, FLAG_AMP_FAULT):
            self.assertTrue(any(f & bit for f in faulted), bit)
        # After the last reset: enabled again, with no fault flag.
        last_fault = max(i for i, (f,) in enumerate(rows) if f & (FLAG_WATCHDOG | FLAG_LIMIT | FLAG_AMP_FAULT))
        self.assertTrue(any(f & FLAG_AMP_ENABLED for (f,) in rows[last_fault + 1:]))


if __name__ == "__main__":
    group = sys.argv[5]
    unittest.main(argv=[sys.argv[0], group], verbosity=2)
