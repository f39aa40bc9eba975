#!/usr/bin/python3
"""Issue 14: the dashboard as a service of the graph (services: dashboard:, hdrive launch).

  test_dashboard_service.py BIN WORK DOMAIN

1. Refused: `services.dashboard: {bind: 0.0.0.0}` without a token fails `hdrive launch` with exit 2
   and a message naming services.dashboard.bind and the token, before any service starts.
2. Served and stopped with the graph: a realtime graph (logger, sim, supervisor, servo, telemetry,
   dashboard) launched from its file alone (domain and partition only in the file's transport)
   prints the dashboard's URL at the configured port; `/` answers 200 with the page, `/stats` 200
   with JSON; the page's WebSocket gets the graph's service table (the dashboard is on the
   graph's domain and partition). SIGTERM to the launcher stops the dashboard too (exit 0).
3. Not fatal: SIGKILL to the dashboard is reported by the launcher, the graph carries on
   (telemetry still flows, the launcher still runs), and the launcher's exit code after a stop is
   still 0, with a note that the dashboard had stopped.
"""
import json
import os
import re
import signal
import socket
import struct
import sys
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from graph_lib import Checks, Graph, wait_until, websocket_upgrade, write_config  # noqa: E402
from test_graph import REALTIME  # noqa: E402

SERVICES = ("logger", "sim", "supervisor", "servo", "telemetry", "dashboard")
PARTITION = "dashsvc"
# As test_dashboard.py: the loops as test_graph.py runs them, with 0.5 s before a missing sample
# is a fault on this loaded 2-core machine (the loop's timing is not what is tested here).
EXTRA = {**REALTIME, "telemetry": {"rate": 100}}
EXTRA["servo"] = {**REALTIME["servo"], "sample_timeout": 500}
EXTRA["supervisor"] = {**REALTIME["supervisor"], "sample_timeout": 500}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def config(g, name, dashboard, services=SERVICES):
    path = os.path.join(g.work, name + ".yaml")
    write_config(path, g.domain, "realtime", "periodic", 600.0, os.path.join(g.work, name + ".db"), rate=1000,
                 services=services, extra={**EXTRA, "dashboard": dashboard})
    with open(path) as f:  # the partition too comes from the file alone
        text = f.read()
    with open(path, "w") as f:
        f.write(text.replace("transport:\n", "transport:\n  partition: %s\n" % PARTITION, 1))
    return path


def get(url):
    with urllib.request.urlopen(url, timeout=10) as r:
        return r.status, r.headers.get("Content-Type", ""), r.read().decode()


def service_names(hostport, want, statuses=120):
    """The service names of the first `status` message on the page's WebSocket that lists every
    name in `want` (they report one by one after the start), else of the last of `statuses`
    (every 500 ms)."""
    s = websocket_upgrade(hostport)
    buf = b""

    def need(n):
        nonlocal buf
        while len(buf) < n:
            chunk = s.recv(65536)
            if not chunk:
                raise AssertionError("the dashboard closed the WebSocket")
            buf += chunk

    names = []
    while statuses > 0:
        need(2)
        opcode, length = buf[0] & 0x0F, buf[1] & 0x7F
        at = 2
        if length == 126:
            need(4)
            length, at = struct.unpack(">H", buf[2:4])[0], 4
        elif length == 127:
            need(10)
            length, at = struct.unpack(">Q", buf[2:10])[0], 10
        need(at + length)
        body, buf = buf[at:at + length], buf[at + length:]
        if opcode == 1:
            m = json.loads(body)
            if m.get("type") == "status":
                statuses -= 1
                names = sorted(x["name"] for x in m["services"])
                if set(want) <= set(names):
                    break
    s.close()
    return names


def launch(g, label, cfg):
    """hdrive launch CFG (no transport flag: the file's), waiting for the dashboard's URL line."""
    p = g.start(label, [os.path.join(g.bin, "hdrive"), "launch", cfg])
    wait_until("the dashboard's URL", lambda: "[dashboard] hdrive dashboard: http://" in g.output(label) or p.poll() is not None,
               60, poll=0.2)
    out = g.output(label)
    url = re.search(r"\[dashboard\] hdrive dashboard: http://([^/ ]+)/ \(domain (\d+)\)", out)
    pid = re.search(r"started dashboard \(pid (\d+)\)", out)
    if p.poll() is not None or not url or not pid:
        raise AssertionError("hdrive launch did not start the dashboard: %s" % out[-2000:])
    return p, url.group(1), int(url.group(2)), int(pid.group(1))


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open("/proc/%d/stat" % pid) as f:  # a zombie is gone but for its parent's wait
        return f.read().rsplit(")", 1)[1].split()[0] != "Z"


