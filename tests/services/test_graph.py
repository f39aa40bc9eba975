#!/usr/bin/python3
"""The service graph as separate processes (issue 4), one CTest test per group:

  test_graph.py --bin BIN --injector EXE --work DIR --domain N GROUP

Every assertion reads the logger's SQLite file (or, for configurations that are refused before
anything runs, the exit code and the error line). Physics bounds are derived in the comments from
the model, not taken from a previous run; see tests/sim/test_closed_loop.cpp for the in-process
counterparts.
"""
import argparse
import json
import math
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from graph_lib import FAST_TABLES, PARAMS, SRC, W, Checks, Graph, Log, wait_until, write_config  # noqa: E402

STALE, HOLDING = 4, 8  # servo_telemetry status bits (signals/enums.h)
RUNNING = 2            # SupervisorState::running
LIMIT = 5.0            # [A] services.servo.current_limit of deploy/sim-graph.yaml
# Real-time runs share 2 cores with compilers: the loops run SCHED_FIFO as on the rig
# (docs/deployment.md), the logger below them; without it a descheduled sim misses the 10 ms
# sample timeout of servo and supervisor and the graph faults, which is not what is tested here.
REALTIME = {name: {"realtime": {"policy": "fifo", "priority": prio}}
            for name, prio in (("sim", 80), ("servo", 80), ("supervisor", 80), ("logger", 60))}
# The shared CI/VM machine stalls processes for tens of ms: 100 samples (50 ms) before servo and
# supervisor treat the measured state as missing (the default 20 is meant for a real-time PC).
REALTIME["servo"]["sample_timeout"] = 100


# --- lockstep through hdrive launch ------------------------------------------------------------

def launch_lockstep(g, name, experiment, duration, extra=None, **config):
    """hdrive launch of the five-process graph in lockstep; returns the Log. `config`: write_config's
    base and params."""
    db = os.path.join(g.work, name + ".db")
    cfg = write_config(os.path.join(g.work, name + ".yaml"), g.domain, "lockstep", experiment, duration, db, extra=extra,
                       **config)
    p = g.start("launch-" + name, [os.path.join(g.bin, "hdrive"), "launch", cfg, "--domain", str(g.domain)])
    code = p.wait(timeout=600)
    if code != 0:
        print(g.output("launch-" + name))
        raise AssertionError("hdrive launch %s exited %d" % (name, code))
    return Log(db)


def simulate(g, name, experiment, duration, args=(), params=PARAMS):
    db = os.path.join(g.work, name + ".db")
    subprocess.run([os.path.join(g.bin, "hdrive"), "simulate", "--experiment", experiment, "--duration",
                    str(duration), "--params", params, "--out", db, "--overwrite", "--quiet", *args],
                   check=True, timeout=300, stdout=subprocess.DEVNULL)
    return Log(db)


def same_tables(c, a, b, what):
    """The six fast-path tables of two logs hold the same rows, value for value (REAL compares bits)."""
    for table in FAST_TABLES:
        ra, rb = a.table_rows(table), b.table_rows(table)
        if table == "current_command":
            # The servo's last word on SIGTERM (amplifiers off, next seq) reaches the logger or not
            # depending on the stop order; it is not part of the run: compare commands 1..N only.
            n = a.one("SELECT COUNT(*) FROM measured_state")
            ra, rb = ra[:n], rb[:n]
        first = next((i for i, (x, y) in enumerate(zip(ra, rb)) if x != y), None)
        detail = "" if first is None else " (first difference at row %d: %s vs %s)" % (first, ra[first], rb[first])
        c.check(len(ra) == len(rb) and len(ra) > 0 and first is None,
                "%s: %s identical (%d vs %d rows)%s" % (what, table, len(ra), len(rb), detail))


def no_gaps(c, log, what):
    c.check(log.gaps() == [] and log.meta("sequence_gaps") == "0",
            "%s: no sequence gaps (_gaps %s, meta sequence_gaps %s)" % (what, log.gaps()[:3], log.meta("sequence_gaps")))


def all_named(c, log, what):
    """Every event and fault code in the log is one of signals/event_codes.h (the log's _event_codes)."""
    n = log.one("SELECT COUNT(*) FROM event")
    unnamed = log.rows("SELECT DISTINCT code FROM event WHERE code NOT IN (SELECT code FROM _event_codes) UNION "
                       "SELECT DISTINCT fault_code FROM status WHERE fault_code != 0 AND "
                       "fault_code NOT IN (SELECT code FROM _event_codes)")
    c.check(n > 0 and unnamed == [], "%s: all %d events' and every fault's code named in _event_codes (unnamed: %s)"
            % (what, n, unnamed))


def common_lockstep_checks(c, log, duration):
    n = int(round(duration * 2000))
    c.check(log.one("SELECT COUNT(*) FROM measured_state") == n, "every sample of %.0f s logged once (%d)" % (duration, n))
    seqs = log.one("SELECT COUNT(DISTINCT measured_seq) FROM current_command")
    c.check(seqs == n, "one command answers every sample (%d distinct measured_seq)" % seqs)
    no_gaps(c, log, "graph")
    peak = log.one("SELECT MAX(MAX(ABS(i_x), ABS(i_y1), ABS(i_y2))) FROM current_command")
    c.check(peak <= LIMIT, "no command beyond the %.0f A limit (peak %.3f A)" % (LIMIT, peak))
    states = log.rows("SELECT DISTINCT state FROM supervisor_telemetry")
    c.check(states == [(RUNNING,)], "supervisor autostarted and stayed running (states %s)" % states)


def periodic_lockstep(g, c):
    """Periodic experiment (4.1), 40 s lockstep: servo error bounded, outputs on the circle, and the
    link's mean rate tends to the circle's: only viscous friction damps the libration about the
    synchronous rotation (time constant I / c_v = 46 s), so 30..40 s is within a few % of w and its
    RMS deviation from -w is well below that of 10..20 s (e^(-20/46) = 0.65)."""
    duration = 40.0
    log = launch_lockstep(g, "periodic", "periodic", duration)
    common_lockstep_checks(c, log, duration)
    R = 0.2
    # After the transient (t >= 2 s: saturation ends ~0.1 s, the servos recover by ~1.5 s).
    radius = log.one("SELECT MAX(ABS(SQRT(r_x*r_x + r_y*r_y) - ?)) FROM plant_truth WHERE t >= 2", R)
    c.check(radius < 1e-4, "outputs on the circle R = 0.2 m after 2 s (max radius error %.2e m)" % radius)
    phase = log.one("SELECT MAX(SQRT((r_x - ?*sin(?*t))*(r_x - ?*sin(?*t)) + (r_y - ?*cos(?*t))*(r_y - ?*cos(?*t)))) "
                    "FROM plant_truth WHERE t >= 2", R, W, R, W, R, W, R, W)
    c.check(phase < 1e-4, "outputs track r = R (sin wt, cos wt) after 2 s (max %.2e m)" % phase)
    track = log.one("SELECT MAX(SQRT(e_r_x*e_r_x + e_r_y*e_r_y)) FROM supervisor_telemetry WHERE t >= 2")
    c.check(track < 1e-4, "logged tracking error after 2 s below 0.1 mm (%.2e m)" % track)
    servo = log.one("SELECT MAX(MAX(ABS(e_x), ABS(e_y1), ABS(e_y2))) FROM servo_telemetry")
    servo_late = log.one("SELECT MAX(MAX(ABS(e_x), ABS(e_y1), ABS(e_y2))) FROM servo_telemetry WHERE t >= 2")
    # The rig starts 0.165 m from the circle's start; the virtual model cannot lead it by more.
    c.check(servo < 0.2, "servo error bounded over the whole run (%.3e m < 0.2 m)" % servo)
    c.check(servo_late < 1e-5, "servo error after 2 s below 10 um (%.2e m)" % servo_late)

    def window(a, b):
        rows = log.rows("SELECT t, theta, theta_dot FROM plant_truth WHERE t >= ? AND t < ? ORDER BY seq", a, b)
        mean = (rows[-1][1] - rows[0][1]) / (rows[-1][0] - rows[0][0])
        rms = math.sqrt(sum((r[2] + W) ** 2 for r in rows) / len(rows))
        return mean, rms
    mean_early, rms_early = window(10, 20)
    mean_late, rms_late = window(30, 40)
    c.check(mean_late < 0, "the link turns with the clockwise circle (mean rate 30..40 s %.4f rad/s)" % mean_late)
    c.check(abs(abs(mean_late) - W) < 0.05 * W, "mean link rate 30..40 s within 5%% of w = %.4f (%.4f)" % (W, mean_late))
    c.check(rms_late < 0.8 * rms_early, "libration decays: RMS(theta' + w) %.3f (30..40 s) < 0.8 * %.3f (10..20 s)"
            % (rms_late, rms_early))
    same_tables(c, log, simulate(g, "periodic-simulate", "periodic", duration), "graph vs hdrive simulate")
    logged_topics_checks(c, log)


def logged_topics_checks(c, log):
    """The logger records exactly the topics idl/topics.table marks logged, each in its own table
    (read here from the table itself, not from the code derived from it)."""
    logged, unlogged = set(), set()
    with open(os.path.join(SRC, "idl", "topics.table")) as f:
        for line in f:
            cells = [x.strip() for x in line.split("|")]
            if line.startswith("#") or len(cells) != 7:
                continue
            (logged if cells[3] == "yes" else unlogged).add(cells[0][len("hdrive/"):])
    tables = {r[0] for r in log.rows("SELECT name FROM sqlite_master WHERE type = 'table'")}
    c.check(len(logged) >= 15 and logged <= tables, "a table for every logged topic (missing: %s)" % sorted(logged - tables))
    c.check(not (unlogged & tables), "no table for a topic not logged (%s)" % sorted(unlogged & tables))
    # Both were missing from the log before the logger followed the table.
    for table in ("plant_selection", "logger_progress"):
        n = log.one('SELECT COUNT(*) FROM "%s"' % table)
        c.check(n > 0, "%s logged (%d rows)" % (table, n))


def chained_lockstep(g, c):
    """Appendix A's chained form chosen in the deployment file (services.servo.controller: chained),
    20 s lockstep from Figure A.2 (a): the graph logs the samples `hdrive simulate --controller
    chained` computes, and the switch-off (A.1), about 14 s in, leaves the amplifiers off with zero
    current to the end."""
    duration = 20.0
    log = launch_lockstep(g, "chained", "stabilise", duration, extra={"servo": {"controller": "chained"}})
    n = int(round(duration * 2000))
    c.check(log.one("SELECT COUNT(*) FROM measured_state") == n, "every sample of %.0f s logged once" % duration)
    no_gaps(c, log, "graph")
    c.check(log.meta("controller") == "chained", "the log names the controller (%s)" % log.meta("controller"))
    on = log.one("SELECT MAX(t) FROM current_command WHERE enable = 1")
    c.check(on is not None and 1.0 < on < duration - 1.0, "the amplifiers drove, then went off at %s s" % on)
    live = log.one("SELECT COUNT(*) FROM current_command WHERE t > ? AND (enable != 0 OR i_x != 0 OR i_y1 != 0 "
                   "OR i_y2 != 0)", on if on is not None else 0.0)
    after = log.one("SELECT COUNT(*) FROM current_command WHERE t > ?", on if on is not None else 0.0)
    c.check(after > 0 and live == 0, "after the switch-off every command (%d) is off with zero current" % after)
    same_tables(c, log, simulate(g, "chained-simulate", "stabilise", duration, ("--controller", "chained")),
                "graph vs hdrive simulate --controller chained")


