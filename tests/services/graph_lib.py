"""Helpers for the multi-process graph tests (tests/services) and scripts/soak.

Every process is started in its own session with PR_SET_PDEATHSIG = SIGKILL, so nothing
outlives the test even when the test itself is killed (CTest timeout); Graph.close() stops what
is still running (SIGTERM, then SIGKILL). Assertions read the SQLite run log, never printed text.
"""
import contextlib
import ctypes
import math
import os
import signal
import socket
import sqlite3
import subprocess
import sys
import time

import yaml

SRC = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PARAMS = os.path.join(SRC, "sim", "params", "rigid3-table-4-1.yaml")
W = 2 * math.pi * 0.25  # [rad/s] the circle's rate (section 4.2)
# The per-cycle tables: every sample of the fast path and the plant (docs/log-format.md).
FAST_TABLES = ("measured_state", "current_command", "servo_setpoint", "servo_telemetry",
               "supervisor_telemetry", "plant_truth")

_libc = ctypes.CDLL("libc.so.6", use_errno=True)


def _die_with_parent():
    os.setsid()
    _libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def write_config(path, domain, timing, experiment="periodic", duration=20.0, log="run.db", rate=2000,
                 services=("logger", "sim", "supervisor", "servo"), extra=None, base="sim-graph.yaml",
                 params=PARAMS, graph=None):
    """deploy/BASE with the test's choices; `extra` is merged into services.*, `graph` into graph.
    params=None keeps the base file's services.sim.params, resolved from deploy/ as hdrive launch would."""
    with open(os.path.join(SRC, "deploy", base)) as f:
        root = yaml.safe_load(f)
    if params is None:
        params = os.path.normpath(os.path.join(SRC, "deploy", root["services"]["sim"]["params"]))
    root["transport"]["domain"] = domain
    root["graph"].update({"timing": timing, "experiment": experiment, "duration": duration, "rate": rate})
    root["graph"].update(graph or {})
    root["services"]["logger"]["out"] = os.path.abspath(log)
    root["services"]["logger"]["overwrite"] = True
    root["services"]["sim"]["params"] = params
    root["services"] = {k: v for k, v in root["services"].items() if k in services}
    for name, section in (extra or {}).items():
        root["services"].setdefault(name, {}).update(section)
    with open(path, "w") as f:
        yaml.safe_dump(root, f, sort_keys=False)
    return path


def _check_domain(domain):
    """A test domain whose RTPS ports (7400 + 250 d .. + 249) lie in the kernel's ephemeral range
    can receive another test's data (docs/transport.md, "Domain ids"; hdrive warns the same)."""
    try:
        lo, hi = map(int, open("/proc/sys/net/ipv4/ip_local_port_range").read().split())
    except OSError:
        return
    first = 7400 + 250 * domain
    if first <= hi and lo <= first + 249:
        raise SystemExit(f"test domain {domain}: its ports {first}-{first + 249} lie in the ephemeral "
                         f"port range {lo}-{hi}; choose a domain outside it (docs/transport.md)")


class Graph:
    """Processes of one test, each with its output in WORK/<name>.out."""

    def __init__(self, bin_dir, work, domain):
        _check_domain(domain)
        self.bin, self.work, self.domain = bin_dir, work, domain
        self.procs = {}
        os.makedirs(work, exist_ok=True)

    def start(self, name, argv):
        out = open(os.path.join(self.work, name + ".out"), "w")
        p = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                             preexec_fn=_die_with_parent)
        out.close()
        self.procs[name] = p
        return p

    def service(self, name, config, label=None, args=()):
        return self.start(label or name, [os.path.join(self.bin, "hdrive-" + name), "--config", config,
                                          "--domain", str(self.domain), *args])

    def hdrive(self, *args, timeout=30):
        """Runs an hdrive subcommand on the test's domain; returns (exit code, output)."""
        r = subprocess.run([os.path.join(self.bin, "hdrive"), *args, "--domain", str(self.domain)],
                           capture_output=True, text=True, timeout=timeout, preexec_fn=_die_with_parent)
        return r.returncode, r.stdout + r.stderr

    def kill(self, name, sig=signal.SIGKILL):
        p = self.procs[name]
        if p.poll() is None:
            os.killpg(p.pid, sig)
        p.wait(timeout=20)

    def stop(self, name, timeout=10):
        p = self.procs[name]
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        return p.returncode

    def output(self, name):
        with open(os.path.join(self.work, name + ".out")) as f:
            return f.read()

    def close(self):
        for name, p in reversed(list(self.procs.items())):
            if p.poll() is None:
                with contextlib.suppress(Exception):
                    self.stop(name, timeout=5)


def wait_until(what, predicate, timeout, poll=0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(poll)
    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))


def websocket_upgrade(hostport, rcvbuf=None, timeout=30):
    """A raw WebSocket upgrade of http://HOSTPORT/ws; returns the socket. The 101 answer is read
    byte by byte, so nothing of the frames after it is consumed. `rcvbuf`: SO_RCVBUF set before
    connect (the window offered, for a client that will stop reading)."""
    host, port = hostport.rsplit(":", 1)
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.settimeout(timeout)
    if rcvbuf is not None:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
    s.connect((host, int(port)))
    s.sendall(("GET /ws HTTP/1.1\r\nHost: %s\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n" % hostport).encode())
    head = b""
    while b"\r\n\r\n" not in head:
        chunk = s.recv(1)
        if not chunk:
            raise AssertionError("the WebSocket upgrade was closed: %r" % head)
        head += chunk
    if not head.startswith(b"HTTP/1.1 101"):
        raise AssertionError("the WebSocket upgrade was refused: %r" % head)
    return s


def rss_kib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


class Log:
    """Read-only view of a run log."""

    def __init__(self, path):
        self.path = path
        self.db = sqlite3.connect("file:%s?mode=ro" % path, uri=True)

    def rows(self, sql, *args):
        return self.db.execute(sql, args).fetchall()

    def one(self, sql, *args):
        r = self.db.execute(sql, args).fetchone()
        return r[0] if r is not None and len(r) == 1 else r

    def meta(self, key):
        return self.one("SELECT value FROM _meta WHERE key = ?", key)

    def table_rows(self, table):
        """Every row of a table in seq order, columns in their stored order (exact values)."""
        return self.rows('SELECT * FROM "%s" ORDER BY seq, rowid' % table)

    def gaps(self):
        return self.rows("SELECT topic, t, expected_seq, received_seq FROM _gaps")


class Checks:
    """Collects failures so one run reports every broken property, then exits 1."""

    def __init__(self, name):
        self.name, self.failures, self.passed = name, [], 0

    def check(self, ok, what):
        if ok:
            self.passed += 1
            print("  ok   %s" % what)
        else:
            self.failures.append(what)
            print("  FAIL %s" % what)
        sys.stdout.flush()
        return ok

    def finish(self):
        print("%s: %d passed, %d failed" % (self.name, self.passed, len(self.failures)))
        return 1 if self.failures else 0
