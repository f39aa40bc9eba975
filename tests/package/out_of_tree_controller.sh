#!/usr/bin/env bash
# package.out_of_tree_controller: a lab's own controller as a separate CMake project against the
# installed package, loaded by the installed hdrive without rebuilding it. The example plugin
# (examples/controllers/vimfc_example, copied out of the source tree) is built with only
# find_package(hdrive) from a fresh prefix; then, with the source and build trees hidden (an empty
# tmpfs over each, private mount namespace), the installed `hdrive simulate` runs it in lockstep
# through HDRIVE_CONTROLLER_PATH. It writes the VIMFC law with the report's default gains, so its
# log must equal the built-in vimfc's row for row; with other gains (k0 80, k1 1600) it must not.
#   out_of_tree_controller.sh SRC BUILD
set -euo pipefail
SRC=$1 BUILD=$2
source "$(dirname "$0")/lib.sh"
cp -r "$SRC/examples/controllers/vimfc_example" "$WORK/plugin-src"
# No path into the source or build tree: only the installed package is found.
(cmake -S "$WORK/plugin-src" -B "$WORK/plugin-build" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_BUILD_TYPE=Release \
   && cmake --build "$WORK/plugin-build" -j2) > "$WORK/plugin.log" 2>&1 || { cat "$WORK/plugin.log"; fail "building the plugin against the installed package"; }
grep -q "hdrive_DIR:PATH=$PREFIX/lib/cmake/hdrive" "$WORK/plugin-build/CMakeCache.txt" || fail "find_package(hdrive) did not find the installed package"
[[ -f $WORK/plugin-build/libhdrive_controller_vimfc_example.so ]] || fail "no libhdrive_controller_vimfc_example.so"

run() {  # NAME ARGS...: the installed hdrive simulate, the trees hidden
  local name=$1; shift
  hidden env HDRIVE_CONTROLLER_PATH="$WORK/plugin-build" "$PREFIX/bin/hdrive" simulate --experiment periodic \
    --duration 2 --out "$WORK/$name.db" "$@" > "$WORK/$name.out" 2>&1 || { cat "$WORK/$name.out"; fail "installed hdrive simulate $*"; }
}
run builtin --controller vimfc
run plugin --controller plugin:vimfc_example
run plugin-gains --controller plugin:vimfc_example --controller-config "{k0: 80, k1: 1600}"
tables="measured_state servo_setpoint supervisor_telemetry servo_telemetry current_command plant_truth"
for table in $tables; do
  sqlite3 "$WORK/builtin.db" "SELECT * FROM $table" > "$WORK/a.txt"
  sqlite3 "$WORK/plugin.db" "SELECT * FROM $table" > "$WORK/b.txt"
  [[ $(wc -l < "$WORK/a.txt") -eq 4000 ]] || fail "$table: $(wc -l < "$WORK/a.txt") rows, not 4000"
  cmp -s "$WORK/a.txt" "$WORK/b.txt" || fail "$table: the out-of-tree plugin's run differs from the built-in vimfc's"
done
differ=$(sqlite3 "$WORK/plugin.db" "ATTACH '$WORK/plugin-gains.db' AS g; SELECT COUNT(*) FROM current_command a JOIN g.current_command b USING(seq) WHERE a.i_x != b.i_x")
[[ $differ -gt 1000 ]] || fail "other gains changed only $differ of 4000 commands: the configuration did not reach the plugin"
[[ $(sqlite3 "$WORK/plugin.db" "SELECT value FROM _meta WHERE key = 'controller'") == "plugin:vimfc_example" ]] || fail "the log does not name the plugin"
echo "ok: the plugin built against $PREFIX alone; its lockstep run equals the built-in vimfc's (6 tables x 4000 rows); other gains change $differ commands"