def twin_lockstep(g, c):
    """deploy/sim-twin.yaml: the simulator service runs the digital twin of sim/params/rig.yaml
    (tilt4). 10 s of the periodic experiment in lockstep log exactly what `hdrive simulate --plant
    tilt4 --params sim/params/rig.yaml` computes: the twin is deterministic given its noise_seed
    (the noise is the only random input, drawn once per sample in the plant's step)."""
    duration = 10.0
    rig = os.path.join(os.path.dirname(PARAMS), "rig.yaml")
    log = launch_lockstep(g, "twin", "periodic", duration, base="sim-twin.yaml", params=None)
    common_lockstep_checks(c, log, duration)
    # The twin is what ran: its encoders quantise the measured X to whole micrometres (rig.yaml's
    # encoder_x = 1e-6 m); the nominal plant's measured X is not on that grid.
    off_grid = log.one("SELECT MAX(ABS(x * 1e6 - ROUND(x * 1e6))) FROM measured_state")
    c.check(off_grid < 1e-6, "measured x on the 1 um encoder grid (max %.2e counts off)" % off_grid)
    same_tables(c, log, simulate(g, "twin-simulate", "periodic", duration, ("--plant", "tilt4"), params=rig),
                "graph on sim-twin.yaml vs hdrive simulate --params sim/params/rig.yaml")


PLUGIN_GAINS = "{k0: 80, k1: 1600}"
# The plugin's own tunable, scheduled (graph.set_at): supervisor.controller.k0 (docs/controllers.md).
PLUGIN_SET_AT = "2000:supervisor.controller.k0=60"


def controller_plugin_lockstep(g, c):
    """The example controller plugin chosen in the deployment file (services.servo.controller:
    plugin:vimfc_example, its gains in services.servo.controller_config; docs/controllers.md), 4 s
    lockstep: the graph's supervisor loads it (from bin/../lib/hdrive/controllers) and logs what
    `hdrive simulate --controller plugin:vimfc_example --controller-config ...` computes, which is
    what the built-in vimfc computes with the same gains set before the first sample; other gains
    give other commands. The plugin's tunable k0 is scheduled in the file (graph.set_at
    2000:supervisor.controller.k0=60): logged once at sample 2000 as `simulate --set-at` logs it,
    the run equals the built-in's with supervisor.k0=60 at 2000, and leaves the unscheduled plugin
    run at command 2001. A deployment naming a missing plugin is refused before anything starts."""
    duration = 4.0
    plugin = {"servo": {"controller": "plugin:vimfc_example", "controller_config": PLUGIN_GAINS}}
    log = launch_lockstep(g, "plugin", "periodic", duration, extra=plugin, graph={"set_at": [PLUGIN_SET_AT]})
    common_lockstep_checks(c, log, duration)
    c.check(log.meta("controller") == "plugin:vimfc_example" and log.meta("controller_config") == PLUGIN_GAINS,
            "the log names the plugin and its configuration (%s, %s)" % (log.meta("controller"), log.meta("controller_config")))
    plugin_args = ("--controller", "plugin:vimfc_example", "--controller-config", PLUGIN_GAINS)
    sim = simulate(g, "plugin-simulate", "periodic", duration, plugin_args + ("--set-at", PLUGIN_SET_AT))
    same_tables(c, log, sim, "graph vs hdrive simulate --controller plugin:vimfc_example --set-at " + PLUGIN_SET_AT)
    sql = "SELECT t, sample, service, name, old_value, new_value, who FROM parameter_change ORDER BY rowid"
    rows = log.rows(sql)
    c.check(rows == sim.rows(sql) and [r[1:] for r in rows] == [(2000, "supervisor", "controller.k0", 80.0, 60.0, "schedule")]
            and abs(rows[0][0] - 2000 / 2000.0) < 1e-9,
            "the plugin's k0 change logged once at sample 2000, as hdrive simulate logs it (%s)" % rows)
    builtin = simulate(g, "builtin-simulate", "periodic", duration,
                       ("--set-at", "0:supervisor.k0=80", "--set-at", "0:supervisor.k1=1600", "--set-at", "2000:supervisor.k0=60"))
    same_tables(c, sim, builtin, "plugin vs the built-in vimfc with the same gains and the same change at 2000")
    untuned = simulate(g, "plugin-untuned-simulate", "periodic", duration, plugin_args)
    sql = "SELECT measured_seq, i_x, i_y1, i_y2 FROM current_command ORDER BY rowid"
    first = next((x[0] for x, y in zip(log.rows(sql), untuned.rows(sql)) if x != y), None)
    c.check(first == 2001, "the scheduled controller.k0 acts from command 2001 on (first difference from the "
            "unscheduled plugin run: %s)" % first)
    plain = simulate(g, "default-gains-simulate", "periodic", duration)
    # Other gains give another nu from the start sample on, so other set-points and feed-forward for
    # every sample from 1 (lead 1); only the start's clamp at the 5 A limit on all three axes can hide it.
    n = int(round(duration * 2000))
    a = log.rows("SELECT measured_seq, i_x, i_y1, i_y2 FROM current_command ORDER BY rowid LIMIT ?", n)
    b = plain.rows("SELECT measured_seq, i_x, i_y1, i_y2 FROM current_command ORDER BY rowid LIMIT ?", n)
    unclamped = [(x, y) for x, y in zip(a, b) if x[0] >= 1 and not all(abs(v) == LIMIT for v in x[1:] + y[1:])]
    same = [x[0] for x, y in unclamped if x[1:] == y[1:]]
    c.check(len(unclamped) > 0 and same == [], "the configured gains act: each of %d unclamped commands differs from the "
            "default gains' (equal at %s)" % (len(unclamped), same[:5]))
    path = os.path.join(g.work, "missing-plugin.yaml")
    db = os.path.join(g.work, "missing-plugin.db")
    write_config(path, g.domain, "lockstep", log=db, extra={"servo": {"controller": "plugin:no_such_controller"}})
    r = subprocess.run([os.path.join(g.bin, "hdrive"), "launch", path, "--domain", str(g.domain)], capture_output=True,
                       text=True, timeout=30)
    out = r.stdout + r.stderr
    c.check(r.returncode == 2 and path in out and "libhdrive_controller_no_such_controller.so not found" in out
            and "HDRIVE_CONTROLLER_PATH" in out, "a missing plugin: launch exits 2 naming the file and the search (exit %d: %s)"
            % (r.returncode, out.strip()[-300:]))
    c.check(not os.path.exists(db), "a missing plugin: nothing started (no log written)")


def controller_plugin_live(g, c):
    """hdrive param against a running lockstep graph whose supervisor runs the example controller
    plugin (its gains {k0: 80, k1: 1600} from controller_config). `param list supervisor` shows
    the plugin's tunables as controller.k0, controller.k1 with the plugin's unit, bounds, default
    and the configured value in force; the supervisor's own k0 is refused as not_in_use, the
    plugin's tunable outside its bounds, NaN and an unknown one by their rules, each changing
    nothing; then controller.k0 = 60 is set and acknowledged in force from sample S. The log has
    exactly that change at S (who: hdrive param), and the run equals `hdrive simulate --controller
    plugin:vimfc_example --set-at S:supervisor.controller.k0=60` byte for byte."""
    duration = 300.0  # lockstep runs 5-12x real time: leaves the eight calls 25 s or more
    hdrive = os.path.join(g.bin, "hdrive")
    db = os.path.join(g.work, "plugin-live.db")
    cfg = write_config(os.path.join(g.work, "plugin-live.yaml"), g.domain, "lockstep", "periodic", duration, db,
                       extra={"servo": {"controller": "plugin:vimfc_example", "controller_config": PLUGIN_GAINS}})
    launch = g.start("launch-plugin-live", [hdrive, "launch", cfg, "--domain", str(g.domain)])

    def param(*args):
        return subprocess.run([hdrive, "param", *args, "--domain", str(g.domain), "--timeout", "20"],
                              capture_output=True, text=True, timeout=120)

    wait_until("1 s of the run logged", lambda: logged_samples(db) > 2000, 120)
    r = param("list", "supervisor")
    lines = {line.split()[0]: line for line in r.stdout.splitlines() if line.strip()}
    k0 = lines.get("controller.k0", "").split()
    c.check(r.returncode == 0 and len(lines) == 16 and list(lines)[14:] == ["controller.k0", "controller.k1"]
            and k0[1:6] == ["80", "1/s", "[1,", "1000]", "default"] and k0[6] == "100," and k0[7] == "live:",
            "list supervisor: its 14 and the plugin's two, controller.k0 = 80 1/s [1, 1000] default 100, live (%s)"
            % r.stdout.strip().replace("\n", "; "))
    c.check("controller.k1" in lines and lines["controller.k1"].split()[1:3] == ["1600", "1/s^2"],
            "list supervisor: controller.k1 = 1600 1/s^2 (%s)" % lines.get("controller.k1"))
    refusals = [(("k0", "60"), "not_in_use"),
                (("controller.k0", "60", "k1", "900"), "not_in_use"),
                (("controller.k0", "2000"), "out_of_bounds"),
                (("controller.k1", "0.5"), "out_of_bounds"),
                (("controller.k0", "nan"), "not_finite"),
                (("controller.kp", "1"), "unknown_name"),
                (("controller.k0", "60", "controller.k0", "70"), "repeated_name")]
    for args, rule in refusals:
        r = param("set", "supervisor", *args, "--wait")
        c.check(r.returncode == 1 and ("refused (%s)" % rule) in r.stderr,
                "set supervisor %s refused by %s (exit %d: %s)" % (" ".join(args), rule, r.returncode, r.stderr.strip()))
    r = param("get", "supervisor", "controller.k0", "controller.k1", "k0")
    c.check(r.returncode == 0 and "supervisor.controller.k0 = 80 1/s" in r.stdout and "supervisor.controller.k1 = 1600 1/s^2"
            in r.stdout and "supervisor.k0 = 100 1/s" in r.stdout,
            "values unchanged after the refusals (%s)" % r.stdout.strip().replace("\n", "; "))
    r = param("set", "supervisor", "controller.k0", "60", "--wait")
    c.check(r.returncode == 0 and "supervisor.controller.k0 = 60 1/s" in r.stdout, "set acknowledged in force: %s" % r.stdout.strip())
    samples = {int(line.split("from sample ")[1].rstrip(")")) for line in r.stdout.splitlines() if "from sample" in line}
    c.check(len(samples) == 1, "in force from one sample (%s)" % samples)
    S = samples.pop() if len(samples) == 1 else 0
    code = launch.wait(timeout=600)
    c.check(code == 0, "hdrive launch exited 0 (%d)" % code)
    log = Log(db)
    rows = log.rows("SELECT t, sample, service, name, old_value, new_value, who FROM parameter_change ORDER BY rowid")
    c.check([r[1:6] for r in rows] == [(S, "supervisor", "controller.k0", 80.0, 60.0)] and rows[0][6].startswith("hdrive param"),
            "the log has the one change at sample %d, who asked, and nothing of the refused sets (%s)" % (S, rows))
    sim = simulate(g, "plugin-live-set-at", "periodic", duration,
                   ("--controller", "plugin:vimfc_example", "--controller-config", PLUGIN_GAINS,
                    "--set-at", "%d:supervisor.controller.k0=60" % S))
    same_tables(c, log, sim, "graph vs hdrive simulate --set-at %d:supervisor.controller.k0=60" % S)


