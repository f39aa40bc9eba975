#!/usr/bin/python3
"""CTest driver for the `hdrive` binary: analyze (JSON against hand-derived values), simulate and
log (tables, CSV, MAT, plot, quality), bad input and --help.

Usage: test_hdrive_tool.py HDRIVE WORKDIR [unittest arguments, e.g. a test class name]
Needs the Debian interpreter (numpy, scipy, matplotlib).
"""

import csv
import io
import json
import math
import os
import shutil
import sqlite3
import subprocess
import sys
import unittest

HDRIVE, WORKDIR = sys.argv[1:3]
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
PARAMS = os.path.join(ROOT, "sim", "params")


def run(*args, check_exit=None):
    p = subprocess.run([HDRIVE, *args], capture_output=True, text=True, timeout=120)
    if check_exit is not None and p.returncode != check_exit:
        raise AssertionError("hdrive %s: exit %d, expected %d\nstdout: %s\nstderr: %s"
                             % (" ".join(args), p.returncode, check_exit, p.stdout[-2000:], p.stderr[-2000:]))
    return p


def workdir(name):
    d = os.path.join(WORKDIR, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


class Controllability(unittest.TestCase):
    """(B.14)/(B.15) at the rest point x0 = (0, 0, D, 0, 0...) of Appendix B with Table B.2."""

    def test_rank_and_entries_of_B15(self):
        out = json.loads(run("analyze", "controllability", "--model", "tilt4", check_exit=0).stdout)
        self.assertEqual(out["n"], 8)
        self.assertEqual(out["rank"], 6)
        P = out["matrix"]
        self.assertEqual(len(P), 8)
        self.assertTrue(all(len(row) == 24 for row in P))
        # Hand-derived from the kinetic energy (B.2) at q = (0, 0, D, 0), Table B.2, k_m = 74.4:
        #  y:     all masses translate along e1; each Y current gives k_m / m_total.
        #  phi:   beam inertia about its centre I_b + (m_Y1 + m_Y2) D^2 (X and link sit at the
        #         centre, x = D); Y1 at -D n gives +D k_m, Y2 the opposite.
        #  x, theta: coupled through M_x,theta = m_p L cos(theta - phi) = m_p L; inverting the
        #         2x2 block [[m_X + m_p, m_p L], [m_p L, I_p + m_p L^2]] applied to (k_m, 0).
        # At rest with zero input and no friction A = [[0, I], [0, 0]], so P = [B, AB, 0...]:
        # M^-1 tau in rows 5-8 of columns 1-3 (B) and rows 1-4 of columns 4-6 (AB); rank 2*3 = 6.
        km, D, L = 74.4, 0.3, 0.15
        mY1 = mY2 = mX = 9.12
        mp, mb, Ip = 0.04, 32.08, 8e-4
        Ib = mb * D * D / 3
        m_total = mY1 + mY2 + mX + mp + mb
        y_gain = km / m_total
        phi_gain = D * km / (Ib + (mY1 + mY2) * D * D)
        a, b, c = mX + mp, mp * L, Ip + mp * L * L
        det = a * c - b * b
        x_gain, theta_gain = c * km / det, -b * km / det
        Minv_tau = [[y_gain, y_gain, 0.0], [phi_gain, -phi_gain, 0.0], [0.0, 0.0, x_gain], [0.0, 0.0, theta_gain]]
        for r in range(8):
            for col in range(24):
                expected = 0.0
                if r >= 4 and col < 3:
                    expected = Minv_tau[r - 4][col]
                elif r < 4 and 3 <= col < 6:
                    expected = Minv_tau[r][col - 3]
                self.assertAlmostEqual(P[r][col], expected, delta=1e-6 * max(1.0, abs(expected)),
                                       msg="P[%d][%d]" % (r, col))
        # The report's printed values (B.15), to the digits it prints.
        printed = {(0, 3): 1.25, (0, 4): 1.25, (1, 3): 8.57, (1, 4): -8.57, (2, 5): 8.14, (3, 5): -28.73,
                   (4, 0): 1.25, (4, 1): 1.25, (5, 0): 8.57, (5, 1): -8.57, (6, 2): 8.14, (7, 2): -28.73}
        for (r, col), v in printed.items():
            self.assertAlmostEqual(P[r][col], v, delta=0.006, msg="(B.15) entry %d,%d" % (r + 1, col + 1))

    def test_params_file_and_explicit_point(self):
        default = json.loads(run("analyze", "controllability", check_exit=0).stdout)
        from_file = json.loads(run("analyze", "controllability", "--params",
                                   os.path.join(PARAMS, "tilt4-appendix-b.yaml"), "--at", "0,0,0.3,0",
                                   check_exit=0).stdout)
        self.assertEqual(default["rank"], from_file["rank"])
        for r1, r2 in zip(default["matrix"], from_file["matrix"]):
            for v1, v2 in zip(r1, r2):
                self.assertAlmostEqual(v1, v2, delta=1e-9)


class TrackingDynamics(unittest.TestCase):
    """(3.15): A = [[0, 1], [m3 l a_x / I, -(c_v + c_s (2/pi) varphi) / I]] with Table 4.1."""

    m3, l, I = 0.04, 0.15, 8e-4
    c_s, c_v, varphi = 0.3320 * 8e-4, 0.0217 * 8e-4, 100.0

    def expected(self, ax):
        a21 = self.m3 * self.l * ax / self.I
        a22 = -(self.c_v + self.c_s * 2 / math.pi * self.varphi) / self.I
        # lambda^2 - a22 lambda - a21 = 0
        disc = a22 * a22 + 4 * a21
        if disc >= 0:
            r = math.sqrt(disc)
            return sorted([((a22 + r) / 2, 0.0), ((a22 - r) / 2, 0.0)])
        r = math.sqrt(-disc)
        return sorted([(a22 / 2, r / 2), (a22 / 2, -r / 2)])

    def analyse(self, ax, ay=0.0):
        out = json.loads(run("analyze", "tracking-dynamics", "--accel", "%r,%r" % (ax, ay), check_exit=0).stdout)
        return sorted((e[0], e[1]) for e in out["eigenvalues"]), out["stable"]

    def test_eigenvalues_match_the_closed_form(self):
        for ax in (-50.0, -5.0, -0.5, 0.5, 5.0, 50.0):
            got, _ = self.analyse(ax)
            for (re, im), (ere, eim) in zip(got, self.expected(ax)):
                self.assertAlmostEqual(re, ere, delta=1e-6 * max(1.0, abs(ere)), msg="a_x %g" % ax)
                self.assertAlmostEqual(abs(im), abs(eim), delta=1e-6 * max(1.0, abs(eim)), msg="a_x %g" % ax)

    def test_stability_changes_with_the_sign_of_rx_ddot(self):
        # Section 3.3: one eigenvalue always stable (friction); the other stable for r_x'' < 0,
        # unstable for r_x'' > 0.
        for ax in (-10.0, -1.0, -0.01):
            eig, stable = self.analyse(ax)
            self.assertTrue(stable, ax)
            self.assertTrue(all(re < 0 for re, _ in eig), ax)
        for ax in (0.01, 1.0, 10.0):
            eig, stable = self.analyse(ax)
            self.assertFalse(stable, ax)
            self.assertEqual(sum(1 for re, _ in eig if re > 0), 1, ax)
            self.assertEqual(sum(1 for re, _ in eig if re < 0), 1, ax)

    def test_ry_ddot_does_not_enter_at_theta_zero(self):
        # d/dtheta of -m3 l cos(theta) a_y is m3 l sin(theta) a_y = 0 at theta = 0.
        base, _ = self.analyse(2.0, 0.0)
        with_ay, _ = self.analyse(2.0, 3.0)
        for (r1, i1), (r2, i2) in zip(base, with_ay):
            self.assertAlmostEqual(r1, r2, delta=1e-9)
            self.assertAlmostEqual(i1, i2, delta=1e-9)


class SimulateAndLog(unittest.TestCase):
    """`hdrive simulate` writes the tables; `hdrive log topics|export|plot` read them."""

    @classmethod
    def setUpClass(cls):
        cls.dir = workdir("simulate")
        cls.db = os.path.join(cls.dir, "run.db")
        cls.sim = run("simulate", "--experiment", "periodic", "--controller", "vimfc", "--plant", "tilt4",
                      "--duration", "0.5", "--out", cls.db, "--quiet", check_exit=0)

    def sql(self, query):
        with sqlite3.connect(self.db) as c:
            return c.execute(query).fetchall()

    def columns(self, table):
        return [r[1] for r in self.sql("PRAGMA table_info(%s)" % table)]

    def test_tables_and_columns(self):
        truth = self.columns("plant_truth")
        for col in ("t", "r_x", "r_y", "theta", "r_x_dot", "r_y_dot", "theta_dot", "i_x", "i_y1", "i_y2"):
            self.assertIn(col, truth)
        sup = self.columns("supervisor_telemetry")
        for col in ("t", "r_x_ref", "r_y_ref", "state"):
            self.assertIn(col, sup)
        for col in ("e_x", "e_y1", "e_y2"):
            self.assertIn(col, self.columns("servo_telemetry"))
        for col in ("i_x", "i_y1", "i_y2", "enable"):
            self.assertIn(col, self.columns("current_command"))
        for table in ("plant_truth", "supervisor_telemetry", "servo_telemetry", "current_command",
                      "measured_state", "servo_setpoint"):
            self.assertEqual(self.sql("SELECT COUNT(*) FROM %s" % table)[0][0], 1000, table)
        t = [r[0] for r in self.sql("SELECT t FROM plant_truth ORDER BY rowid")]
        self.assertEqual(t[0], 0.0)
        self.assertAlmostEqual(t[-1], 999 / 2000.0, delta=1e-12)
        # The reference is the circle (4.1): r_ref = R (sin wt, cos wt), R = 0.2, w = pi/2.
        for ts, rx, ry in self.sql("SELECT t, r_x_ref, r_y_ref FROM supervisor_telemetry WHERE state = 2"):
            self.assertAlmostEqual(rx, 0.2 * math.sin(math.pi / 2 * ts), delta=1e-12)
            self.assertAlmostEqual(ry, 0.2 * math.cos(math.pi / 2 * ts), delta=1e-12)
        # The run started at the experiment's x0 (0.16, 0.24, pi/2).
        r0 = self.sql("SELECT r_x, r_y, theta FROM plant_truth ORDER BY rowid LIMIT 1")[0]
        self.assertEqual(r0, (0.16, 0.24, math.pi / 2))
        self.assertIn("samples", self.sim.stdout)

    def test_topics_lists_every_table_with_its_rows(self):
        out = run("log", "topics", self.db, check_exit=0).stdout
        listed = {}
        for line in out.splitlines():
            name, rows = line.split("\t")
            listed[name] = rows
        for table in ("plant_truth", "supervisor_telemetry", "servo_telemetry", "current_command",
                      "measured_state", "servo_setpoint"):
            self.assertIn(table, listed)
            self.assertTrue(listed[table].startswith("1000"), listed[table])

    def test_quality_matches_an_independent_count(self):
        q = json.loads(run("log", "quality", self.db, "--transient", "0.1", check_exit=0).stdout)
        # In one process every sample is answered by the command applied over its own period.
        self.assertEqual((q["samples"], q["tail"], q["missing"], q["late"]), (1000, 0, 0, 0))
        self.assertEqual(q["current_limit_a"], 5)  # vimfc: the servo's default amplifier limit
        self.assertEqual(q["tracking_source"], "plant_truth")
        with sqlite3.connect(self.db) as c:
            start = c.execute("SELECT t FROM supervisor_telemetry WHERE state = 2 ORDER BY rowid LIMIT 1").fetchone()[0]
            window = "FROM supervisor_telemetry s %s WHERE s.state = 2 AND s.t - ? >= 0.1"
            errors = sorted(math.hypot(dx, dy) for dx, dy in c.execute(
                "SELECT p.r_x - s.r_x_ref, p.r_y - s.r_y_ref " + window % "JOIN plant_truth p ON p.seq = s.measured_seq",
                (start,)))
            cycles = c.execute("SELECT COUNT(*) " + window % "", (start,)).fetchone()[0]
            at_limit = c.execute(
                "SELECT COUNT(*) " + window % "JOIN current_command k ON k.measured_seq = s.measured_seq"
                + " AND max(abs(k.i_x), abs(k.i_y1), abs(k.i_y2)) >= 5 - 1e-6", (start,)).fetchone()[0]
            # Lateness shows where a command asks for other currents than the plant held before.
            asked = {}
            for seq, enable, *i in c.execute("SELECT measured_seq, enable, i_x, i_y1, i_y2 FROM current_command ORDER BY rowid"):
                asked.setdefault(seq, tuple(i) if enable and max(map(abs, i)) <= 5 else (0.0, 0.0, 0.0))
            held = {seq: i for seq, *i in c.execute("SELECT seq, i_x, i_y1, i_y2 FROM plant_truth")}
            checkable = sum(1 for s in asked if s in held and s - 1 in held and asked[s] != tuple(held[s - 1]))
        self.assertEqual(q["late_checked"], checkable)
        self.assertGreater(checkable, 900)
        self.assertEqual(q["experiment_start_s"], start)
        self.assertEqual(q["steady_cycles"], cycles)
        self.assertGreater(cycles, 700)
        self.assertEqual(q["at_limit"], at_limit)
        self.assertEqual(q["tracking_samples"], len(errors))
        p99 = errors[math.ceil(0.99 * len(errors)) - 1]  # nearest rank
        self.assertAlmostEqual(q["tracking_p99_m"], p99, delta=1e-15 * p99)
        self.assertAlmostEqual(q["tracking_max_m"], errors[-1], delta=1e-15 * errors[-1])

    def test_csv_export_has_a_header_and_every_row(self):
        out = run("log", "export", self.db, "--topic", "plant_truth", "--format", "csv", check_exit=0).stdout
        rows = list(csv.reader(io.StringIO(out)))
        self.assertEqual(rows[0], self.columns("plant_truth"))
        self.assertEqual(len(rows) - 1, 1000)
        db_rows = self.sql("SELECT * FROM plant_truth ORDER BY rowid")
        for got, want in zip(rows[1:], db_rows):
            for g, w in zip(got, want):
                self.assertEqual(float(g), float(w))  # written round-trip exact
        # --out writes the same text to a file.
        path = os.path.join(self.dir, "truth.csv")
        run("log", "export", self.db, "--topic", "plant_truth", "--out", path, check_exit=0)
        with open(path) as f:
            self.assertEqual(f.read(), out)

    def test_mat_export_is_readable(self):
        import scipy.io
        path = os.path.join(self.dir, "sup.mat")
        run("log", "export", self.db, "--topic", "supervisor_telemetry", "--format", "mat", "--out", path,
            check_exit=0)
        mat = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
        s = mat["supervisor_telemetry"]
        self.assertEqual(list(s._fieldnames), self.columns("supervisor_telemetry"))
        db = self.sql("SELECT t, r_x_ref, r_y_ref FROM supervisor_telemetry ORDER BY rowid")
        self.assertEqual(len(s.t), len(db))
        for k in (0, 1, 500, 999):
            self.assertEqual((s.t[k], s.r_x_ref[k], s.r_y_ref[k]), db[k])

    def test_mat_export_default_path_is_topic_mat(self):
        d = workdir("mat-default")
        subprocess.run([HDRIVE, "log", "export", self.db, "--topic", "plant_truth", "--format", "mat"],
                       cwd=d, check=True, capture_output=True, timeout=60)
        self.assertTrue(os.path.isfile(os.path.join(d, "plant_truth.mat")))

    def test_existing_log_is_not_overwritten_unless_asked(self):
        d = workdir("overwrite")
        db = os.path.join(d, "run.db")
        run("simulate", "--duration", "0.01", "--out", db, "--quiet", check_exit=0)
        p = run("simulate", "--duration", "0.02", "--out", db, "--quiet", check_exit=1)
        self.assertIn("exists", p.stderr)
        run("simulate", "--duration", "0.02", "--out", db, "--quiet", "--overwrite", check_exit=0)
        with sqlite3.connect(db) as c:
            self.assertEqual(c.execute("SELECT COUNT(*) FROM plant_truth").fetchone()[0], 40)

    def test_plot_writes_pngs(self):
        d = workdir("plot")
        run("log", "plot", self.db, "--out", d, check_exit=0)
        pngs = [f for f in os.listdir(d) if f.endswith(".png")]
        self.assertGreaterEqual(len(pngs), 3, pngs)
        for f in pngs:
            with open(os.path.join(d, f), "rb") as fh:
                self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n", f)

    def test_params_file_of_the_right_model_is_used(self):
        d = workdir("params")
        db = os.path.join(d, "rig.db")
        run("simulate", "--plant", "tilt4", "--params", os.path.join(PARAMS, "tilt4-rig.yaml"),
            "--duration", "0.01", "--out", db, "--quiet", check_exit=0)
        with sqlite3.connect(db) as c:
            meta = dict(c.execute("SELECT key, value FROM _meta").fetchall())
        values = {}
        for line in meta["plant_params"].splitlines():
            key, _, rest = line.partition(":")
            try:
                values[key.strip()] = float(rest.split("#")[0])
            except ValueError:
                pass
        self.assertAlmostEqual(values["c_s"], 2.656e-4, delta=1e-12)  # tilt4-rig.yaml, not the default 0
        self.assertAlmostEqual(values["varphi"], 100.0)
        self.assertIn("--params", meta["command_line"])


class BadInput(unittest.TestCase):
    """A clear one-line error and exit 2 (usage) or 1 (runtime failure); never a crash."""

    @classmethod
    def setUpClass(cls):
        cls.dir = workdir("bad-input")
        cls.db = os.path.join(cls.dir, "run.db")
        run("simulate", "--duration", "0.01", "--out", cls.db, "--quiet", check_exit=0)

    def expect_error(self, args, code, mention):
        p = run(*args)
        cmd = "hdrive " + " ".join(args)
        self.assertEqual(p.returncode, code, "%s: exit %d\n%s" % (cmd, p.returncode, p.stderr))
        lines = [line for line in p.stderr.splitlines() if line.strip()]
        self.assertEqual(len(lines), 1, "%s: not one line:\n%s" % (cmd, p.stderr))
        self.assertIn(mention, lines[0], cmd)
        self.assertNotIn("terminate called", p.stderr)
        self.assertEqual(p.stdout.strip(), "", "%s printed a result despite the error" % cmd)

    def test_unknown_option(self):
        self.expect_error(["simulate", "--bogus"], 2, "--bogus")
        self.expect_error(["analyze", "tracking-dynamics", "--accel", "1,0", "--bogus"], 2, "--bogus")
        self.expect_error(["log", "export", self.db, "--topic", "plant_truth", "--bogus"], 2, "--bogus")

    def test_bad_set_at_and_param(self):
        # A scheduled change is validated before the run, by the rules of docs/parameters.md.
        out = os.path.join(self.dir, "set-at.db")
        for spec, mention in (("10:supervisor.k0=0", "not_hurwitz"), ("10:servo.current_limit=6", "above_hardware_limit"),
                              ("10:servo.current_limit=nan", "not_finite"), ("10:servo.gain=1", "unknown_name"),
                              ("10:supervisor.circle_radius=0.1", "not_while_running"),
                              ("10:telemetry.rate=50", "unknown_service"), ("10servo.k0", "K:SERVICE.NAME=VALUE")):
            self.expect_error(["simulate", "--duration", "0.01", "--out", out, "--set-at", spec], 2, mention)
            self.assertFalse(os.path.exists(out), spec)
        self.expect_error(["param", "set", "servo", "crossover_hz"], 2, "NAME VALUE")
        self.expect_error(["param", "set", "servo", "crossover_hz", "abc"], 2, "wrong_type")
        self.expect_error(["param", "get", "nobody", "x"], 2, "nobody")
        self.expect_error(["param", "frob", "servo"], 2, "frob")
        self.expect_error(["param", "set", "servo", "current_limit", "4", "--at-sample", "-3"], 2, "-3")

    def test_bad_choice(self):
        self.expect_error(["simulate", "--plant", "flexible"], 2, "flexible")
        self.expect_error(["simulate", "--controller", "pid"], 2, "pid")
        self.expect_error(["simulate", "--experiment", "spiral"], 2, "spiral")
        self.expect_error(["analyze", "controllability", "--model", "tilt5"], 2, "tilt5")
        self.expect_error(["log", "export", self.db, "--topic", "plant_truth", "--format", "xls"], 2, "xls")

    def test_bad_number(self):
        self.expect_error(["simulate", "--duration", "-1"], 2, "--duration")
        self.expect_error(["simulate", "--rate", "fast"], 2, "--rate")

    def test_missing_and_unknown_topic(self):
        self.expect_error(["log", "export", self.db], 2, "--topic")
        self.expect_error(["log", "export", self.db, "--topic", "nope"], 1, "nope")
        self.expect_error(["log", "export", self.db, "--topic", "nope", "--format", "mat",
                           "--out", os.path.join(self.dir, "nope.mat")], 1, "nope")
        self.assertFalse(os.path.exists(os.path.join(self.dir, "nope.mat")))

    def test_missing_log_file(self):
        self.expect_error(["log", "topics", os.path.join(self.dir, "missing.db")], 1, "missing.db")

    def test_params_of_the_wrong_model(self):
        self.expect_error(["simulate", "--plant", "tilt4", "--params", os.path.join(PARAMS, "rigid3-table-4-1.yaml"),
                           "--out", os.path.join(self.dir, "w1.db")], 2, "rigid3")
        self.expect_error(["simulate", "--plant", "rigid3", "--params", os.path.join(PARAMS, "tilt4-rig.yaml"),
                           "--out", os.path.join(self.dir, "w2.db")], 2, "tilt4")
        self.assertFalse(os.path.exists(os.path.join(self.dir, "w1.db")))
        self.expect_error(["analyze", "tracking-dynamics", "--accel", "1,0", "--params",
                           os.path.join(PARAMS, "tilt4-rig.yaml")], 1, "tilt4")
        self.expect_error(["simulate", "--params", os.path.join(self.dir, "none.yaml")], 1, "none.yaml")

    def test_malformed_lists(self):
        for bad in ("1", "1,2,3", "1,,", "a,b", "1;2", "", "1e999,0"):
            self.expect_error(["analyze", "tracking-dynamics", "--accel", bad], 2, "--accel")
        for bad in ("1,2", "1,a,2,3", ",,,", "0,0,0.3,0,0"):
            self.expect_error(["analyze", "controllability", "--at", bad], 2, "--at")
        self.expect_error(["analyze", "controllability", "--model", "rigid3", "--at", "0,0,0,0"], 2, "--at")

    # Non-finite numbers would print bare nan (not JSON) and a meaningless "stable".
    def test_non_finite_numbers_in_lists(self):
        for bad in ("1,nan", "inf,0"):
            self.expect_error(["analyze", "tracking-dynamics", "--accel", bad], 2, "--accel")
        self.expect_error(["analyze", "controllability", "--at", "0,nan,0.3,0"], 2, "--at")

    def test_unknown_subcommands(self):
        for args, mention in ((["bogus"], "bogus"), (["analyze", "bogus"], "bogus"), (["log", "bogus"], "bogus")):
            p = run(*args)
            self.assertEqual(p.returncode, 2, args)
            self.assertIn(mention, p.stderr)


class Spectrum(unittest.TestCase):
    """`hdrive log spectrum` / the spectrum.png of `hdrive log plot`: Welch (Hann, 1024, 512 overlap),
    peaks where the signal's frequency is, marks from the log's meta."""

    N = 1024  # A.5's segment

    @staticmethod
    def read_csv(text):
        marks = [(l.split(",")[1], float(l.split(",")[2])) for l in text.splitlines() if l.startswith("# mark,")]
        rows = [l for l in text.splitlines() if not l.startswith("#")]
        table = list(csv.DictReader(io.StringIO("\n".join(rows))))
        return marks, {k: [float(r[k]) for r in table] for k in table[0]}

    def spectrum(self, db, *args):
        return self.read_csv(run("log", "spectrum", db, "--csv", *args, check_exit=0).stdout)

    def peak(self, data, column):
        p = data[column]
        return max(range(1, len(p)), key=lambda j: p[j])

    def test_a_logged_sinusoid_peaks_at_its_nearest_bin(self):
        d = workdir("spectrum-sine")
        db = os.path.join(d, "sine.db")
        run("simulate", "--duration", "3", "--out", db, "--quiet", check_exit=0)
        # e_x replaced by a sine between bins: 85.3 Hz at fs = 2 kHz is bin 43.67 of 1024. The Hann
        # main lobe falls off monotonically within 2 bins of f0, so the largest bin is the nearest.
        f0, amplitude = 85.3, 1e-4
        with sqlite3.connect(db) as c:
            c.execute("UPDATE servo_telemetry SET e_x = ? * sin(2 * pi() * ? * t)", (amplitude, f0))
        marks, data = self.spectrum(db, "--topic", "servo_telemetry", "--column", "e_x", "--from", "0")
        df = data["f"][1] - data["f"][0]
        self.assertAlmostEqual(df, 2000.0 / self.N, delta=1e-9)
        self.assertEqual(self.peak(data, "e_x"), round(f0 / df))
        self.assertEqual(len(data["f"]), self.N // 2 + 1)
        self.assertEqual(marks, [])  # nominal vimfc run: nothing configured to mark

    def test_chained_orbit_peaks_at_one_over_eps_and_its_harmonics_are_marked(self):
        d = workdir("spectrum-chained")
        db = os.path.join(d, "chained.db")
        run("simulate", "--controller", "chained", "--no-switch-off", "--out", db, "--quiet", check_exit=0)
        marks, data = self.spectrum(db)
        # Without the switch-off the motion ends on x1 = x1d + rho_min sin(omega t), omega = 2 pi / eps
        # (chained_form_controller.h), eps = 0.25 s (Table A.1, logged as chained_eps): 4 Hz.
        with sqlite3.connect(db) as c:
            eps = float(c.execute("SELECT value FROM _meta WHERE key = 'chained_eps'").fetchone()[0])
        self.assertEqual(eps, 0.25)
        self.assertEqual(marks[0], ("1/eps", 1 / eps))
        self.assertEqual([f for _, f in marks], [k / eps for k in range(1, len(marks) + 1)])
        df = data["f"][1] - data["f"][0]
        self.assertEqual(self.peak(data, "y1"), round(1 / eps / df))
        self.assertIn("theta", data)

    def test_twin_run_marks_the_configured_resonances_and_plot_draws_it(self):
        d = workdir("spectrum-twin")
        db = os.path.join(d, "twin.db")
        run("simulate", "--plant", "tilt4", "--params", os.path.join(PARAMS, "rig.yaml"), "--duration", "3",
            "--out", db, "--quiet", check_exit=0)
        configured = {}
        with open(os.path.join(PARAMS, "rig.yaml")) as f:
            for line in f:
                key, _, rest = line.partition(":")
                if key.strip() in ("mode1_frequency", "mode2_frequency"):
                    configured[key.strip()[:5]] = float(rest.split("#")[0])
        marks, data = self.spectrum(db)
        self.assertEqual(marks, [("mode 1", configured["mode1"]), ("mode 2", configured["mode2"])])
        self.assertEqual(sorted(data), ["e_x", "e_y1", "e_y2", "f"])
        out = os.path.join(d, "plots")
        run("log", "plot", db, "--out", out, check_exit=0)
        with open(os.path.join(out, "spectrum.png"), "rb") as fh:
            self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n")

    def test_too_short_a_log_is_refused_and_plot_skips_the_spectrum(self):
        d = workdir("spectrum-short")
        db = os.path.join(d, "short.db")
        run("simulate", "--duration", "0.4", "--out", db, "--quiet", check_exit=0)
        p = run("log", "spectrum", db, "--from", "0", check_exit=1)
        self.assertIn("fewer than one Welch segment", p.stderr)
        p = run("log", "plot", db, "--out", os.path.join(d, "plots"), check_exit=0)
        self.assertIn("no spectrum.png", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "plots", "spectrum.png")))
        p = run("log", "spectrum", db, "--column", "nope", "--from", "0", check_exit=1)
        self.assertIn("nope", p.stderr)


class Help(unittest.TestCase):
    def test_help_on_every_subcommand_exits_0(self):
        for args in (["--help"], ["help"], ["simulate", "--help"], ["analyze", "--help"],
                     ["analyze", "controllability", "--help"], ["analyze", "tracking-dynamics", "--help"],
                     ["log", "--help"], ["log", "topics", "--help"], ["log", "export", "--help"],
                     ["log", "plot", "--help"], ["log", "quality", "--help"], ["log", "spectrum", "--help"],
                     ["simulate", "-h"], ["param", "--help"], ["analyze", "servo-design", "--help"]):
            p = run(*args)
            self.assertEqual(p.returncode, 0, args)
            self.assertIn("usage", p.stdout.lower(), args)
            self.assertEqual(p.stderr, "", args)

    def test_version(self):
        p = run("version", check_exit=0)
        self.assertTrue(p.stdout.startswith("hdrive "))


if __name__ == "__main__":
    os.makedirs(WORKDIR, exist_ok=True)
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
