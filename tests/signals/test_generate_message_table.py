#!/usr/bin/env python3
"""idl/generate_message_table.py: the real IDL and table give every topic once; a malformed IDL or
table stops the configuration with the file and line of the fault (never a half-written header)."""
import os
import subprocess
import sys
import tempfile
import unittest

SRC = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GENERATOR = os.path.join(SRC, "idl", "generate_message_table.py")
IDL = open(os.path.join(SRC, "idl", "hdrive.idl")).read()
TABLE = open(os.path.join(SRC, "idl", "topics.table")).read()


def run(idl=IDL, table=TABLE):
    with tempfile.TemporaryDirectory() as d:
        paths = [os.path.join(d, n) for n in ("hdrive.idl", "topics.table", "message_table.h")]
        for p, text in zip(paths, (idl, table)):
            open(p, "w").write(text)
        r = subprocess.run([sys.executable, GENERATOR] + paths, capture_output=True, text=True)
        out = open(paths[2]).read() if os.path.exists(paths[2]) else None
        return r.returncode, r.stderr, out


class Generator(unittest.TestCase):
    def test_real_sources(self):
        rc, err, out = run()
        self.assertEqual(rc, 0, err)
        rows = [l for l in TABLE.splitlines() if l.strip() and not l.startswith("#")]
        self.assertEqual(out.count("\n  T("), len(rows))
        self.assertIn('#define HDRIVE_TOPIC_COUNT %d' % len(rows), out)
        # A field keeps its unit and description; ParameterRequest is the table's unlogged example.
        self.assertIn('F(double, t, "s", "sample instant (source clock)")', out)
        self.assertIn('T(ParameterRequest, "hdrive/parameter_request", command, false, "operator"', out)

    def expect_error(self, idl=IDL, table=TABLE, where="", what=""):
        rc, err, out = run(idl, table)
        self.assertEqual(rc, 1, err)
        self.assertIsNone(out)
        self.assertIn(where, err)
        self.assertIn(what, err)

    def test_field_without_comment(self):
        idl = IDL.replace("double theta_dot;                // [rad/s] link rate", "double theta_dot;")
        line = IDL[:IDL.index("double theta_dot;                // [rad/s] link rate")].count("\n") + 1
        self.expect_error(idl=idl, where="hdrive.idl:%d:" % line, what="MeasuredState.theta_dot needs a trailing comment")

    def test_unknown_field_type(self):
        self.expect_error(idl=IDL.replace("  unsigned long flags;", "  float flags;", 1), what="type 'float'")

    def test_struct_without_topic(self):
        table = "\n".join(l for l in TABLE.splitlines() if "PlantTruth" not in l)
        self.expect_error(table=table, what="without a topic row: PlantTruth")

    def test_unknown_type_and_profile(self):
        bad_type = TABLE.replace("| PlantTruth ", "| PlantTruths ", 1)
        self.expect_error(table=bad_type, where="topics.table:", what="type PlantTruths is not a struct")
        bad_profile = TABLE.replace("| MeasuredState       | fast_path ", "| MeasuredState       | fastpath ", 1)
        self.expect_error(table=bad_profile, what="profile 'fastpath'")

    def test_topic_twice_and_logged_word(self):
        twice = TABLE.replace("hdrive/plant_truth ", "hdrive/measured_state ", 1)
        self.expect_error(table=twice, what="hdrive/measured_state listed twice")
        self.expect_error(table=TABLE.replace("| yes | sim        |", "| maybe | sim        |", 1), what="yes or no")


if __name__ == "__main__":
    unittest.main()