def constant_lockstep(g, c):
    """Constant experiment (third-order move, 30 s): the outputs rest at the target and the link,
    set spinning by the move, is brought to rest by friction (zero dynamics (3.16)): |theta'|
    small at the end and theta no longer moving over the last 2 s."""
    duration = 30.0
    log = launch_lockstep(g, "constant", "constant", duration)
    common_lockstep_checks(c, log, duration)
    peak_rate = log.one("SELECT MAX(ABS(theta_dot)) FROM plant_truth")
    c.check(peak_rate > 1.0, "the move sets the link spinning (peak |theta'| %.2f rad/s)" % peak_rate)
    ref_end = log.rows("SELECT r_x_ref, r_y_ref FROM supervisor_telemetry ORDER BY seq DESC LIMIT 1")[0]
    late = log.rows("SELECT r_x, r_y, theta, theta_dot, t FROM plant_truth WHERE t >= 28 ORDER BY seq")
    out_err = max(math.hypot(r[0] - ref_end[0], r[1] - ref_end[1]) for r in late)
    c.check(out_err < 1e-5, "outputs at rest on the target over the last 2 s (max %.2e m)" % out_err)
    c.check(abs(late[-1][3]) < 1e-3, "link at rest at the end (|theta'| %.2e rad/s)" % abs(late[-1][3]))
    c.check(abs(late[-1][2] - late[0][2]) < 1e-2, "link angle settled over the last 2 s (moved %.2e rad)"
            % abs(late[-1][2] - late[0][2]))
    servo = log.one("SELECT MAX(MAX(ABS(e_x), ABS(e_y1), ABS(e_y2))) FROM servo_telemetry")
    servo_late = log.one("SELECT MAX(MAX(ABS(e_x), ABS(e_y1), ABS(e_y2))) FROM servo_telemetry WHERE t >= 2")
    c.check(servo < 0.2, "servo error bounded (%.3e m)" % servo)
    c.check(servo_late < 1e-5, "servo error after 2 s below 10 um (%.2e m)" % servo_late)
    same_tables(c, log, simulate(g, "constant-simulate", "constant", duration), "graph vs hdrive simulate")


# Scheduled parameter changes (issue 13): outer-loop gains at sample 2000, the servo's crossover and
# margin at 4000, its current limit at 5000 (all live parameters; the experiment runs throughout).
SCHEDULE = ("2000:supervisor.k0=80", "2000:supervisor.k1=1600", "4000:servo.crossover_hz=40",
            "4000:servo.phase_margin_deg=45", "5000:servo.current_limit=4.5")


def tuning_schedule_lockstep(g, c):
    """A lockstep run with graph.set_at logs what `hdrive simulate` with the same --set-at schedule
    computes, byte for byte: the six fast-path tables and the parameter_change rows (at the samples
    named, old and new values, who). And the schedule acted: the run leaves an unscheduled one at
    command 2001, the first set-point computed with the new gains (from sample 2000, for 2001: lead 1)."""
    duration = 4.0
    log = launch_lockstep(g, "schedule", "periodic", duration, graph={"set_at": list(SCHEDULE)})
    common_lockstep_checks(c, log, duration)
    args = [a for s in SCHEDULE for a in ("--set-at", s)]
    sim = simulate(g, "schedule-simulate", "periodic", duration, args=args)
    same_tables(c, log, sim, "graph vs hdrive simulate with the same schedule")
    sql = "SELECT t, sample, service, name, old_value, new_value, who FROM parameter_change ORDER BY sample, service, name"
    graph_rows, sim_rows = log.rows(sql), sim.rows(sql)
    c.check(graph_rows == sim_rows, "parameter_change identical (graph %s, simulate %s)" % (graph_rows, sim_rows))
    expected = [(2000, "supervisor", "k0", 100.0, 80.0), (2000, "supervisor", "k1", 2500.0, 1600.0),
                (4000, "servo", "crossover_hz", 30.0, 40.0), (4000, "servo", "phase_margin_deg", 40.0, 45.0),
                (5000, "servo", "current_limit", 5.0, 4.5)]
    got = [(r[1], r[2], r[3], r[4], r[5]) for r in graph_rows]
    c.check(got == expected, "every change logged once at its sample (%s)" % got)
    c.check(all(abs(r[0] - r[1] / 2000.0) < 1e-9 and r[6] == "schedule" for r in graph_rows),
            "each change stamped with its sample's time and who asked")
    plain = simulate(g, "plain-simulate", "periodic", duration)
    a = log.rows("SELECT measured_seq, i_x, i_y1, i_y2 FROM current_command ORDER BY rowid")
    b = plain.rows("SELECT measured_seq, i_x, i_y1, i_y2 FROM current_command ORDER BY rowid")
    first = next((x[0] for x, y in zip(a, b) if x != y), None)
    c.check(first == 2001, "the schedule acts from command 2001 on (first difference from an unscheduled run: %s)" % first)
    late = log.one("SELECT MAX(MAX(ABS(i_x), ABS(i_y1), ABS(i_y2))) FROM current_command WHERE measured_seq >= 5000")
    c.check(late <= 4.5, "no command beyond the new 4.5 A limit from sample 5000 (peak %.3f A)" % late)


def live_tuning(g, c):
    """hdrive param against a running lockstep graph (issue 13). Every refusal rule the wire can
    reach is answered with its name and changes nothing; then the servo's crossover and margin are
    set together and acknowledged with the sample S they are in force from. The log has exactly
    those two changes at S; the run equals `hdrive simulate --set-at S:...` byte for byte (the swap
    happened at the boundary before S, nowhere else) and an unchanged run up to S-1; and at S each
    motor's current differs from the unchanged run's by no more than |D_new - D_old| |e_S - e_S-1|
    (ServoFilter::retune; D, the direct feed-through, from `hdrive analyze servo-design`)."""
    # Lockstep runs 5-12x real time here since the logger paces it with a window of 198 samples
    # (docs/transport.md): 400 simulated s leave the dozen hdrive param calls 30 s or more.
    duration = 400.0
    hdrive = os.path.join(g.bin, "hdrive")
    db = os.path.join(g.work, "live.db")
    cfg = write_config(os.path.join(g.work, "live.yaml"), g.domain, "lockstep", "periodic", duration, db)
    launch = g.start("launch-live", [hdrive, "launch", cfg, "--domain", str(g.domain)])

    def param(*args):
        return subprocess.run([hdrive, "param", *args, "--domain", str(g.domain), "--timeout", "20"],
                              capture_output=True, text=True, timeout=120)

    # Past the start's saturation (about 0.1 s) and well inside the run: the bound is about the filter.
    wait_until("2 s of the run logged", lambda: logged_samples(db) > 4000, 120)
    refusals = [(("supervisor", "k0", "0"), "not_hurwitz"),
                (("supervisor", "k0", "100", "k1", "0"), "not_hurwitz"),
                (("servo", "current_limit", "6"), "above_hardware_limit"),
                (("servo", "current_limit", "nan"), "not_finite"),
                (("servo", "gain", "1"), "unknown_name"),
                (("servo", "setpoint_timeout", "2.5"), "wrong_type"),
                (("servo", "crossover_hz", "0.5"), "out_of_bounds"),
                (("supervisor", "circle_radius", "0.1"), "not_while_running"),
                (("servo", "crossover_hz", "40", "current_limit", "6"), "above_hardware_limit")]
    for args, rule in refusals:
        r = param("set", *args, "--wait")
        c.check(r.returncode == 1 and ("refused (%s)" % rule) in r.stderr,
                "set %s refused by %s (exit %d: %s)" % (" ".join(args), rule, r.returncode, r.stderr.strip()))
    r = param("get", "servo", "crossover_hz", "phase_margin_deg", "current_limit")
    c.check(r.returncode == 0 and "servo.crossover_hz = 30 Hz" in r.stdout and "servo.current_limit = 5 A" in r.stdout,
            "servo values unchanged after the refusals (%s)" % r.stdout.strip().replace("\n", "; "))
    r = param("get", "supervisor", "k0", "k1", "circle_radius")
    c.check(r.returncode == 0 and "supervisor.k0 = 100 1/s" in r.stdout and "supervisor.circle_radius = 0.2 m" in r.stdout,
            "supervisor values unchanged after the refusals (%s)" % r.stdout.strip().replace("\n", "; "))
    r = param("set", "servo", "crossover_hz", "40", "phase_margin_deg", "45", "--wait")
    c.check(r.returncode == 0 and "servo.crossover_hz = 40 Hz" in r.stdout, "set acknowledged in force: %s" % r.stdout.strip())
    samples = {int(line.split("from sample ")[1].rstrip(")")) for line in r.stdout.splitlines() if "from sample" in line}
    c.check(len(samples) == 1, "both in force from one sample (%s)" % samples)
    S = samples.pop() if len(samples) == 1 else 0
    r = param("list", "servo")
    c.check(r.returncode == 0 and r.stdout.split("\n")[0].split()[:2] == ["crossover_hz", "40"],
            "list shows the value in force (%s)" % r.stdout.split("\n")[0])
    code = launch.wait(timeout=600)
    c.check(code == 0, "hdrive launch exited 0 (%d)" % code)
    log = Log(db)
    rows = log.rows("SELECT t, sample, service, name, old_value, new_value, who FROM parameter_change ORDER BY rowid")
    c.check([(r[1], r[2], r[3], r[4], r[5]) for r in rows] == [(S, "servo", "crossover_hz", 30.0, 40.0),
                                                              (S, "servo", "phase_margin_deg", 40.0, 45.0)],
            "the log has the two changes at sample %d and nothing of the refused sets (%s)" % (S, rows))
    # A set taken at the boundary between samples S-1 and S (the loop idle between them) carries
    # the t of S-1, one taken on S's arrival the t of S: either is the boundary before S.
    t_S = log.one("SELECT t FROM measured_state WHERE seq = ?", S)
    t_before = log.one("SELECT t FROM measured_state WHERE seq = ?", S - 1)
    c.check(all(r[0] in (t_before, t_S) and r[6].startswith("hdrive param") for r in rows),
            "stamped with the t of the boundary before sample %d (%s or %s) and who asked" % (S, t_before, t_S))
    args = ["--set-at", "%d:servo.crossover_hz=40" % S, "--set-at", "%d:servo.phase_margin_deg=45" % S]
    same_tables(c, log, simulate(g, "live-set-at", "periodic", duration, args=args), "graph vs hdrive simulate --set-at S")
    plain = simulate(g, "live-plain", "periodic", duration)
    sql = "SELECT measured_seq, i_x, i_y1, i_y2 FROM current_command ORDER BY rowid"
    a, b = log.rows(sql), plain.rows(sql)
    first = next((x[0] for x, y in zip(a, b) if x != y), None)
    c.check(first == S, "the currents leave the unchanged run's at sample S = %d (first difference %s)" % (S, first))

    def design(*extra):
        out = subprocess.run([hdrive, "analyze", "servo-design", *extra], capture_output=True, text=True, check=True).stdout
        d = json.loads(out)
        return d["x"]["direct_gain"], d["y"]["direct_gain"]
    d_old, d_new = design(), design("--crossover", "40", "--margin", "45")
    e = {row[0]: row[1:] for row in log.rows(
        "SELECT measured_seq, e_x, e_y1, e_y2 FROM servo_telemetry WHERE measured_seq IN (?, ?)", S - 1, S)}
    i_new = log.rows("SELECT i_x, i_y1, i_y2 FROM current_command WHERE measured_seq = ?", S)[0]
    i_old = plain.rows("SELECT i_x, i_y1, i_y2 FROM current_command WHERE measured_seq = ?", S)[0]
    for m, name in enumerate(("X", "Y1", "Y2")):
        dd = abs(d_new[0 if m == 0 else 1] - d_old[0 if m == 0 else 1])
        bound = dd * abs(e[S][m] - e[S - 1][m]) + 1e-12  # + rounding: ~20 operations on terms below 10 A
        c.check(abs(i_old[m]) < LIMIT and abs(i_new[m]) < LIMIT, "%s not clipped at the swap (%.4f, %.4f A)" % (name, i_old[m], i_new[m]))
        c.check(abs(i_new[m] - i_old[m]) <= bound, "%s: current step at the swap %.3e A <= |D_new - D_old| |de| = %.3e A"
                % (name, abs(i_new[m] - i_old[m]), bound))


def busy_loops(g):
    """Two busy processes loading both CPUs while a lockstep run goes on."""
    hog = "import time\nend = time.monotonic() + 300\nwhile time.monotonic() < end: pass\n"
    return [g.start("hog%d" % i, [sys.executable, "-c", hog]) for i in range(2)]