def refused(g, c):
    cfg = config(g, "refused", {"bind": "0.0.0.0"})
    p = g.start("launch-refused", [os.path.join(g.bin, "hdrive"), "launch", cfg])
    code = p.wait(timeout=60)
    out = g.output("launch-refused")
    c.check(code == 2, "bind 0.0.0.0 without a token: hdrive launch exits 2 (%d)" % code)
    c.check("services.dashboard.bind" in out and "token" in out and "refused.yaml" in out,
            "the message names the file, services.dashboard.bind and the token (%s)" % out.strip())
    c.check("started" not in out, "no service was started")


def served_and_stopped(g, c):
    port = free_port()
    cfg = config(g, "served", {"port": port, "client_queue": 64})
    p, hostport, domain, pid = launch(g, "launch-served", cfg)
    c.check(hostport == "127.0.0.1:%d" % port and domain == g.domain,
            "the launcher's output gives the dashboard's URL at the configured port on the graph's domain (%s, domain %d)"
            % (hostport, domain))
    status, ctype, body = get("http://%s/" % hostport)
    c.check(status == 200 and "text/html" in ctype and "<html" in body.lower(), "/ answers 200 with the page (%s)" % ctype)
    status, ctype, body = get("http://%s/stats" % hostport)
    c.check(status == 200 and isinstance(json.loads(body), (dict, list)), "/stats answers 200 with JSON (%s)" % body[:120])
    graph = ("sim", "servo", "supervisor", "logger", "telemetry")
    names = service_names(hostport, graph)
    c.check(set(graph) <= set(names),
            "its WebSocket lists the graph's services: it is on the file's domain and partition (%s)" % names)
    p.send_signal(signal.SIGTERM)
    code = p.wait(timeout=60)
    c.check(code == 0, "SIGTERM to hdrive launch: exit 0 (%d)" % code)
    c.check(not alive(pid), "the dashboard stopped with the graph")
    out = g.output("launch-served")
    c.check("dashboard stopped unexpectedly" not in out and "note:" not in out, "no death reported for a clean stop")


def not_fatal(g, c):
    port = free_port()
    cfg = config(g, "killed", {"port": port})
    p, hostport, _, pid = launch(g, "launch-killed", cfg)
    c.check(get("http://%s/" % hostport)[0] == 200, "the second graph's dashboard serves its page")
    os.kill(pid, signal.SIGKILL)
    wait_until("the launcher to report the dashboard's death",
               lambda: "dashboard stopped unexpectedly" in g.output("launch-killed") or p.poll() is not None, 30, poll=0.1)
    out = g.output("launch-killed")
    c.check("dashboard stopped unexpectedly (killed by signal" in out and "the graph carries on without it" in out,
            "the launcher reports the dashboard's death and that the graph carries on (%s)"
            % [line for line in out.splitlines() if "dashboard stopped" in line])
    code, echo = g.hdrive("echo", "hdrive/telemetry", "--count", "3", "--timeout", "60", "--partition", PARTITION,
                          timeout=90)
    c.check(code == 0 and p.poll() is None, "after it the graph runs on: telemetry flows, the launcher runs (%d)" % code)
    p.send_signal(signal.SIGTERM)
    code = p.wait(timeout=60)
    out = g.output("launch-killed")
    c.check(code == 0, "the launcher's exit code after a stop stays the graph's: 0 (%d)" % code)
    c.check("note: dashboard had stopped during the run" in out, "its summary notes the dashboard's death")


def main():
    bin_dir, work, domain = sys.argv[1], sys.argv[2], int(sys.argv[3])
    g = Graph(bin_dir, work, domain)
    c = Checks("dashboard service")
    try:
        refused(g, c)
        served_and_stopped(g, c)
        not_fatal(g, c)
    finally:
        g.close()
    return c.finish()


if __name__ == "__main__":
    sys.exit(main())
