#!/usr/bin/env bash
# package.install_run: `cmake --install` into a fresh prefix, then the installed hdrive runs the
# lockstep demo with the source and build trees hidden (an empty tmpfs over each, in a private
# mount namespace), and its log equals the build tree's own run of the same demo row for row.
#   install_run.sh SRC BUILD DOMAIN
set -euo pipefail
SRC=$1 BUILD=$2 DOMAIN=$3
source "$(dirname "$0")/lib.sh"
FLAGS="--domain $DOMAIN --interface lo --multicast off --peer 127.0.0.1 --shm off"

for f in bin/hdrive bin/hdrive-sim bin/hdrive-servo bin/hdrive-supervisor bin/hdrive-logger bin/hdrive-telemetry \
         bin/hdrive-bridge share/hdrive/deploy/sim-graph.yaml share/hdrive/deploy/roudi.toml \
         share/hdrive/sim/params/rigid3-table-4-1.yaml share/hdrive/scripts/plot_run.py share/hdrive/idl/hdrive.idl \
         share/hdrive/dashboard/index.html lib/cmake/hdrive/hdriveConfig.cmake lib/libhdrive_control.a \
         include/hdrive/control/high_level_controller.h lib/systemd/system/hdrive@.service; do
  [[ -e $PREFIX/$f ]] || fail "not installed: $f"
done
grep -qx "ExecStart=$PREFIX/bin/hdrive-%i --config \${HDRIVE_DEPLOYMENT}" "$PREFIX/lib/systemd/system/hdrive@.service" \
  || fail "hdrive@.service does not start the installed binaries: $(grep ExecStart "$PREFIX/lib/systemd/system/hdrive@.service")"
grep -q "iox-roudi -c $PREFIX/share/hdrive/deploy/roudi.toml" "$PREFIX/lib/systemd/system/iox-roudi.service" \
  || fail "iox-roudi.service does not name the installed roudi.toml"
# Nothing installed names the trees it came from (a compiled-in path would).
if grep -rlF "$SRC" "$PREFIX" > "$WORK/named"; then fail "installed files name the source tree: $(cat "$WORK/named")"; fi
if grep -rlF "$(realpath "$BUILD")" "$PREFIX" > "$WORK/named"; then fail "installed files name the build tree: $(cat "$WORK/named")"; fi

# The build tree's run, then the installed one with both trees hidden.
"$BUILD/bin/hdrive" demo --lockstep --duration 3 --out "$WORK/built" $FLAGS > "$WORK/built.out" 2>&1 \
  || { cat "$WORK/built.out"; fail "build tree's demo"; }
hidden "$PREFIX/bin/hdrive" --help > "$WORK/help.out" 2>&1 || { cat "$WORK/help.out"; fail "installed hdrive --help"; }
hidden "$PREFIX/bin/hdrive" demo --lockstep --duration 3 --out "$WORK/installed" $FLAGS > "$WORK/installed.out" 2>&1 \
  || { cat "$WORK/installed.out"; fail "installed demo (source tree hidden)"; }
grep -q "usage: hdrive" "$WORK/help.out" || fail "installed hdrive --help: $(head -3 "$WORK/help.out")"
grep -q "samples  *6000 over 3.000 s" "$WORK/installed.out" || { cat "$WORK/installed.out"; fail "installed demo: not 6000 samples"; }
[[ -s $WORK/installed/states.png ]] || fail "installed demo drew no states.png (share/hdrive/scripts/plot_run.py)"

# Deterministic lockstep: the same binaries give the same rows.
for table in measured_state current_command servo_setpoint supervisor_telemetry; do
  a=$(sqlite3 "$WORK/built/run.db" "SELECT count(*) FROM $table")
  sqlite3 "$WORK/built/run.db" "SELECT * FROM $table" > "$WORK/a.txt"
  sqlite3 "$WORK/installed/run.db" "SELECT * FROM $table" > "$WORK/b.txt"
  [[ $(wc -l < "$WORK/a.txt") -gt 5000 ]] || fail "$table: only $(wc -l < "$WORK/a.txt") rows in the build tree's run"
  cmp -s "$WORK/a.txt" "$WORK/b.txt" || fail "$table differs between the build tree's and the installed run ($a rows)"
done
echo "ok: installed under $PREFIX, demo run with the source tree hidden, logs equal to the build tree's"