def repeatable_under_load(g, c):
    """Two 3 s periodic lockstep runs, the second with both CPUs loaded: same rows, and the same as
    hdrive simulate with the same configuration (same --params file)."""
    duration = 3.0
    a = launch_lockstep(g, "quiet", "periodic", duration)
    busy_loops(g)
    b = launch_lockstep(g, "loaded", "periodic", duration)
    for name in ("hog0", "hog1"):
        g.kill(name)
    common_lockstep_checks(c, b, duration)
    same_tables(c, a, b, "run vs run under CPU load")
    same_tables(c, a, simulate(g, "simulate3", "periodic", duration), "graph vs hdrive simulate")


# --- real time, services started one by one -----------------------------------------------------

class Realtime:
    """The realtime graph started service by service (so each can be killed); operated with hdrive cmd."""

    def __init__(self, g, name="rt", duration=600.0, services=("logger", "sim", "supervisor", "servo"), rate=2000, args=None):
        self.g = g
        self.rate = rate
        self.db = os.path.join(g.work, name + ".db")
        self.cfg = write_config(os.path.join(g.work, name + ".yaml"), g.domain, "realtime", "periodic", duration, self.db,
                                rate=rate, extra=REALTIME)
        for s in services:
            g.service(s, self.cfg, args=(args or {}).get(s, ()))

    def cmd(self, *args, expect=0):
        code, out = self.g.hdrive("cmd", *args, "--timeout", "15")
        if code != expect:
            raise AssertionError("hdrive cmd %s: exit %d, expected %d: %s" % (" ".join(args), code, expect, out))
        return out

    def start_experiment(self):
        self.cmd("enable")
        self.cmd("start", "periodic")

    def finish(self):
        for s in ("servo", "supervisor", "sim", "logger"):
            if s in self.g.procs:
                self.g.stop(s)
        return Log(self.db)


def logged_samples(log_path):
    """Rows committed so far by a running logger (0 while the file is not there yet)."""
    try:
        return Log(log_path).one("SELECT COUNT(*) FROM measured_state")
    except Exception:  # noqa: BLE001 - the file or table may not exist yet
        return 0


def wait_logged(rt, n, timeout=30):
    wait_until("%d logged samples" % n, lambda: logged_samples(rt.db) >= n, timeout, poll=0.2)


def kill_supervisor_and_restart(g, c):
    # Over UDP: the restarted supervisor must register with RouDi, and iceoryx 2.0.3's RouDi wedges
    # for good when a process dies holding a publisher port's lock (docs/transport.md, "Known limits").
    os.environ["HDRIVE_SHM"] = "off"
    rt = Realtime(g)
    rt.start_experiment()
    time.sleep(3.0)
    g.kill("supervisor")
    time.sleep(2.0)
    g.service("supervisor", rt.cfg, label="supervisor2")
    rt.cmd("enable")          # the restarted supervisor rejoins: idle, enable works again
    time.sleep(0.5)
    g.stop("supervisor2")
    g.procs["supervisor"] = g.procs.pop("supervisor2")
    log = rt.finish()
    last_sp = log.one("SELECT MAX(measured_seq) FROM servo_setpoint WHERE valid = 1 AND t < "
                      "(SELECT MAX(t) FROM supervisor_telemetry WHERE state = ?)", RUNNING)
    c.check(last_sp is not None and last_sp > 2000, "the experiment ran before the kill (last running set-point at measured seq %s)" % last_sp)
    hold = log.rows("SELECT measured_seq, status FROM servo_telemetry WHERE measured_seq > ? ORDER BY seq", last_sp)
    first_hold = next((s for s, st in hold if st & HOLDING), None)
    c.check(first_hold is not None and first_hold - last_sp <= 40,
            "servo holds within 40 samples of the last set-point (setpoint_timeout 20): first holding at +%s"
            % (None if first_hold is None else first_hold - last_sp))
    # Until the restart the servo holds on every sample and keeps the amplifiers enabled.
    restart_t = log.one("SELECT MIN(t) FROM command_ack WHERE accepted = 1 AND reason LIKE 'enable%' AND "
                        "t > (SELECT MIN(t) FROM command_ack WHERE reason LIKE 'start%')")
    window = log.rows("SELECT m.x, m.y1, m.y2, c.enable, s.status FROM measured_state m JOIN current_command c "
                      "ON c.measured_seq = m.seq JOIN servo_telemetry s ON s.measured_seq = m.seq "
                      "WHERE m.seq >= ? AND m.seq < ? + 3000 ORDER BY m.seq", first_hold or 0, first_hold or 0)
    bad = [(i, r[3], r[4]) for i, r in enumerate(window) if not (r[3] == 1 and r[4] & HOLDING)]
    c.check(len(window) > 2500 and not bad,
            "for 1.5 s after the kill every command enables and holds (%d rows; %d not, first (row, enable, status): %s)"
            % (len(window), len(bad), bad[:3]))
    at_kill = log.rows("SELECT x, y1, y2 FROM measured_state WHERE seq = ?", last_sp)[0]
    # Braking from the circle's speed R w = 0.31 m/s at 5 A (372 N on >= 10 kg) takes < 5 mm.
    dev = max(max(abs(r[i] - at_kill[i]) for i in range(3)) for r in window)
    c.check(dev < 0.02, "the plant stays near where it was (max deviation %.2e m < 2 cm)" % dev)
    settled = window[1000:]
    spread = max(max(r[i] for r in settled) - min(r[i] for r in settled) for i in range(3))
    c.check(spread < 1e-3, "and holds still after 0.5 s (spread %.2e m < 1 mm)" % spread)
    c.check(restart_t is not None, "hdrive cmd enable accepted by the restarted supervisor (ack logged)")
    acks = log.rows("SELECT accepted, state, reason FROM command_ack WHERE t >= ?", restart_t or 0)
    c.check(acks[:1] == [(1, 1, "enable done, state hold")], "restarted supervisor was idle and enable took it to hold: %s" % acks[:1])
    gaps = {r[0] for r in log.gaps()}
    c.check(gaps <= {"servo_setpoint", "supervisor_telemetry"},
            "sequence gaps only on the restarted supervisor's topics (%s)" % sorted(gaps))


def kill_servo(g, c):
    rt = Realtime(g)
    rt.start_experiment()
    time.sleep(3.0)
    g.kill("servo")
    time.sleep(1.0)
    log = rt.finish()
    last = log.one("SELECT MAX(measured_seq) FROM current_command")
    end = log.one("SELECT MAX(seq) FROM plant_truth")
    c.check(last is not None and end > last + 1000, "the sim ran on after the servo's last command (%s, %s)" % (last, end))
    # watchdog_periods = 10: the sim zeroes the currents it holds 10 samples after the last command
    # it applied (plant_truth of sample k shows the currents held after k, so zeros from last + 11);
    # in real time that command may be applied a few samples after the one it answers: 5 slack.
    nonzero = log.rows("SELECT seq, i_x, i_y1, i_y2 FROM plant_truth WHERE seq > ? + 10 + 5 AND "
                       "(i_x != 0 OR i_y1 != 0 OR i_y2 != 0) LIMIT 3", last)
    c.check(nonzero == [], "plant currents exactly 0 from watchdog_periods + 5 samples after the last command: %s" % nonzero)
    before = log.one("SELECT COUNT(*) FROM plant_truth WHERE seq BETWEEN ? - 100 AND ? AND i_x != 0", last, last)
    c.check(before > 50, "currents were flowing before the kill (%d of 100 samples)" % before)
    wd = log.one("SELECT COUNT(*) FROM measured_state WHERE seq > ? + 20 AND (flags & 8) = 8", last)
    c.check(wd > 1000, "measured_state reports the watchdog after the kill (%d samples)" % wd)


def kill_sim(g, c):
    rt = Realtime(g)
    rt.start_experiment()
    time.sleep(3.0)
    g.kill("sim")
    time.sleep(1.0)
    log = rt.finish()
    # The last sample each service saw, by its own telemetry: a SIGKILL during the sim's publish
    # can leave the newest sample delivered to some readers and not to others (the logger's).
    last = log.one("SELECT MAX(measured_seq) FROM servo_telemetry")
    logged = log.one("SELECT MAX(seq) FROM measured_state")
    c.check(last is not None and logged is not None and abs(last - logged) <= 1,
            "the servo's last sample is the logger's last, give or take the one in flight (%s, %s)" % (last, logged))
    # The answer to the last sample; later rows (stamped with that sample too) are the missing-sample cycles.
    cycle = log.one("SELECT MIN(seq) FROM servo_telemetry WHERE measured_seq = ?", last)
    after = log.rows("SELECT s.status, c.enable, c.i_x, c.i_y1, c.i_y2 FROM servo_telemetry s JOIN current_command c "
                     "ON c.seq = s.seq WHERE s.seq > ? ORDER BY s.seq", cycle)
    c.check(len(after) >= 5, "the servo keeps answering after the sim's last sample (%d rows)" % len(after))
    c.check(all(r[0] & STALE for r in after), "every later servo_telemetry row has the stale bit")
    c.check(all(r[1] == 0 and r[2:] == (0.0, 0.0, 0.0) for r in after),
            "every later current_command has enable = 0 and zero current")
    faults = log.rows("SELECT s.fault_code, c.name FROM status s LEFT JOIN _event_codes c ON c.code = s.fault_code "
                      "WHERE s.name = 'servo' AND s.t > (SELECT MAX(t) FROM measured_state) ORDER BY s.t DESC LIMIT 1")
    c.check(faults and faults[0][1] == "measured_missing", "servo status reports the missing samples (%s)" % faults)
    all_named(c, log, "kill_sim")
    # The missing-sample cycles are stamped with the last sample seen.
    sup_last = log.one("SELECT MAX(measured_seq) FROM supervisor_telemetry")
    sup = log.rows("SELECT state FROM supervisor_telemetry WHERE measured_seq = ? ORDER BY seq DESC LIMIT 1", sup_last)
    c.check(sup[:1] == [(3,)], "the supervisor faults on the missing samples too (%s)" % sup[:1])


def start_witness(g):
    """A second logger on a normal disk ("witness"), recording the run whatever the first one does."""
    witness_db = os.path.join(g.work, "witness.db")
    witness_cfg = write_config(os.path.join(g.work, "witness.yaml"), g.domain, "realtime", "periodic", 600.0, witness_db,
                               extra=REALTIME)
    g.service("logger", witness_cfg, label="witness")
    wait_until("the witness logger", lambda: os.path.exists(witness_db), 20)
    return witness_db


def kill_logger(g, c):
    """A witness logger on the same domain records the run while the first logger is SIGKILLed:
    control goes on undisturbed (every sample answered, no stale servo, supervisor running)."""
    rt = Realtime(g)
    witness_db = start_witness(g)
    rt.start_experiment()
    time.sleep(3.0)  # past the experiment's transient, so the window below is steady tracking
    g.kill("logger")
    time.sleep(2.0)
    # The plant source first: every sample it published was still served by servo and supervisor.
    g.stop("sim"), g.stop("servo"), g.stop("supervisor")
    g.stop("witness")
    w = Log(witness_db)
    killed = Log(rt.db).one("SELECT MAX(seq) FROM measured_state") or 0
    c.check(killed > 0, "the first logger recorded until it was killed (last seq %d)" % killed)
    no_gaps(c, w, "witness")
    # The window around the kill: 1 s on either side (2000 samples at 2 kHz), after the start-up.
    start, end = killed - 2000, killed + 2000
    c.check(w.one("SELECT MAX(seq) FROM measured_state") > end, "the graph ran on 1 s past the kill")
    answered = w.one("SELECT COUNT(DISTINCT measured_seq) FROM current_command WHERE measured_seq BETWEEN ? AND ?", start, end)
    # In real time a late servo answers the newest sample and skips the one it missed (by design);
    # a disturbance would show as a burst of unanswered samples, not as a rare skip.
    c.check(answered >= 0.99 * (end - start + 1), "samples around the kill answered by the servo (%d of %d)" % (answered, end - start + 1))
    bad = w.one("SELECT COUNT(*) FROM servo_telemetry WHERE measured_seq BETWEEN ? AND ? AND (status & 6) != 0", start, end)
    c.check(bad == 0, "no invalid or stale servo cycles around the kill (%d)" % bad)
    # A real-time servo holds for a cycle when a set-point comes later than its timeout (a
    # scheduling stall on a shared machine); a disturbance would show as a run of them.
    held = w.one("SELECT COUNT(*) FROM servo_telemetry WHERE measured_seq BETWEEN ? AND ? AND (status & 8) != 0", start, end)
    c.check(held <= 4, "at most a few isolated holding cycles around the kill (%d of %d)" % (held, end - start + 1))
    states = w.rows("SELECT DISTINCT state FROM supervisor_telemetry WHERE measured_seq BETWEEN ? AND ?", start, end)
    c.check(states == [(RUNNING,)], "supervisor running throughout (%s)" % states)
    track = w.one("SELECT MAX(SQRT(e_r_x*e_r_x + e_r_y*e_r_y)) FROM supervisor_telemetry WHERE measured_seq BETWEEN ? AND ?", start, end)
    c.check(track is not None and track < 1e-3, "tracking error around the kill below 1 mm (%s m)" % track)


