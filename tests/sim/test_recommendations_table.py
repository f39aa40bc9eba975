#!/usr/bin/env python3
"""scripts/recommendations end to end on short runs (issue 18): the table is produced from the
runs' logs. Every figure of the markdown is recomputed here from the logs the script kept
(independent SQL, not the script's code) and must match the printed digits; a log changed after
the run changes the table regenerated from it. The tracking bound of the tilt-aware law without
servo is TiltDirect.TracksBothExperimentsOnTheTwinWithinTheBoundItsEffectsGive (hdrive_sim_tests).
Usage: test_recommendations_table.py HDRIVE SOURCE_DIR WORK_DIR"""
import json, math, os, re, shutil, sqlite3, subprocess, sys

hdrive, source, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
script = os.path.join(source, "scripts", "recommendations")
out, js = os.path.join(work, "table.md"), os.path.join(work, "table.json")


def generate():
    subprocess.run([sys.executable, script, "--hdrive", hdrive, "--params", os.path.join(source, "sim/params/rig.yaml"),
                    "--duration", "3", "--work", os.path.join(work, "logs"), "--out", out, "--json", js],
                   check=True, cwd=source, capture_output=True)
    return open(out).read(), json.load(open(js))


def fmt(v):
    return f"{v:.3g}"


def recomputed(db, after=2.0):
    con = sqlite3.connect(db)
    e = [v for r in con.execute("SELECT e_x, e_y1, e_y2 FROM servo_telemetry WHERE t >= ?", (after,)) for v in r]
    r = [math.hypot(a, b) for a, b in con.execute(
        "SELECT e_r_x, e_r_y FROM supervisor_telemetry WHERE t >= ? AND state = 2", (after,))]
    phi = [p for (p,) in con.execute("SELECT phi FROM plant_truth WHERE t >= ?", (after,))]
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))
    return {"servo_rms": rms(e), "servo_peak": max(map(abs, e)), "tracking_rms": rms(r), "tracking_peak": max(r),
            "phi_rms": rms(phi), "phi_peak": max(map(abs, phi))}


failures = []
text, results = generate()
rows = [line for line in text.splitlines() if line.startswith("| ")]
assert len(results) == 26, len(results)
for name, m in results.items():
    mine = recomputed(m["log"])
    for key, value in mine.items():
        if not math.isclose(value, m[key], rel_tol=1e-12):
            failures.append(f"{name} {key}: script {m[key]} vs log {value}")
    # Each twin run's tracking RMS (a nominal run's servo RMS) appears with the script's digits.
    key = "servo_rms" if "nominal" in name else "tracking_rms"
    if fmt(mine[key]) not in text:
        failures.append(f"{name}: {key} {fmt(mine[key])} not in the table")
# The direct-drive rows carry the logs' tracking and tilt figures.
for comp in ("off", "friction", "friction+cogging"):
    m = recomputed(results[f"periodic-tilt-direct-ff1-{comp.replace('+', '-')}"]["log"])
    cells = [fmt(m["tracking_rms"]), fmt(m["tracking_peak"]), fmt(m["phi_rms"]), fmt(m["phi_peak"])]
    if not any(f"| tilt-aware law, no servo | {comp} | " + " | ".join(cells) in row for row in rows):
        failures.append(f"tilt-direct {comp}: no row with {cells}")
# The reduction factor is the ratio of the two logs' servo RMS.
on = recomputed(results["periodic-vimfc-ff1-off"]["log"])
off = recomputed(results["periodic-vimfc-ff0-off"]["log"])
if not re.search(r"\| rigid law \+ servo \| " + re.escape(fmt(off["servo_rms"] / on["servo_rms"])) + r" \|", text):
    failures.append(f"periodic feed-forward factor {fmt(off['servo_rms'] / on['servo_rms'])} not in the table")
# Produced from the logs: doubling one log's errors changes the table regenerated from it. The
# script reruns hdrive, so the log is changed through a wrapper that edits it after each run.
wrapper = os.path.join(work, "hdrive-edited")
with open(wrapper, "w") as f:
    f.write(f"""#!/bin/sh
"{hdrive}" "$@" || exit $?
case "$*" in *periodic-tilt-direct-ff1-off.db*)
  out=""; prev=""
  for a in "$@"; do [ "$prev" = "--out" ] && out="$a"; prev="$a"; done
  sqlite3 "$out" "UPDATE supervisor_telemetry SET e_r_x = 2 * e_r_x, e_r_y = 2 * e_r_y" ;;
esac
""")
os.chmod(wrapper, 0o755)
hdrive_real, hdrive = hdrive, wrapper
text2, results2 = generate()
a, b = results["periodic-tilt-direct-ff1-off"]["tracking_rms"], results2["periodic-tilt-direct-ff1-off"]["tracking_rms"]
if not math.isclose(b, 2 * a, rel_tol=1e-9) or fmt(b) not in text2:
    failures.append(f"edited log: tracking RMS {b} (expected {2 * a}) not carried into the table")
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("ok: table computed from", len(results), "logs")
