#!/usr/bin/python3
"""Issue 14: the Foxglove WebSocket protocol of `hdrive dashboard`, and a client that stops reading.

  test_foxglove.py BIN NODE JS_DIR WORK DOMAIN

A realtime graph (logger, sim, supervisor, servo, telemetry; DDS over UDP) runs the circle;
`hdrive dashboard` attaches to its domain with small per-client buffers (--client-sndbuf,
--client-queue) so that a client which stops reading fills them within seconds.

1. Stalled client: a raw socket (SO_RCVBUF 4 KiB set before connect) does the WebSocket upgrade of
   the page's /ws and never reads again. It must stay connected with drops counted for it alone
   (/stats, the exit summary), while tests/js/dashboard_stream.mjs, a normal client, receives
   every telemetry message the server broadcast (consecutive batch numbers, no drops in /stats).
2. tests/js/foxglove_client.mjs (@foxglove/ws-protocol from npm) connects with the subprotocol,
   gets serverInfo (capability parameters) and the channels (json, jsonschema), subscribes to
   hdrive/telemetry and decodes samples (fields finite, t and seq advancing, at most 60 Hz), reads
   parameters, sets servo.crossover_hz (accepted: parameterValues carries the value in force) and
   an out-of-bounds value (refused with the rule's message; the value in force unchanged), and
   unsubscribes (nothing arrives after a later round trip).
3. hdrive param (the same client code) reads the value set and is refused the same way; the run
   log's parameter_change holds the accepted set, asked by the Foxglove client, and not the
   refused value. With --token, a Foxglove upgrade without it is refused (401).
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from graph_lib import Checks, Graph, Log, wait_until, websocket_upgrade  # noqa: E402
from test_dashboard import http_status, start_dashboard, start_graph  # noqa: E402

SET_NAME, OK_VALUE, BAD_VALUE = "servo.crossover_hz", 25.0, 500.0  # the table's bounds: [1, 100] Hz
SNDBUF, QUEUE = 8192, 64


def stats(hostport):
    with urllib.request.urlopen("http://%s/stats" % hostport, timeout=10) as r:
        return json.loads(r.read())["clients"]


def stalled_client(hostport):
    """Upgrades /ws and then never reads (beyond the 101 answer's headers)."""
    s = websocket_upgrade(hostport, rcvbuf=4096)  # a 4 KiB window: the stall shows within seconds
    return s, "127.0.0.1:%d" % s.getsockname()[1]


def node_json(node, script, *args):
    r = subprocess.run([node, script, *args], capture_output=True, text=True, timeout=600)
    print(r.stderr[-2000:])
    lines = r.stdout.strip().splitlines()
    if r.returncode != 0 or not lines:
        raise AssertionError("%s failed (exit %d): %s %s" % (script, r.returncode, r.stdout[-1000:], r.stderr[-1000:]))
    return json.loads(lines[-1])


def stall_checks(c, node, js, hostport, peer):
    mine = lambda: [x for x in stats(hostport) if x["peer"] == peer]  # noqa: E731
    wait_until("the stalled client's first drops", lambda: mine() and mine()[0]["dropped"] > 0, 120, poll=0.2)
    first = mine()[0]
    seen = node_json(node, os.path.join(js, "dashboard_stream.mjs"), "ws://%s/ws" % hostport, "300")
    print("normal client:", seen)
    later = mine()
    c.check(seen["errors"] == [] and seen["messages"] == 300,
            "a normal client receives 300 telemetry messages meanwhile (%s)" % seen["errors"])
    c.check(seen["batchGaps"] == 0 and seen["firstBatch"] == seen["helloBatch"] + 1 and seen["lastBatch"] - seen["firstBatch"] == 299,
            "its stream has no gaps: batches %s..%s consecutive after hello's %s" % (seen["firstBatch"], seen["lastBatch"], seen["helloBatch"]))
    own = seen.get("clientStats", {})
    c.check(own.get("dropped") == 0 and own.get("sent", 0) > 0, "the server dropped nothing of the normal client's (%s)" % own)
    print("telemetry seq gaps seen by the normal client (DDS, not the server): %d of %d rows" % (seen["seqGaps"], seen["rows"]))
    c.check(len(later) == 1, "the stalled client stays connected (%s)" % later)
    if later:
        c.check(later[0]["dropped"] > first["dropped"] and later[0]["queued"] == QUEUE,
                "its drops are counted for it alone: %d then %d, queue full at %d of %d" %
                (first["dropped"], later[0]["dropped"], later[0]["queued"], QUEUE))


def foxglove_checks(g, c, node, js, hostport, dash_pid):
    seen = node_json(node, os.path.join(js, "foxglove_client.mjs"), "ws://%s/" % hostport, "40", SET_NAME,
                     str(OK_VALUE), str(BAD_VALUE))
    print(json.dumps({k: v for k, v in seen.items() if k != "samples"}, indent=1)[:4000])
    c.check(seen["errors"] == [], "the Foxglove client ran without errors (%s)" % seen["errors"])
    info = seen.get("serverInfo", {})
    c.check("parameters" in info.get("capabilities", []), "serverInfo offers parameters (%s)" % info.get("capabilities"))
    chans = {ch["topic"]: ch for ch in seen.get("channels", [])}
    c.check(sorted(chans) == ["hdrive/event", "hdrive/status", "hdrive/telemetry"], "channels advertised: %s" % sorted(chans))
    ok = all(ch["encoding"] == "json" and ch["schemaEncoding"] == "jsonschema" for ch in chans.values())
    c.check(ok, "every channel json with a jsonschema")
    schema = json.loads(chans["hdrive/telemetry"]["schema"]) if "hdrive/telemetry" in chans else {}
    props = schema.get("properties", {})
    c.check(schema.get("type") == "object" and {"t", "seq", "x", "i_x"} <= set(props),
            "hdrive/telemetry's JSON Schema names its fields (%d properties)" % len(props))
    samples = [s["sample"] for s in seen.get("samples", [])]
    stamps = [int(s["timestamp"]) for s in seen.get("samples", [])]
    c.check(len(samples) == 40, "40 telemetry samples decoded (%d)" % len(samples))
    numeric = [k for k, v in props.items() if v["type"] in ("number", "integer")]
    finite = all(isinstance(s.get(k), (int, float)) and math.isfinite(s[k]) for s in samples for k in numeric)
    c.check(samples != [] and finite and set(samples[0]) == set(props),
            "every sample has the schema's fields, all finite numbers")
    ts = [s["t"] for s in samples]
    seqs = [s["seq"] for s in samples]
    steps = [b - a for a, b in zip(ts, ts[1:])]
    c.check(steps != [] and all(d > 0 for d in steps) and all(b > a for a, b in zip(seqs, seqs[1:])),
            "t and seq advance: t %s -> %s, seq %s -> %s" % (ts[:1], ts[-1:], seqs[:1], seqs[-1:]))
    # The dashboard sends a sample only once its t is 1/60 s past the last one sent.
    c.check(steps != [] and min(steps) >= 1 / 60 - 1e-9, "at most 60 Hz: smallest step of t %.4f s" % min(steps or [0]))
    c.check(all(b > a for a, b in zip(stamps, stamps[1:])), "messageData timestamps increase")
    got = {p["name"]: p["value"] for p in seen.get("got", [])}
    c.check(set(got) == {SET_NAME, "supervisor.k0"} and all(isinstance(v, (int, float)) for v in got.values()),
            "getParameters answers both names (%s)" % got)
    c.check(len(seen.get("all", [])) >= 18 and "telemetry.rate" in seen.get("all", []),
            "getParameters of none lists every service's parameters (%d)" % len(seen.get("all", [])))
    set_ok = {p["name"]: p["value"] for p in seen.get("setOk", [])}
    c.check(set_ok == {SET_NAME: OK_VALUE}, "setParameters %s=%g answers the value in force (%s)" % (SET_NAME, OK_VALUE, set_ok))
    set_bad = {p["name"]: p["value"] for p in seen.get("setBad", [])}
    bad_msgs = [s["message"] for s in seen.get("badStatuses", []) if s["level"] == 2]
    c.check(set_bad == {SET_NAME: OK_VALUE}, "setParameters %s=%g: the value in force stays %g (%s)" % (SET_NAME, BAD_VALUE, OK_VALUE, set_bad))
    c.check(any("refused (out_of_bounds)" in m and "crossover_hz" in m for m in bad_msgs),
            "the refusal comes as an error status with the rule's message (%s)" % bad_msgs)
    c.check(seen.get("afterRoundTrip", 1) == 0, "nothing arrives for the subscription after unsubscribe (%s in flight, %s after)" %
            (seen.get("inFlightAtUnsubscribe"), seen.get("afterRoundTrip")))
    return "foxglove (dashboard %d)" % dash_pid


def main():
    bin_dir, node, js, work, domain = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5])
    shutil.rmtree(work, ignore_errors=True)
    os.environ["HDRIVE_SHM"] = "off"  # DDS over UDP: no RouDi needed
    g = Graph(bin_dir, work, domain)
    c = Checks("foxglove")
    sock = None
    try:
        db = start_graph(g, c)
        for cmd in (["enable"], ["start", "periodic"]):
            code, out = g.hdrive("cmd", *cmd, timeout=60)
            c.check(code == 0, "hdrive cmd %s (%s)" % (" ".join(cmd), out.strip()[-200:]))
        hostport, dash = start_dashboard(g, "dashboard", "--client-sndbuf", str(SNDBUF), "--client-queue", str(QUEUE))
        sock, peer = stalled_client(hostport)  # kept open, unread, until the dashboard's exit summary
        stall_checks(c, node, js, hostport, peer)
        who = foxglove_checks(g, c, node, js, hostport, dash.pid)
        # hdrive param shares the dashboard's client code (param_client.h): it sees the change too.
        code, out = g.hdrive("param", "get", "servo", "crossover_hz", timeout=60)
        c.check(code == 0 and "servo.crossover_hz = 25 Hz" in out, "hdrive param get sees the Foxglove set (%s)" % out.strip())
        code, out = g.hdrive("param", "set", "servo", "crossover_hz", "500", timeout=60)
        c.check(code == 1 and "refused (out_of_bounds): crossover_hz:" in out, "hdrive param set 500: refused, exit 1 (%s)" % out.strip())
        g.stop("dashboard")
        summary = [line for line in g.output("dashboard").splitlines() if peer in line]
        print("exit summary:", summary)
        m = re.search(r"(\d+) dropped", summary[0]) if summary else None
        c.check(m is not None and int(m.group(1)) > 0, "the exit summary reports the stalled client's drops (%s)" % summary)
        for s in ("servo", "supervisor", "sim", "telemetry", "logger"):
            g.stop(s)
        rows = Log(db).rows("SELECT sample, service, name, old_value, new_value, who FROM parameter_change ORDER BY rowid")
        print("parameter_change:", rows)
        service, name = SET_NAME.split(".")
        c.check([r for r in rows if (r[1], r[2], r[4], r[5]) == (service, name, OK_VALUE, who)] != [],
                "run log: %s changed to %g, asked by '%s'" % (SET_NAME, OK_VALUE, who))
        c.check(all(r[4] != BAD_VALUE for r in rows), "run log: the refused %g is not there" % BAD_VALUE)
        # The token rule holds for Foxglove's upgrade too (its subprotocol offered, no token).
        hostport, _ = start_dashboard(g, "dashboard-token", "--bind", "0.0.0.0", "--token", "s3cret")
        base = "http://127.0.0.1:%s/" % hostport.rsplit(":", 1)[1]
        upgrade = {"Connection": "Upgrade", "Upgrade": "websocket", "Sec-WebSocket-Version": "13",
                   "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ==", "Sec-WebSocket-Protocol": "foxglove.websocket.v1"}
        c.check(http_status(base, upgrade) == 401, "with --token: a Foxglove upgrade without the token is refused (401)")
        c.check(http_status(base + "?token=wrong", upgrade) == 401, "with --token: a Foxglove upgrade with a wrong token is refused (401)")
        g.stop("dashboard-token")
    except Exception as e:  # noqa: BLE001 - report, clean up, fail
        c.check(False, "%s: %s" % (type(e).__name__, e))
        for name in g.procs:
            print("--- %s output (tail) ---\n%s" % (name, g.output(name)[-2000:]))
    finally:
        if sock is not None:
            sock.close()
        g.close()
    return c.finish()


if __name__ == "__main__":
    sys.exit(main())