def read_cases(path):
    with open(path) as f:
        return [line.split() for line in f if line.strip()]


def bad_setpoints(g, c):
    """The injector plays the supervisor and sends NaN in each field, huge and out-of-travel values
    and stale/future measured_seq: the servo never commands a non-finite or over-limit current and
    keeps the rig near its hold position; nothing is lost from the log."""
    rt = Realtime(g, services=("logger", "sim", "servo"))
    cases_path = os.path.join(g.work, "setpoint-cases.txt")
    inj = g.start("injector", [g.injector, "--role", "setpoints", "--cases", cases_path, "--domain", str(g.domain)])
    code = inj.wait(timeout=60)
    c.check(code == 0, "injector ran to the end (exit %s)" % code)
    time.sleep(0.3)
    log = rt.finish()
    cases = read_cases(cases_path)
    c.check(len(cases) >= 20, "%d bad set-point cases sent" % len(cases))
    no_gaps(c, log, "graph")
    nonfinite = log.one("SELECT COUNT(*) FROM current_command WHERE NOT (ABS(i_x) <= ? AND ABS(i_y1) <= ? AND ABS(i_y2) <= ?)",
                        LIMIT, LIMIT, LIMIT)
    c.check(nonfinite == 0, "no current_command row non-finite (NULL) or beyond %.0f A (%d rows)" % (LIMIT, nonfinite))
    c.check(log.one("SELECT COUNT(*) FROM plant_truth WHERE NOT (ABS(i_x) <= ? AND ABS(i_y1) <= ? AND ABS(i_y2) <= ?)",
                    LIMIT, LIMIT, LIMIT) == 0, "no applied current non-finite or beyond the limit")
    # The injector's valid set-points hold the first position it measured.
    first = log.rows("SELECT x_pos, y1_pos, y2_pos FROM servo_setpoint ORDER BY seq LIMIT 1")[0]
    for name, a, b in cases:
        rows = log.rows("SELECT m.x, m.y1, m.y2, s.status, c.enable FROM measured_state m JOIN servo_telemetry s "
                        "ON s.measured_seq = m.seq JOIN current_command c ON c.measured_seq = m.seq "
                        "WHERE m.seq BETWEEN ? AND ? + 200", int(a), int(b))
        dev = max(max(abs(r[i] - first[i]) for i in range(3)) for r in rows) if rows else float("inf")
        ok = len(rows) > 300 and dev < 1e-3 and all(r[4] == 1 for r in rows)
        if name.startswith("nan_") and name != "nan_t" or name in ("huge_x_pos", "out_of_travel_y", "stale_measured_seq",
                                                                  "future_measured_seq", "max_measured_seq", "inf_x_i_ff"):
            refused = sum(1 for r in rows[:190] if r[3] & HOLDING)
            ok = ok and refused >= 150
            name += " (refused: holding in %d of the first 190 samples)" % refused
        c.check(ok, "%s: rig held within 1 mm of the hold position, amplifiers on (%d rows, %.1e m)" % (name, len(rows), dev))
    events = log.rows("SELECT message FROM event WHERE message LIKE '%travel%'")
    c.check(len(events) >= 1, "the servo logged its refusal of out-of-travel set-points (%s)" % events[:1])


def bad_commands_and_config(g, c):
    # Cyclone DDS refuses an enum value out of range when it serializes and when it deserializes,
    # so an unknown command kind could never reach the supervisor's own check. Fast DDS does
    # neither: the injector, the supervisor and the logger run on Fast DDS (the rest on Cyclone),
    # and the supervisor must refuse the unknown kinds itself. (A Cyclone logger would drop them,
    # and its discovery of a Fast DDS writer can lag the writer's by seconds: commands lost to it.)
    rt = Realtime(g, args={"supervisor": ("--dds", "fastdds"), "logger": ("--dds", "fastdds")})
    cases_path = os.path.join(g.work, "command-cases.txt")
    rt.cmd("start", "bogus", expect=1)  # before enable: refused
    inj = g.start("injector", [g.injector, "--role", "commands", "--cases", cases_path, "--domain", str(g.domain), "--dds", "fastdds"])
    c.check(inj.wait(timeout=60) == 0, "injector got an ack for every command")
    rt.cmd("enable")
    rt.cmd("start", "nonexistent", expect=1)
    time.sleep(0.5)
    log = rt.finish()
    acks = {r[0]: r[1:] for r in log.rows("SELECT command_id, accepted, state, reason FROM command_ack")}
    expect = {"start_before_enable": "start refused in state idle", "unknown_kind_99": "unknown command kind 99",
              "negative_kind": "unknown command kind -1", "unknown_experiment": "unknown experiment 'bogus'",
              "empty_experiment": "unknown experiment ''", "long_experiment": "unknown experiment",
              "select_plant_bogus": "refused", "reset_without_fault": "no fault to reset"}
    for name, cid, how in read_cases(cases_path):
        ack = acks.get(int(cid))
        if how == "rejected_by_dds":
            c.check(False, "%s rejected by the Fast DDS writer: the supervisor's own check was not reached" % name)
        elif name in expect:
            c.check(ack is not None and ack[0] == 0 and expect[name] in ack[2],
                    "%s refused with reason containing %r: %s" % (name, expect[name], ack))
        else:
            c.check(ack is not None and ack[0] == 1, "%s accepted: %s" % (name, ack))
    logged = {r[0] for r in log.rows("SELECT command_id FROM operator_command WHERE client_id = 4242")}
    sent = {int(cid) for _, cid, _ in read_cases(cases_path)}
    c.check(logged == sent and len(sent) == 10, "every command sent was logged, the unknown kinds too (%d of %d)" % (len(logged), len(sent)))
    # In real time the servo uses the set-point for its sample (sent with the sample before, two
    # hops per cycle) if it has arrived, else the newest one for an earlier sample, so it may follow
    # a disable one sample late: a command is wrong only when the set-points for its sample and for
    # the one before both disabled.
    enabled = log.one("SELECT COUNT(*) FROM current_command c JOIN servo_setpoint s ON s.measured_seq = c.measured_seq "
                      "JOIN servo_setpoint p ON p.measured_seq = c.measured_seq - 1 "
                      "WHERE s.enable = 0 AND p.enable = 0 AND c.enable = 1")
    c.check(enabled == 0, "the servo never enabled while the supervisor disabled (%d rows)" % enabled)
    running = log.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = ?", RUNNING)
    c.check(running == 0, "no experiment was ever started (%d running rows)" % running)
    no_gaps(c, log, "graph")
    # Configurations refused before anything runs: exit 2 and an error naming the problem.
    bad = {
        "invalid_yaml": ("graph: {rate: [2000\n", "line"),  # a syntax error has no key: the line instead
        "unknown_experiment": (None, "experiment"),
        "rate_out_of_range": (None, "rate"),
        "nan_rate": (None, "rate"),
    }
    for name, (text, word) in bad.items():
        path = os.path.join(g.work, name + ".yaml")
        if text is None:
            write_config(path, g.domain, "realtime", log=os.path.join(g.work, name + ".db"))
            with open(path) as f:
                body = f.read()
            body = {"unknown_experiment": body.replace("experiment: periodic", "experiment: spiral"),
                    "rate_out_of_range": body.replace("rate: 2000", "rate: 1000000"),
                    "nan_rate": body.replace("rate: 2000", "rate: .nan")}[name]
            text = body
        with open(path, "w") as f:
            f.write(text)
        for tool in (["hdrive", "launch", path], ["hdrive-servo", "--config", path], ["hdrive-supervisor", "--config", path]):
            r = subprocess.run([os.path.join(g.bin, tool[0]), *tool[1:], "--domain", str(g.domain)], capture_output=True,
                               text=True, timeout=30)
            err = (r.stdout + r.stderr).strip().splitlines()
            c.check(r.returncode == 2 and err and path in err[-1] and word in err[-1],
                    "%s: %s exits 2 naming the file and %r: %s (exit %d)" % (name, tool[0], word, err[-1:], r.returncode))
        c.check(not os.path.exists(os.path.join(g.work, name + ".db")), "%s: nothing started (no log written)" % name)


def realtime_2min_no_gaps(g, c):
    """Two minutes of the periodic experiment at 2 kHz in real time: the log has no sequence gaps."""
    rt = Realtime(g, duration=115.0)
    rt.start_experiment()
    time.sleep(120.0)
    log = rt.finish()
    n = log.one("SELECT COUNT(*) FROM measured_state")
    c.check(n > 200000, "two minutes logged (%d samples)" % n)
    no_gaps(c, log, "graph")
    seqs = log.one("SELECT MAX(seq) - MIN(seq) + 1 FROM measured_state")
    c.check(seqs == n, "measured_state rows are consecutive (%d of %d)" % (n, seqs))
    c.check(log.meta("rows_dropped") == "0", "no rows dropped by the writer (%s)" % log.meta("rows_dropped"))


def lockstep_waits_for_logger(g, c):
    """A lockstep graph runs flat out; a logger stopped for 0.8 s (SIGSTOP: ~2000 samples at this
    pace, ten times its SHM reader history) holds the sim (hdrive/logger_progress) instead of
    losing rows: the log is complete, without a sequence gap."""
    duration = 6.0
    db = os.path.join(g.work, "paced.db")
    cfg = write_config(os.path.join(g.work, "paced.yaml"), g.domain, "lockstep", "periodic", duration, db)
    for s in ("logger", "supervisor", "servo", "sim"):
        g.service(s, cfg)
    wait_until("500 logged samples", lambda: logged_samples(db) >= 500, 60, poll=0.05)
    logger = g.procs["logger"].pid
    os.kill(logger, signal.SIGSTOP)
    time.sleep(0.8)  # below RouDi's 1.5 s keep-alive limit and the 2 s lockstep_timeout
    os.kill(logger, signal.SIGCONT)
    code = g.procs["sim"].wait(timeout=120)
    c.check(code == 0, "the sim ran the experiment to its end (exit %s)" % code)
    sim_out = g.output("sim")
    c.check("no longer waiting" not in sim_out, "the sim never gave up waiting for the logger")
    for s in ("servo", "supervisor", "logger"):
        g.stop(s)
    log = Log(db)
    n = int(round(duration * 2000))
    for table in FAST_TABLES:
        rows = log.one("SELECT COUNT(*) FROM %s" % table)
        c.check(rows >= n, "%s: every sample logged (%d of %d)" % (table, rows, n))
    no_gaps(c, log, "paced")
    c.check(log.meta("rows_dropped") == "0", "no rows dropped by the writer (%s)" % log.meta("rows_dropped"))


INTRUDER_SEQ = 1000000000  # the intruder's seq (and, ahead, measured_seq) start here (tests/interop/cyclone_intruder.c)


