#!/usr/bin/python3
"""CTest driver for scripts/plot_run.py.

Usage: test_plot_run.py SCRIPT FIXTURE_PROGRAM WORKDIR
FIXTURE_PROGRAM (make_plot_fixture) writes a log with the C++ LogWriter; the failure cases are
made from it with python's sqlite3 (a table dropped, a column missing).
"""

import os
import shutil
import sqlite3
import struct
import subprocess
import sys
import unittest
import zlib

SCRIPT, FIXTURE, WORKDIR = sys.argv[1:4]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_size(path):
    """(width, height) of a PNG after checking its signature and every chunk's CRC."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == PNG_SIGNATURE, "%s: not a PNG" % path
    pos, chunks, size = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert zlib.crc32(kind + body) == crc, "%s: bad CRC in %s" % (path, kind)
        if kind == b"IHDR":
            size = struct.unpack(">II", body[:8])
        chunks.append(kind)
        pos += 12 + length
    assert chunks[0] == b"IHDR" and chunks[-1] == b"IEND" and b"IDAT" in chunks, chunks
    return size


def run(*args):
    return subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True)


class PlotRun(unittest.TestCase):
    def setUp(self):
        self.dir = os.path.join(WORKDIR, self.id().split(".")[-1])
        shutil.rmtree(self.dir, ignore_errors=True)
        os.makedirs(self.dir)

    def fixture(self, *extra):
        path = os.path.join(self.dir, "run.db")
        subprocess.run([FIXTURE, path] + list(extra), check=True)
        return path

    def test_writes_three_valid_pngs(self):
        out = os.path.join(self.dir, "figures")
        result = run(self.fixture(), "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        for name in ("states.png", "errors_currents.png", "servo_errors.png"):
            width, height = png_size(os.path.join(out, name))
            self.assertGreater(width, 400, name)
            self.assertGreater(height, 300, name)

    def test_no_servo_table_no_servo_figure(self):
        out = os.path.join(self.dir, "figures")
        result = run(self.fixture("--no-servo"), "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "states.png")))
        self.assertFalse(os.path.exists(os.path.join(out, "servo_errors.png")))

    def test_missing_table_exits_2_naming_it(self):
        path = self.fixture()
        with sqlite3.connect(path) as db:
            db.execute("DROP TABLE supervisor_telemetry")
        result = run(path, "--out", os.path.join(self.dir, "figures"))
        self.assertEqual(result.returncode, 2)
        self.assertIn("supervisor_telemetry", result.stderr)

    def test_missing_column_exits_2_naming_it(self):
        path = self.fixture()
        with sqlite3.connect(path) as db:
            db.execute("ALTER TABLE plant_truth DROP COLUMN theta_dot")
        result = run(path, "--out", os.path.join(self.dir, "figures"))
        self.assertEqual(result.returncode, 2)
        self.assertIn("theta_dot", result.stderr)

    def test_unreadable_files_exit_2(self):
        result = run(os.path.join(self.dir, "missing.db"), "--out", self.dir)
        self.assertEqual(result.returncode, 2)
        self.assertIn("missing.db", result.stderr)
        garbage = os.path.join(self.dir, "garbage.db")
        with open(garbage, "w") as f:
            f.write("not sqlite " * 20)
        result = run(garbage, "--out", self.dir)
        self.assertEqual(result.returncode, 2)
        self.assertIn("garbage.db", result.stderr)

    def test_spectrum_csv_gives_spectrum_png(self):
        csv_path = os.path.join(self.dir, "spectrum.csv")
        with open(csv_path, "w") as f:
            f.write("# welch: synthetic\n# mark,1/eps,4\n# mark,mode 1,85\nf,e_x,e_y1\n")
            for j in range(513):
                f.write("%r,%r,%r\n" % (j * 2000 / 1024, 1e-9 / (1 + j), 1e-10 if j else 0.0))
        out = os.path.join(self.dir, "figures")
        result = run(self.fixture(), "--out", out, "--spectrum", csv_path)
        self.assertEqual(result.returncode, 0, result.stderr)
        width, height = png_size(os.path.join(out, "spectrum.png"))
        self.assertGreater(width, 400)
        self.assertGreater(height, 300)
        with open(csv_path, "w") as f:
            f.write("t,e_x\n0,1\n")
        result = run(self.fixture(), "--out", out, "--spectrum", csv_path)
        self.assertEqual(result.returncode, 2)
        self.assertIn("spectrum.csv", result.stderr)

    def test_help(self):
        result = run("--help")
        self.assertEqual(result.returncode, 0)
        self.assertIn("--out", result.stdout)
        self.assertIn("states.png", result.stdout)

    def test_missing_matplotlib_names_the_debian_package(self):
        # A directory that shadows matplotlib with a module whose import fails.
        shadow = os.path.join(self.dir, "shadow")
        os.makedirs(os.path.join(shadow, "matplotlib"))
        with open(os.path.join(shadow, "matplotlib", "__init__.py"), "w") as f:
            f.write("raise ImportError('No module named matplotlib (shadowed by the test)')\n")
        env = dict(os.environ, PYTHONPATH=shadow)
        result = subprocess.run([sys.executable, SCRIPT, self.fixture(), "--out", self.dir],
                                capture_output=True, text=True, env=env)
        self.assertEqual(result.returncode, 3)
        self.assertIn("python3-matplotlib", result.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
