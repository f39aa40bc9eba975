#!/usr/bin/env python3
"""sd_notify without systemd: NOTIFY_SOCKET names a unix datagram socket this test listens on.
A service (hdrive-servo, UDP only, alone on its domain: its loop idles waiting for samples, and
every idle round is loop progress) must send READY=1, then WATCHDOG=1 periodically; none while
the process is stopped (SIGSTOP); pings again after SIGCONT; STOPPING=1 on SIGTERM, exit 0.
Usage: sd_notify_test.py BIN_DIR WORK_DIR DOMAIN"""
import os, signal, socket, subprocess, sys, time

bin_dir, work, domain = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
graph = os.path.join(work, "servo-only.yaml")
with open(graph, "w") as f:
    f.write("transport: {shm: off}\ngraph: {rate: 2000}\nservices:\n  servo: {controller: vimfc, current_limit: 5}\n")
path = os.path.join(work, "notify.sock")
if os.path.exists(path):
    os.unlink(path)
sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
sock.bind(path)
env = dict(os.environ, NOTIFY_SOCKET=path, WATCHDOG_USEC="400000")
env.pop("WATCHDOG_PID", None)
proc = subprocess.Popen([os.path.join(bin_dir, "hdrive-servo"), "--config", graph, "--domain", domain], env=env)
failures = []

def receive(until_s):
    """Messages arriving within until_s seconds."""
    out, end = [], time.monotonic() + until_s
    while time.monotonic() < end:
        sock.settimeout(max(0.01, end - time.monotonic()))
        try:
            out.append(sock.recv(4096).decode())
        except socket.timeout:
            pass
    return out

def wait_for(what, limit_s):
    end = time.monotonic() + limit_s
    seen = []
    while time.monotonic() < end:
        sock.settimeout(max(0.01, end - time.monotonic()))
        try:
            m = sock.recv(4096).decode()
        except socket.timeout:
            break
        seen.append(m)
        if what in m.split("\n"):
            return seen
    failures.append(f"no {what} within {limit_s} s (got {seen})")
    return seen

try:
    first = wait_for("READY=1", 20)
    if first and first[0] != "READY=1":
        failures.append(f"first message is {first[0]!r}, not READY=1")
    pings = [m for m in receive(2.0) if m == "WATCHDOG=1"]
    print(f"running: {len(pings)} WATCHDOG=1 in 2 s (interval 0.4 s)")
    if len(pings) < 2:
        failures.append(f"expected periodic WATCHDOG=1 while the loop runs, got {len(pings)}")
    os.kill(proc.pid, signal.SIGSTOP)
    receive(0.2)  # a ping sent just before the stop may still be queued
    stopped = [m for m in receive(2.0) if m == "WATCHDOG=1"]
    print(f"stopped: {len(stopped)} WATCHDOG=1 in 2 s")
    if stopped:
        failures.append(f"WATCHDOG=1 arrived while the process was stopped ({len(stopped)})")
    os.kill(proc.pid, signal.SIGCONT)
    wait_for("WATCHDOG=1", 5)
    proc.send_signal(signal.SIGTERM)
    wait_for("STOPPING=1", 10)
    code = proc.wait(timeout=15)
    if code != 0:
        failures.append(f"hdrive-servo exit code {code} after SIGTERM")
finally:
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGCONT)
        proc.kill()
        proc.wait()
    sock.close()
    os.unlink(path)

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