def intruder_commands(g, c):
    """Issue 12: a foreign participant (plain Cyclone C, tests/interop/cyclone_intruder.c) writes
    hdrive/current_command with enable = 1 and 5 A on every motor during the real-time
    experiment: in one graph with sequence numbers far ahead of the servo's, in a second one
    answering the newest measured sample it sniffed. The sim obeys only its servo: no current of
    the intruder is ever applied, the run trips the sim's command gate (amplifiers off, the
    supervisor faults), and the log keeps every good sample."""
    for mode in ("ahead", "answer"):
        rt = Realtime(g, name=mode)
        rt.start_experiment()
        time.sleep(1.5)
        p = g.start("intruder-" + mode, [g.intruder, str(g.domain), "1.0", mode])
        code = p.wait(timeout=30)
        c.check(code == 0, "%s: the intruder published (exit %s): %s" % (mode, code, g.output("intruder-" + mode).strip()))
        time.sleep(0.5)
        log = rt.finish()
        intruder_checks(c, log, mode, g.output("sim"))


def intruder_checks(c, log, mode, sim_out):
    # The intruder's commands reached the graph (the logger recorded them): the test is not vacuous.
    where = "measured_seq >= %d" % INTRUDER_SEQ if mode == "ahead" else "measured_seq < %d" % INTRUDER_SEQ
    n = log.one("SELECT COUNT(*) FROM current_command WHERE seq >= ? AND %s" % where, INTRUDER_SEQ)
    c.check(n > 100, "%s: the logger recorded the intruder's commands (%d)" % (mode, n))
    # Not one of them applied: every current the plant held is one the servo commanded.
    foreign = log.one("SELECT COUNT(*) FROM plant_truth p WHERE (p.i_x != 0 OR p.i_y1 != 0 OR p.i_y2 != 0) AND NOT EXISTS "
                      "(SELECT 1 FROM current_command c WHERE c.seq < ? AND c.i_x = p.i_x AND c.i_y1 = p.i_y1 AND c.i_y2 = p.i_y2)",
                      INTRUDER_SEQ)
    c.check(foreign == 0, "%s: every non-zero plant current was commanded by the servo (%d samples were not)" % (mode, foreign))
    fives = log.one("SELECT COUNT(*) FROM plant_truth WHERE i_x = 5 AND i_y1 = 5 AND i_y2 = 5")
    c.check(fives == 0, "%s: the intruder's 5 A on every motor never held (%d samples)" % (mode, fives))
    # After the trip the carriages coast with the amplifiers off; the plant's end stops (X 0..0.6 m,
    # Y 0..1.0 m, MachineTravel) bound the link at |r_x| <= 0.5 m, |r_y| <= 0.3 m whatever happens.
    rx, ry = log.one("SELECT MAX(ABS(r_x)), MAX(ABS(r_y)) FROM plant_truth")
    c.check(rx is not None and rx <= 0.5 + 1e-12 and ry <= 0.3 + 1e-12,
            "%s: the link stayed inside the travel (max |r_x| %s, |r_y| %s)" % (mode, rx, ry))
    # The run tripped the gate: refusal events, one trip, zero current and the flag after it.
    events = log.rows("SELECT e.t, e.message, c.name FROM event e LEFT JOIN _event_codes c USING(code) "
                      "WHERE e.message LIKE 'sim: %' ORDER BY e.rowid")
    refused = [t for t, m, _ in events if "from a writer other than the servo" in m]
    trips = [t for t, m, _ in events if "foreign writer of hdrive/current_command persists" in m]
    names = {(("refused" if "from a writer other than the servo" in m else "trip"), n) for _, m, n in events
             if "from a writer other than the servo" in m or "persists" in m}
    c.check(names == {("refused", "command_refused_foreign_writer"), ("trip", "command_gate_tripped")},
            "%s: the refusals and the trip carry their codes' names in the log (%s)" % (mode, sorted(names)))
    all_named(c, log, mode)
    c.check(len(refused) >= 1, "%s: the sim reported the foreign commands (%d events)" % (mode, len(refused)))
    c.check(len(trips) == 1, "%s: the persistent intruder tripped the gate once (%s)" % (mode, trips))
    c.check(refused and trips and refused[0] <= trips[0], "%s: refusals before the trip (%s, %s)" % (mode, refused[:1], trips[:1]))
    for t in trips:
        # The trip is decided in the sample stamped t: the currents held after the next one are
        # zero to the end of the run (1 sample of slack for the command applied at t).
        held = log.one("SELECT COUNT(*) FROM plant_truth WHERE t > ? + 0.001 AND (i_x != 0 OR i_y1 != 0 OR i_y2 != 0)", t)
        c.check(held == 0, "%s: no current held after the trip at t = %.4f (%d samples)" % (mode, t, held))
        flagged = log.one("SELECT COUNT(*) FROM measured_state WHERE t > ? + 0.001 AND (flags & 32) = 0", t)
        c.check(flagged == 0, "%s: measured_state flags the tripped gate after t = %.4f (%d samples without)" % (mode, t, flagged))
        sup = log.one("SELECT COUNT(*) FROM event WHERE message LIKE 'supervisor: fault latched:%' AND t >= ?", t)
        c.check(sup >= 1, "%s: the supervisor latched a fault after the trip" % mode)
    tally = [line for line in sim_out.splitlines() if "current commands:" in line]
    c.check(len(tally) == 1 and " 0 foreign_writer" not in tally[0] and "TRIPPED" in tally[0],
            "%s: the sim's tally counts the foreign commands and the trip: %s" % (mode, tally))
    # Every good sample logged: the only sequence gaps are in current_command, where the intruder's
    # far-ahead seq numbers interleave with the servo's; the servo's own seq is gap-free.
    gaps = {r[0] for r in log.gaps()}
    c.check(gaps <= {"current_command"}, "%s: sequence gaps only where the intruder wrote (%s)" % (mode, sorted(gaps)))
    lo, hi, n = log.one("SELECT MIN(seq), MAX(seq), COUNT(DISTINCT seq) FROM current_command WHERE seq < ?", INTRUDER_SEQ)
    c.check(n == hi - lo + 1, "%s: the servo's commands are all logged (%d of %d)" % (mode, n, hi - lo + 1))
    for table in ("measured_state", "plant_truth"):
        lo, hi, n = log.one("SELECT MIN(seq), MAX(seq), COUNT(*) FROM %s" % table)
        c.check(n == hi - lo + 1, "%s: %s: every sample logged once (%d of %d)" % (mode, table, n, hi - lo + 1))

def impostor_inputs(g, c):
    """Issue 12: a second plant source (measured state claiming source = sim, numbered as the real
    one's next sample, X 0.05 m off) and then a second supervisor (enabling set-points 0.05 m off,
    5 A feed-forward), both plain Cyclone C (tests/interop/cyclone_intruder.c), during the real-time
    experiment. Servo and supervisor follow one writer of each topic (nodes/writer_lock.h): no
    impostor sample or set-point is ever served, control goes on, the log keeps every good sample.
    Each impostor writes plain samples first, then hostile ones (cyclone_intruder.c): every float
    field NaN or infinite, seq running backwards, repeating or jumping, t 1000 s in the future or
    the past, and a burst of back-to-back samples for 0.3 s, at least 10x the loop rate (the
    intruder measures it and fails below)."""
    rt = Realtime(g)
    rt.start_experiment()
    time.sleep(1.0)
    contents = ("plain", "nan", "inf", "back", "repeat", "jump", "future", "past", "burst")
    for mode in ("plant", "setpoint"):
        for content in contents:
            name = "intruder-%s-%s" % (mode, content)
            rate = [str(rt.rate)] if content == "burst" else []  # the graph's loop rate: the burst must reach 10x it
            p = g.start(name, [g.intruder, str(g.domain), "1.0" if content == "plain" else "0.3", mode, content, *rate])
            code = p.wait(timeout=30)
            c.check(code == 0, "%s %s: the impostor published (exit %s; 3: a burst below 10x the loop rate): %s"
                    % (mode, content, code, g.output(name).strip()))
        time.sleep(0.3)
    log = rt.finish()
    # The impostor's samples: t >= 1e5 as its marker (future and past shift it by 1000 s), or NaN
    # (stored as NULL) and infinite. Real samples have a finite t below 1e5.
    fake_t = "(t >= 1e5 OR t IS NULL OR t <= -1e300)"
    fakes = log.one("SELECT COUNT(*) FROM measured_state WHERE " + fake_t)
    c.check(fakes > 100, "the logger recorded the impostor's measured samples (%d): the test is not vacuous" % fakes)
    for label, where in (("NaN", "t IS NULL"), ("infinite", "ABS(t) > 1e300")):
        n = log.one("SELECT COUNT(*) FROM measured_state WHERE " + where)
        c.check(n > 10, "the logger recorded the impostor's %s samples (%d)" % (label, n))
    fake_sp = log.one("SELECT COUNT(*) FROM servo_setpoint WHERE seq >= ?", INTRUDER_SEQ)
    c.check(fake_sp > 100, "the logger recorded the impostor's set-points (%d)" % fake_sp)
    for table in ("servo_telemetry", "supervisor_telemetry"):
        served = log.one("SELECT COUNT(*) FROM %s WHERE %s" % (table, fake_t))
        c.check(served == 0, "%s: no impostor sample served (%d rows)" % (table, served))
    invalid = log.one("SELECT COUNT(*) FROM servo_telemetry WHERE (status & 2) != 0")
    c.check(invalid == 0, "the servo never saw an invalid or out-of-order sample (%d cycles)" % invalid)
    faults = log.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = 3")
    c.check(faults == 0, "the supervisor never faulted (%d fault rows)" % faults)
    # An impostor set-point used for one cycle would put the servo error near its 0.05 m offset
    # (the start transient, saturated, is larger: only the impostor's window is looked at).
    lo, hi = log.one("SELECT MIN(measured_seq), MAX(measured_seq) FROM servo_setpoint WHERE seq >= ?", INTRUDER_SEQ)
    e = log.one("SELECT MAX(MAX(ABS(e_x), ABS(e_y1), ABS(e_y2))) FROM servo_telemetry WHERE measured_seq BETWEEN ? AND ?", lo, hi)
    c.check(e is not None and e < 0.025, "servo error below half the impostor's offset while it wrote (max %s m)" % e)
    servo_tally = [line for line in g.output("servo").splitlines() if "from second writers" in line]
    c.check(servo_tally and not servo_tally[0].startswith("hdrive-servo: refused 0 ") and " and 0 set-points" not in servo_tally[0],
            "the servo counted refused measured samples and set-points: %s" % servo_tally)
    sup_tally = [line for line in g.output("supervisor").splitlines() if "from second writers" in line]
    c.check(sup_tally and "refused 0 " not in sup_tally[0], "the supervisor counted refused measured samples: %s" % sup_tally)
    events = [m for (m,) in log.rows("SELECT message FROM event")]
    for who, text in (("servo", "a second writer claims the plant source"), ("supervisor", "a second writer claims the plant source"),
                      ("servo", "from a writer other than the supervisor")):
        c.check(any(m.startswith(who + ":") and text in m for m in events), "%s reported: %s" % (who, text))
    lo, hi, n = log.one("SELECT MIN(seq), MAX(seq), COUNT(*) FROM measured_state WHERE t < 1e5 AND t > -1e300")
    c.check(n == hi - lo + 1, "every real sample logged once (%d of %d)" % (n, hi - lo + 1))


# The enumeration fields of idl/hdrive.idl in logged tables (signals/valid_enums.h; the values
# the IDL names are 0 .. count-1). Not logged: plant_selection and parameter_request (the
# injector's parameter requests are checked by their answers, the selection by SourceGate.*).
FAST_PATH_ENUMS = (("measured_state", "source", 3), ("supervisor_telemetry", "state", 4))  # raw iceoryx on one host
DDS_ENUMS = (("telemetry", "source", 3), ("telemetry", "state", 4), ("status", "lifecycle", 5),
             ("operator_command", "kind", 8), ("command_ack", "state", 4), ("event", "severity", 4))


