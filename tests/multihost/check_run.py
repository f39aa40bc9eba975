#!/usr/bin/env python3
"""Checks the logger's file of three_hosts.sh: tracking error small after the transient of the
last running segment; the control outage visible (a gap in supervisor telemetry, during which
the servo telemetry, still reaching desk from rig, reports holding: status bit 3)."""
import sqlite3, sys

db = sqlite3.connect(sys.argv[1])
sup = db.execute("select t, state, e_r_x, e_r_y from supervisor_telemetry order by t").fetchall()
servo = db.execute("select t, status from servo_telemetry order by t").fetchall()
failures = []
if not sup or not servo:
    print("FAIL: empty log tables"); sys.exit(1)
# The outage: the longest gap in supervisor telemetry (2 kHz normally).
gap, gap_at = 0.0, 0.0
for (t0, *_), (t1, *_) in zip(sup, sup[1:]):
    if t1 - t0 > gap:
        gap, gap_at = t1 - t0, t0
print(f"longest supervisor telemetry gap {gap:.2f} s at t = {gap_at:.2f} s")
if gap < 1.0:
    failures.append("the log shows no outage of the control host (gap < 1 s)")
held = [t for t, st in servo if gap_at < t < gap_at + gap and st & 8]
print(f"servo samples holding during the outage: {len(held)}")
if not held:
    failures.append("the servo did not hold while the supervisor was unreachable")
# The last running segment after the outage: error after a 5 s transient.
run = [r for r in sup if r[0] > gap_at + gap and r[1] == 2]
if not run:
    failures.append("no running segment after the outage")
else:
    settled = [r for r in run if r[0] > run[0][0] + 5.0]
    length = run[-1][0] - run[0][0]
    if not settled:
        # No NaN in a check: say what the log shows instead (the run ended, or faulted, too soon).
        after = [st for t, st, *_ in sup if t > run[-1][0]][:1]
        failures.append(f"the running segment after the outage lasted {length:.2f} s, not the 5 s transient "
                        f"(state after it: {after[0] if after else 'end of log'})")
        worst = None
    else:
        worst = max(max(abs(r[2]), abs(r[3])) for r in settled)
        print(f"running {length:.1f} s after the outage; max |e_r| after 5 s: {worst:.3g} m")
    # Calibrated, not derived: one process (hdrive simulate, same file) tracks to 8e-8 m after 5 s;
    # healthy three-host runs showed 1.25 mm and 1.7 mm (late/missing commands over the links of a
    # loaded 2-core machine). 5 mm is about 3x the worst healthy run (docs/deployment.md).
    if worst is not None and not worst < 0.005:
        failures.append(f"tracking error after the transient {worst} m (bound 0.005 m)")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
