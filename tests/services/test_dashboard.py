#!/usr/bin/python3
"""Issue 14: `hdrive dashboard` in a real browser against a running realtime graph.

  test_dashboard.py BIN NODE DRIVER WORK DOMAIN

The graph (logger, sim, supervisor, servo, telemetry; DDS over UDP) runs idle; `hdrive dashboard`
attaches to its domain; tests/js/dashboard_browser.mjs (puppeteer-core on Debian's Chromium)
opens the page, waits until the plots advance, clicks enable and start periodic and saves
WORK/dashboard.png. While the circle runs, the page's parameter panel sets supervisor k0 to 80
(accepted) and to 5000 (out of bounds: refused, the rule's message shown). Then the page's
answers are judged, and the run log must hold both commands, sent by the dashboard's process, the
supervisor's accepting acks, and the k0 change asked by the dashboard (not the refused value).
Also: off localhost the dashboard refuses to start without --token, and with one refuses every
request without it.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from graph_lib import Checks, Graph, Log, wait_until, write_config  # noqa: E402
from test_graph import REALTIME  # noqa: E402

ENABLE, START = 0, 3  # CommandKind (signals/enums.h)
PARAM = ("supervisor", "k0", 80.0, 5000.0)  # a live gain; its table's bounds are [0, 1000] 1/s
SERVICES = ("logger", "sim", "supervisor", "servo", "telemetry")
# The loops as test_graph.py runs them on this shared machine, with 0.5 s (500 samples) before
# servo and supervisor treat the measured state as missing: a headless Chromium next to the loops
# on 2 loaded cores stalls them for over 100 ms (the loop's timing is not what is tested here).
EXTRA = {**REALTIME, "telemetry": {"rate": 100}}
EXTRA["servo"] = {**REALTIME["servo"], "sample_timeout": 500}
EXTRA["supervisor"] = {**REALTIME["supervisor"], "sample_timeout": 500}


def start_dashboard(g, name, *args):
    p = g.start(name, [os.path.join(g.bin, "hdrive"), "dashboard", "--port", "0", "--domain", str(g.domain), *args])
    wait_until("%s listening" % name, lambda: "http://" in g.output(name) or p.poll() is not None, 30, poll=0.1)
    m = re.search(r"http://([^/ ]+)/", g.output(name))
    if not m:
        raise AssertionError("%s did not start: %s" % (name, g.output(name)))
    return m.group(1), p


def http_status(url, headers=None):
    try:
        with urllib.request.urlopen(urllib.request.Request(url, headers=headers or {}), timeout=10) as r:
            return r.status
    except urllib.error.HTTPError as e:
        return e.code


def start_graph(g, c):
    """The realtime graph of SERVICES on g's domain, idle, telemetry flowing; returns its log's path."""
    db = os.path.join(g.work, "rt.db")
    # 1 kHz (the servo needs fs > 20 x its 30 Hz crossover): the browser shares this loaded machine with the loops (the rate is not under test).
    cfg = write_config(os.path.join(g.work, "rt.yaml"), g.domain, "realtime", "periodic", 600.0, db, rate=1000,
                       services=SERVICES, extra=EXTRA)
    for s in SERVICES:
        g.service(s, cfg)
    code, out = g.hdrive("echo", "hdrive/telemetry", "--count", "1", "--timeout", "120", timeout=150)
    if not c.check(code == 0, "the graph runs: hdrive/telemetry flows (%s)" % out.strip()[-200:]):
        raise AssertionError("no graph to test the dashboard against")
    return db


def token_checks(g, c):
    r = subprocess.run([os.path.join(g.bin, "hdrive"), "dashboard", "--bind", "0.0.0.0", "--domain", str(g.domain)],
                       capture_output=True, text=True, timeout=30)
    c.check(r.returncode == 2 and "--token" in r.stderr, "--bind 0.0.0.0 without --token: exit 2, says why (%s)" % r.stderr.strip())
    hostport, _ = start_dashboard(g, "dashboard-token", "--bind", "0.0.0.0", "--token", "s3cret")
    port = hostport.rsplit(":", 1)[1]
    base = "http://127.0.0.1:%s" % port
    c.check(http_status(base + "/") == 401, "with --token: the page without the token is refused (401)")
    c.check(http_status(base + "/?token=wrong") == 401, "with --token: a wrong token is refused (401)")
    c.check(http_status(base + "/stats") == 401, "with --token: /stats without the token is refused (401)")
    c.check(http_status(base + "/ws", {"Connection": "Upgrade", "Upgrade": "websocket", "Sec-WebSocket-Version": "13",
                                       "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ=="}) == 401,
            "with --token: a WebSocket upgrade without the token is refused (401)")
    c.check(http_status(base + "/?token=s3cret") == 200, "with --token: the page with ?token= is served")
    c.check(http_status(base + "/dashboard.js", {"Cookie": "hdrive_token=s3cret"}) == 200, "with --token: the cookie is accepted")
    g.stop("dashboard-token")


def main():
    bin_dir, node, driver, work, domain = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5])
    shutil.rmtree(work, ignore_errors=True)
    os.environ["HDRIVE_SHM"] = "off"  # DDS over UDP: no RouDi needed
    g = Graph(bin_dir, work, domain)
    c = Checks("dashboard")
    try:
        db = start_graph(g, c)
        hostport, dash = start_dashboard(g, "dashboard")
        png = os.path.join(work, "dashboard.png")
        r = subprocess.run([node, driver, "http://%s/" % hostport, png, PARAM[0], PARAM[1], "%g" % PARAM[2], "%g" % PARAM[3]],
                           capture_output=True, text=True, timeout=600)
        print(r.stderr[-2000:])
        seen = json.loads(r.stdout.strip().splitlines()[-1])
        print(json.dumps(seen, indent=1)[:4000])
        c.check(r.returncode == 0 and seen["errors"] == [], "the browser ran without errors (%s)" % seen["errors"])
        first, later, running = seen.get("first", {}), seen.get("later", {}), seen.get("running", {})
        c.check(later.get("samples", 0) >= first.get("samples", 0) + 100 and later.get("t", 0) > first.get("t", 0),
                "the plots advance: %s -> %s samples, t %s -> %s" % (first.get("samples"), later.get("samples"), first.get("t"), later.get("t")))
        plots = seen.get("plots", [])
        series = sum(len(p["series"]) for p in plots)
        c.check(series >= 8 and all(p["shown"] > 0 for p in plots),
                "%d series in %d plots, each drawing points (%s)" % (series, len(plots), [p["shown"] for p in plots]))
        long = seen.get("long", {"samples": 0, "plots": []})
        c.check(long["plots"] != [] and all(0 < p["shown"] <= 2 * p["width"] + 2 < long["samples"] for p in long["plots"]),
                "10 min window: %d samples drawn as at most 2 points per pixel (%s)" % (long["samples"], long["plots"]))
        names = sorted(row[0] for row in seen.get("services", []))
        c.check(names == sorted(SERVICES), "the service table lists the five services (%s)" % names)
        rows = seen.get("services", [])
        c.check(len(rows) > 0 and all(row[2] == "active" for row in rows), "every service active in the table")
        for what in ("enable", "start"):
            a = seen.get(what, {})
            c.check(a.get("accepted") is True and "accepted" in a.get("text", ""), "page shows %s accepted (%s)" % (what, a.get("text")))
        c.check(seen.get("state") == "running", "the page shows the supervisor running (%s)" % seen.get("state"))
        row = seen.get("paramRow") or []
        c.check(row[0:1] == [PARAM[1]] and row[2:4] == ["1/s", "[0, 1000]"],
                "the parameter panel shows %s.%s with unit and bounds (%s)" % (PARAM[0], PARAM[1], seen.get("paramRow")))
        ok, bad = seen.get("paramOk", {}), seen.get("paramBad", {})
        c.check(ok.get("accepted") is True and "in force" in ok.get("text", "") and seen.get("paramOkCell") == "%g" % PARAM[2],
                "page: %s = %g accepted, in force, shown as the value (%s; %s)" % (PARAM[1], PARAM[2], ok.get("text"), seen.get("paramOkCell")))
        c.check(bad.get("accepted") is False and "refused (out_of_bounds): %s" % PARAM[1] in bad.get("text", "") and
                seen.get("paramBadCell") == "%g" % PARAM[2],
                "page: %s = %g refused with the rule's message, value unchanged (%s)" % (PARAM[1], PARAM[3], bad.get("text")))
        c.check(os.path.getsize(png) > 10000 if os.path.exists(png) else False, "screenshot saved: %s" % png)
        g.stop("dashboard")
        for s in ("servo", "supervisor", "sim", "telemetry", "logger"):
            g.stop(s)
        log = Log(db)
        cmds = log.rows("SELECT command_id, client_id, kind, argument FROM operator_command ORDER BY rowid")
        print("operator_command:", cmds)
        mine = [x for x in cmds if x[1] == dash.pid]
        c.check([(k, a) for _, _, k, a in mine] == [(ENABLE, ""), (START, "periodic")],
                "run log: the dashboard's process sent enable, then start periodic (%s)" % mine)
        acks = {row[0]: row[1:] for row in log.rows("SELECT command_id, client_id, accepted, reason FROM command_ack")}
        ok = [acks.get(cid) for cid, *_ in mine]
        c.check(len(mine) == 2 and all(a is not None and a[0] == dash.pid and a[1] == 1 for a in ok),
                "run log: command_ack accepts both (%s)" % ok)
        changes = log.rows("SELECT sample, service, name, old_value, new_value, who FROM parameter_change ORDER BY rowid")
        print("parameter_change:", changes)
        who = "hdrive dashboard (pid %d)" % dash.pid
        c.check([x for x in changes if (x[1], x[2], x[4], x[5]) == (PARAM[0], PARAM[1], PARAM[2], who)] != [],
                "run log: %s.%s changed to %g, asked by '%s'" % (PARAM[0], PARAM[1], PARAM[2], who))
        c.check(all(x[4] != PARAM[3] for x in changes), "run log: the refused %g is not there" % PARAM[3])
        running_rows = log.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = 2")
        c.check(running_rows > 0, "run log: the supervisor ran the experiment (%d running rows)" % running_rows)
        token_checks(g, c)
    except Exception as e:  # noqa: BLE001 - report, clean up, fail
        c.check(False, "%s: %s" % (type(e).__name__, e))
        for name in g.procs:
            print("--- %s output (tail) ---\n%s" % (name, g.output(name)[-2000:]))
    finally:
        g.close()
    return c.finish()


if __name__ == "__main__":
    sys.exit(main())