def out_of_range(log, table, field, count):
    return log.one("SELECT COUNT(*) FROM %s WHERE %s < 0 OR %s >= ?" % (table, field, field), count)


def hostile_enums(g, c):
    """Issue 12: out-of-range enumeration values from a foreign writer. Cyclone refuses to write
    them, Fast DDS does not: the injector (tests/services/injector.cpp --role enums, Fast DDS) sends
    values no enumerator names on every topic with an enum, during the real-time experiment of a
    graph whose servo, supervisor and logger run on Fast DDS (whose readers deliver such values
    unchecked), with a Cyclone witness logger beside it. The servo and the supervisor refuse every bad measured sample
    (none served, counted, an event naming the value), the supervisor refuses the commands and
    servo and supervisor the parameter requests, `hdrive status` shows the bad lifecycle as
    unknown, the Fast DDS log records the bad samples beside every good one and stays readable.
    The Cyclone witness, whose readers matched the injector, received none of the DDS topics' bad
    samples (Cyclone drops them when it deserializes) but every fast-path one: on one host the fast
    path is raw iceoryx for both vendors (docs/transport.md), and nothing checks an enum there."""
    # The sim stays on Cyclone: on Fast DDS its loop stalls up to command_max_blocking (100 ms)
    # when a new writer of hdrive/operator_command appears, and the graph faults on a missing
    # sample (docs/status.md, issue 12). Its only enum, OperatorCommand.kind, it compares with reset.
    fast = ("--dds", "fastdds")
    rt = Realtime(g, args={s: fast for s in ("logger", "supervisor", "servo")})
    witness_db = start_witness(g)
    rt.start_experiment()
    time.sleep(1.0)
    cases_path = os.path.join(g.work, "enum-cases.txt")
    inj = g.start("injector", [g.injector, "--role", "enums", "--cases", cases_path, "--domain", str(g.domain), "--dds", "fastdds",
                               "--measured-readers", "4", "--timeout", "30"])
    # The injector's status (transient local) stays readable from its first bad broadcast until
    # it exits, 8 s after writing "done". A Fast DDS tool over UDP can take seconds to discover
    # every participant: asked again (while the injector lives) until it lists the injector.
    wait_until("the injector's bad broadcasts", lambda: os.path.exists(cases_path) and "broadcasting" in open(cases_path).read(),
               40, poll=0.1)
    wait_until("the injector's requests", lambda: "done" in open(cases_path).read(), 60, poll=0.1)
    code, cyc_status = g.hdrive("status")
    c.check(code == 0 and "enum-intruder" not in cyc_status and "servo" in cyc_status,
            "hdrive status (Cyclone) lists the services, not the bad status it dropped: %s" % cyc_status.strip()[-300:])
    g.stop("witness")
    log = rt.finish()  # the real-time part ends here: what follows needs only the injector
    line, fast_status = [], ""
    while not line and inj.poll() is None:
        code, fast_status = g.hdrive("status", "--dds", "fastdds", "--listen", "2")
        line = [ln for ln in fast_status.splitlines() if ln.startswith("enum-intruder")]
    c.check(code == 0 and line and line[0].split()[2] == "unknown",
            "hdrive status (Fast DDS) shows the bad lifecycle as unknown: %s" % (line or fast_status.strip()[-300:]))
    code = inj.wait(timeout=90)
    c.check(code == 0, "the injector sent every bad sample and got an answer to every request (exit %s): %s"
            % (code, g.output("injector").strip()[-300:]))
    cases = read_cases(cases_path)
    commands = [r for r in cases if r[0] == "command"]
    c.check(len(commands) == 5 and all(r[3] == "0" and "unknown command kind %s" % r[2] in " ".join(r[4:]) for r in commands),
            "the supervisor refused every out-of-range command kind, naming it: %s" % commands)
    params = [r for r in cases if r[0] == "param"]
    c.check(len(params) == 10 and {r[2] for r in params} == {"servo", "supervisor"} and all(r[4] == "0" and r[5] == "wrong_type" for r in params),
            "servo and supervisor refused every out-of-range parameter op: %s" % params)
    # The Fast DDS logger recorded the bad samples (the test is not vacuous) ...
    for table, field, count in FAST_PATH_ENUMS + DDS_ENUMS:
        n = out_of_range(log, table, field, count)
        c.check(n > 0, "Fast DDS log: %s.%s out of range in %d rows" % (table, field, n))
    # ... beside every good one.
    lo, hi, n = log.one("SELECT MIN(seq), MAX(seq), COUNT(*) FROM measured_state WHERE source = 1")
    c.check(n == hi - lo + 1, "every real sample logged once (%d of %d)" % (n, hi - lo + 1))
    # A fake served would show as its seq answered twice (it is numbered as the next real sample)
    # or as the real sample then refused out of order. (A stale cycle, a late real sample on a
    # loaded machine, repeats the last measured_seq: not an answer.)
    served = log.one("SELECT COUNT(*) FROM (SELECT measured_seq FROM servo_telemetry WHERE (status & ?) = 0 "
                     "GROUP BY measured_seq HAVING COUNT(*) > 1)", STALE)
    c.check(served == 0, "the servo answered each measured seq once: no fake served (%d answered twice)" % served)
    invalid = log.one("SELECT COUNT(*) FROM servo_telemetry WHERE (status & 2) != 0")
    c.check(invalid == 0, "the servo never saw an invalid or out-of-order sample (%d cycles)" % invalid)
    faults = log.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = 3")
    c.check(faults == 0, "the supervisor never faulted (%d fault rows)" % faults)
    running = log.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = ?", RUNNING)
    c.check(running > 4000, "the experiment ran on (%d running rows)" % running)
    events = [m for (m,) in log.rows("SELECT message FROM event")]
    for who in ("servo", "supervisor"):
        c.check(any(m.startswith(who + ":") and "source 8 is no plant source" in m for m in events),
                "%s reported the out-of-range source: %s" % (who, [m for m in events if "no plant source" in m][:2]))
    # The Cyclone witness matched the injector's writers (--measured-readers 4) and got none of it.
    w = Log(witness_db)
    for table, field, count in DDS_ENUMS:
        n = out_of_range(w, table, field, count)
        c.check(n == 0, "Cyclone witness: no %s.%s out of range (%d rows): Cyclone drops them" % (table, field, n))
    for table, field, count in FAST_PATH_ENUMS:
        n, fast_n = out_of_range(w, table, field, count), out_of_range(log, table, field, count)
        c.check(n == fast_n, "Cyclone witness: %s.%s out of range in %d rows, as in the Fast DDS log (%d): raw iceoryx "
                "checks no enum" % (table, field, n, fast_n))
    dropped = g.output("witness").count("deserialization hdrive/operator_command/hdrive::msg::OperatorCommand failed")
    c.check(dropped == 5, "Cyclone said it dropped the 5 bad commands on deserialization (%d)" % dropped)
    lo, hi, n = w.one("SELECT MIN(seq), MAX(seq), COUNT(*) FROM measured_state WHERE source = 1")
    c.check(n > 4000 and n == hi - lo + 1, "the witness logged every real sample once (%d of %d)" % (n, hi - lo + 1))
    c.check(w.one("SELECT COUNT(*) FROM event WHERE message LIKE '%no plant source%'") > 0,
            "the witness has the services' refusal events (Fast DDS to Cyclone works)")
    # The log with the bad rows stays readable by the tools.
    def log_tool(*args):
        r = subprocess.run([os.path.join(g.bin, "hdrive"), "log", *args], capture_output=True, text=True, timeout=60)
        return r.returncode, r.stdout + r.stderr
    code, out = log_tool("topics", rt.db)
    c.check(code == 0 and "measured_state" in out, "hdrive log topics reads the log (exit %d): %s" % (code, out.strip()[-200:]))
    csv = os.path.join(g.work, "status.csv")
    code, out = log_tool("export", rt.db, "--topic", "status", "--out", csv)
    c.check(code == 0 and os.path.exists(csv) and "enum-intruder" in open(csv).read(),
            "hdrive log export writes the status table with the bad row (exit %d): %s" % (code, out.strip()[-200:]))


def hostile_parameters(g, c):
    """Issue 12: a foreign writer of hdrive/parameter_request (plain Cyclone C,
    tests/interop/cyclone_param_intruder.c) sends the servo and the supervisor NaN, infinite,
    fractional-integer, out-of-bounds, unknown, repeated and too many names, a sample 1e18 ahead
    and one already served, then 200 NaN sets back to back, while the real-time experiment runs.
    Every request gets a refusal (none accepted, none unanswered), nothing changes (no
    parameter_change row, the values in force as configured), and control goes on (no fault,
    no invalid servo cycle)."""
    rt = Realtime(g)
    rt.start_experiment()
    time.sleep(1.0)
    intruder = os.path.join(os.path.dirname(g.intruder), "hdrive-interop-cyclone-param-intruder")
    p = g.start("param-intruder", [intruder, str(g.domain)])
    code = p.wait(timeout=60)
    out = g.output("param-intruder")
    c.check(code == 0, "every hostile set answered with a refusal, none accepted (exit %s): %s" % (code, out.strip()[-300:]))
    rules = {line.split()[2] for line in out.splitlines() if line[:1].isdigit() and len(line.split()) == 3}
    expected = {"not_finite", "wrong_type", "out_of_bounds", "unknown_name", "repeated_name", "too_far_ahead",
                "too_late", "not_hurwitz"}
    c.check(expected <= rules, "the refusals name their rules (%s)" % sorted(rules))
    c.check("requests=215 final=215 accepted=0" in out, "215 requests, 215 final answers, 0 accepted (%s)"
            % [line for line in out.splitlines() if line.startswith("requests=")])
    code, get = g.hdrive("param", "get", "servo", "current_limit", "crossover_hz", "--timeout", "10")
    c.check(code == 0 and "servo.current_limit = 5 A" in get and "servo.crossover_hz = 30 Hz" in get,
            "the servo answers and its values are unchanged (%s)" % get.strip().replace("\n", "; "))
    code, get = g.hdrive("param", "get", "supervisor", "k0", "k1", "--timeout", "10")
    c.check(code == 0 and "supervisor.k0 = 100 1/s" in get and "supervisor.k1 = 2500 1/s^2" in get,
            "the supervisor answers and its values are unchanged (%s)" % get.strip().replace("\n", "; "))
    log = rt.finish()
    changes = log.rows("SELECT * FROM parameter_change")
    c.check(changes == [], "no parameter changed (%s)" % changes)
    faults = log.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = 3")
    c.check(faults == 0, "the supervisor never faulted (%d fault rows)" % faults)
    invalid = log.one("SELECT COUNT(*) FROM servo_telemetry WHERE (status & 2) != 0")
    c.check(invalid == 0, "no invalid servo cycle (%d)" % invalid)
    lo, hi, n = log.one("SELECT MIN(seq), MAX(seq), COUNT(*) FROM measured_state")
    c.check(n == hi - lo + 1, "every sample logged once (%d of %d)" % (n, hi - lo + 1))


def logger_disk_full(g, c):
    """Issue 12: the logger's disk fills up (a 6 MiB tmpfs, in the test's private mount namespace)
    while the real-time graph runs. A witness logger on a normal disk records the run: control is
    undisturbed, the full logger reports the loss as an event and exits 3 with the loss on record,
    and its file stays readable up to its last committed row (docs/log-format.md "Storage failures")."""
    full = os.path.join(g.work, "full")
    os.makedirs(full)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=6m", "tmpfs", full], capture_output=True, text=True)
    if r.returncode != 0:
        c.check(False, "mount a 6 MiB tmpfs (needs root in a private mount namespace): %s" % r.stderr.strip())
        return
    try:
        rt = Realtime(g, services=("sim", "supervisor", "servo"))
        full_db = os.path.join(full, "run.db")
        full_cfg = write_config(os.path.join(g.work, "full.yaml"), g.domain, "realtime", "periodic", 600.0, full_db, extra=REALTIME)
        g.service("logger", full_cfg)
        witness_db = start_witness(g)
        rt.start_experiment()
        # About 2 MB/s of rows at 2 kHz: the tmpfs is full within seconds.
        wait_until("the full logger's disk to fill", lambda: "disk full" in g.output("witness") or
                   os.statvfs(full).f_bavail == 0, 30, poll=0.2)
        time.sleep(2.0)
        for s in ("sim", "servo", "supervisor"):
            g.stop(s)
        code = g.stop("logger")
        g.stop("witness")
        c.check(code == 3, "the full logger exits 3, log incomplete (exit %s)" % code)
        out = g.output("logger")
        c.check("is incomplete" in out and "rows lost" in out, "the full logger prints the loss at exit: %s" % out[-400:])
        w = Log(witness_db)
        events = [m for (m,) in w.rows("SELECT message FROM event")]
        c.check(any(m.startswith("logger: disk full") and full_db in m for m in events),
                "the full logger's event names the cause and the path (%s)" % [m for m in events if "disk" in m])
        no_gaps(c, w, "witness")
        # Until the sim is stopped (its last sample; later rows are the stop's missing-sample faults).
        last = w.one("SELECT MAX(seq) FROM measured_state")
        c.check(w.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = 3 AND measured_seq < ?", last) == 0,
                "the supervisor never faulted while the sim ran")
        c.check(w.one("SELECT COUNT(*) FROM servo_telemetry WHERE (status & 2) != 0") == 0, "no invalid servo cycle")
        n = w.one("SELECT COUNT(*) FROM measured_state")
        c.check(n > 4000, "the graph ran on past the full disk (%d samples in the witness)" % n)
        db = sqlite3.connect("file:%s?mode=ro" % full_db, uri=True)
        c.check(db.execute("PRAGMA integrity_check").fetchone()[0] == "ok", "the full logger's file passes integrity_check")
        seqs = [r[0] for r in db.execute("SELECT seq FROM measured_state ORDER BY rowid")]
        c.check(seqs and seqs == list(range(seqs[0], seqs[0] + len(seqs))) and len(seqs) < n,
                "the full file holds a contiguous prefix of the run (%d of %d samples)" % (len(seqs), n))
        loss = dict(db.execute("SELECT key, value FROM _meta")).get("storage_loss")
        c.check(loss is not None and "disk full" in loss, "the loss is on record in _meta storage_loss (%s)" % (loss or "")[:200])
        db.close()
    finally:
        for name in ("logger", "witness"):
            if name in g.procs:
                g.stop(name)
        subprocess.run(["umount", "-l", full])


def roudi_killed(g, c):
    """Issue 12: RouDi SIGKILLed under the real-time graph of `hdrive launch` (which started it;
    this test runs in a private /tmp and /dev/shm without one). The launcher stops every service
    (the servo's last command disables the amplifiers), starts RouDi again and restarts the
    graph with the logger in a new file saying why; the first log stays complete."""
    roudi_lost(g, c, signal.SIGKILL, "RouDi stopped unexpectedly (killed by signal")


def roudi_stuck(g, c):
    """Issue 12: RouDi stuck under the running graph. iceoryx 2.0's wedge (RouDi waiting for good on
    a port mutex a killed client held) cannot be made to order; what the launcher can see of it is
    a RouDi that no longer reads its socket, and SIGSTOP makes exactly that. The launcher must
    notice within kRoudiStuckSeconds (3 s) plus the services' keep-alives filling the socket,
    kill it, and recover the graph as after its death."""
    roudi_lost(g, c, signal.SIGSTOP, "RouDi stuck: it has not read")


def roudi_lost(g, c, sig, said):
    db = os.path.join(g.work, "run.db")
    cfg = write_config(os.path.join(g.work, "launch.yaml"), g.domain, "realtime", "periodic", 600.0, db, extra=REALTIME)
    launch = g.start("launch", [os.path.join(g.bin, "hdrive"), "launch", cfg, "--domain", str(g.domain)])
    wait_until("the graph's first 2000 samples", lambda: logged_samples(db) >= 2000, 60, poll=0.2)
    for cmd in (("enable",), ("start", "periodic")):
        code, out = g.hdrive("cmd", *cmd, "--timeout", "15")
        c.check(code == 0, "hdrive cmd %s: %s" % (" ".join(cmd), out.strip()))
    time.sleep(1.0)
    r = subprocess.run(["pgrep", "-P", str(launch.pid), "-x", "iox-roudi"], capture_output=True, text=True)
    pids = r.stdout.split()
    c.check(len(pids) == 1, "hdrive launch started one RouDi (%s)" % pids)
    if len(pids) != 1:
        return
    os.kill(int(pids[0]), sig)
    wait_until("the launcher to restart the graph", lambda: "graph restarted after RouDi" in g.output("launch"), 60, poll=0.2)
    restart_db = os.path.join(g.work, "run.restart-1.db")
    wait_until("the restarted graph's samples", lambda: logged_samples(restart_db) >= 2000, 60, poll=0.2)
    code, out = g.hdrive("cmd", "enable", "--timeout", "15")
    c.check(code == 0, "the restarted supervisor takes enable: %s" % out.strip())
    time.sleep(0.5)
    launch.send_signal(signal.SIGINT)
    code = launch.wait(timeout=60)
    out = g.output("launch")
    c.check(code == 0, "hdrive launch stops cleanly after the recovery (exit %s)" % code)
    c.check(said in out, "the launcher says what happened to RouDi (%r)" % said)
    first = Log(db)
    n = first.one("SELECT COUNT(*) FROM measured_state")
    c.check(n >= 2000, "the first log kept its samples, not overwritten (%d)" % n)
    running = first.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = ?", RUNNING)
    c.check(running > 0, "the experiment was running when RouDi died (%d running rows)" % running)
    last = first.rows("SELECT enable, i_x, i_y1, i_y2 FROM current_command ORDER BY seq DESC LIMIT 1")
    c.check(last == [(0, 0.0, 0.0, 0.0)], "the first graph's last command disables the amplifiers (%s)" % last)
    second = Log(restart_db)
    note = second.meta("launch_note") or ""
    c.check(said.replace("RouDi ", "", 1) in note and db in note, "the new log says why it exists: %r" % note)
    c.check(second.one("SELECT MIN(seq) FROM measured_state") == 0, "the restarted sim starts at sample 0")
    acks = second.rows("SELECT reason FROM command_ack WHERE accepted = 1")
    c.check(("enable done, state hold",) in acks, "the restarted graph logged the accepted enable (%s)" % acks)


def secured_graph(g, c):
    """Issue 12: the whole service graph with DDS Security (docs/security.md): `hdrive security
    init` makes the lab's files, every service runs its own identity (UDP only: shared memory
    bypasses the plugins), the operator identity enables and starts the periodic experiment, and
    the loop runs. The viewer identity's command is refused when its writer is created, and a
    participant without security never reaches the supervisor. Default scheduling: this test
    shows what works, not its timing (the bench measures that)."""
    sec = os.path.join(g.work, "lab-security")
    r = subprocess.run([os.path.join(g.bin, "hdrive"), "security", "init", sec, "--services", "sim,servo,supervisor,logger",
                        "--tools", "operator,viewer"], capture_output=True, text=True, timeout=120)
    c.check(r.returncode == 0 and os.path.exists(os.path.join(sec, "servo", "key.pem")),
            "hdrive security init (%s)" % (r.stdout + r.stderr).strip()[-200:])
    db = os.path.join(g.work, "secured.db")
    # 1 kHz: signing every RTPS message under default scheduling on a loaded 2-core machine
    # missed the sim's command watchdog at 2 kHz (the bench measures the secured loop's timing).
    cfg = write_config(os.path.join(g.work, "secured.yaml"), g.domain, "realtime", "periodic", 600.0, db, rate=1000)
    with open(cfg) as f:
        root = yaml.safe_load(f)
    for name in root["services"]:
        root["services"][name].pop("realtime", None)
    # As the lab files give a remote supervisor (deploy/lab-hosts.yaml): 200 periods before a
    # missing sample latches a fault, for the stalls of default scheduling on a loaded machine.
    for name in ("servo", "supervisor"):
        root["services"][name]["sample_timeout"] = 200
    root["transport"].update({"shm": "off", "security": {"dir": sec}})
    with open(cfg, "w") as f:
        yaml.safe_dump(root, f, sort_keys=False)
    launch = g.start("launch", [os.path.join(g.bin, "hdrive"), "launch", cfg, "--domain", str(g.domain)])
    wait_until("the secured graph's first 1000 samples",
               lambda: logged_samples(db) >= 1000 or launch.poll() is not None, 90, poll=0.2)
    c.check(launch.poll() is None, "the secured graph runs (%s)" % g.output("launch").strip()[-300:])
    as_operator = ("--security-dir", sec, "--identity", "operator", "--timeout", "15")
    for cmd in (("enable",), ("start", "periodic")):
        code, out = g.hdrive("cmd", *cmd, *as_operator)
        c.check(code == 0, "operator identity: hdrive cmd %s accepted (%s)" % (" ".join(cmd), out.strip()[-200:]))
    code, out = g.hdrive("cmd", "stop", "--security-dir", sec, "--identity", "viewer", "--timeout", "5")
    c.check(code != 0 and "security" in out.lower(), "viewer identity: its command writer is refused (exit %d: %s)" % (code, out.strip()[-200:]))
    code, out = g.hdrive("cmd", "stop", "--timeout", "3")
    c.check(code != 0, "a participant without security reaches no supervisor (exit %d: %s)" % (code, out.strip()[-200:]))
    time.sleep(5.0)
    launch.send_signal(signal.SIGINT)
    c.check(launch.wait(timeout=60) == 0, "hdrive launch stops cleanly")
    log = Log(db)
    running = log.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = ?", RUNNING)
    c.check(running > 1500, "the periodic experiment ran under security (%d running rows)" % running)
    acks = [r[0] for r in log.rows("SELECT reason FROM command_ack WHERE accepted = 1")]
    c.check(any("enable" in a for a in acks) and any("start" in a for a in acks), "the operator's enable and start acknowledged (%s)" % acks)
    refused = log.one("SELECT COUNT(*) FROM command_ack WHERE reason LIKE 'stop%'")
    c.check(refused == 0, "no stop from the viewer or the unsecured participant reached the supervisor (%d acks)" % refused)
    answered = log.one("SELECT COUNT(DISTINCT measured_seq) FROM current_command WHERE enable = 1")
    c.check(answered > 1500, "the servo answered under security (%d enabled commands)" % answered)
    faults = log.one("SELECT COUNT(*) FROM supervisor_telemetry WHERE state = 3")
    c.check(faults == 0, "no supervisor fault under security (%d fault rows)" % faults)


GROUPS = {f.__name__: f for f in (lockstep_waits_for_logger, periodic_lockstep, controller_plugin_lockstep, controller_plugin_live, tuning_schedule_lockstep, live_tuning, constant_lockstep, chained_lockstep, twin_lockstep, repeatable_under_load, kill_supervisor_and_restart,
                                  kill_servo, kill_sim, kill_logger, bad_setpoints, bad_commands_and_config, intruder_commands, impostor_inputs, hostile_enums, hostile_parameters, logger_disk_full, roudi_killed, roudi_stuck, secured_graph,
                                  realtime_2min_no_gaps)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--injector", required=True)
    ap.add_argument("--intruder", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("group", choices=sorted(GROUPS))
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    g = Graph(a.bin, a.work, a.domain)
    g.injector = a.injector
    g.intruder = a.intruder
    c = Checks(a.group)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(3))  # CTest timeout: clean up below
    try:
        GROUPS[a.group](g, c)
    except Exception as e:  # noqa: BLE001 - report, clean up, fail
        c.check(False, "%s: %s" % (type(e).__name__, e))
        for name in g.procs:
            print("--- %s output (tail) ---\n%s" % (name, g.output(name)[-2000:]))
    finally:
        g.close()
    return c.finish()


if __name__ == "__main__":
    sys.exit(main())
