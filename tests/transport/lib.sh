# Shared helpers of the transport test scripts (sourced). Environment from CTest:
#   PROBE   path of hdrive-transport-probe     SRC  source tree      WORK  scratch folder
# Every test passes its own DOMAIN (fixed per test) so tests can run in parallel.
set -u
WORK_DIR="${WORK}/$(basename "$0" .sh)"
rm -rf "$WORK_DIR" && mkdir -p "$WORK_DIR"
PIDS=()

# Transport flags for a loopback test graph on domain $1 with shm $2.
tflags() { echo "--domain $1 --interface lo --multicast off --peer 127.0.0.1 --shm $2"; }

fail() { echo "FAIL: $*"; for f in "$WORK_DIR"/*.out; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done; exit 1; }

# start NAME ARGS...: runs the probe in the background, output in NAME.out. No timeout wrapper,
# so PID_NAME is the probe itself (kill -9 must hit it); the probe's own --timeout/--count end it,
# and the EXIT trap kills whatever is left.
start() {
  local name=$1; shift
  "$PROBE" "$@" > "$WORK_DIR/$name.out" 2>&1 &
  PIDS+=($!)
  eval "PID_$name=$!"
}

# wait_line NAME PATTERN SECONDS: waits until NAME.out contains PATTERN.
wait_line() {
  local i
  for ((i = 0; i < $3 * 10; i++)); do grep -q "$2" "$WORK_DIR/$1.out" 2>/dev/null && return 0; sleep 0.1; done
  fail "$1 did not print '$2' within $3 s"
}

# finish NAME: waits for NAME and fails unless it exited 0.
finish() {
  local pid; eval "pid=\$PID_$1"
  wait "$pid" || fail "$1 exited with $?"
  # The transport's own check (domain_ports.h): a test on such a domain can receive another's data.
  ! grep -q "ephemeral port range" "$WORK_DIR/$1.out" || fail "$1: the test's domain lies in the ephemeral port range (docs/transport.md, \"Domain ids\")"
}

# expect NAME PATTERN: NAME.out must contain PATTERN (grep -E).
expect() { grep -Eq "$2" "$WORK_DIR/$1.out" || fail "$1: expected '$2'"; }

cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; }
trap cleanup EXIT

# vflags DOMAIN SHM VENDOR: tflags plus the DDS implementation (cyclonedds | fastdds).
vflags() { echo "$(tflags "$1" "$2") --dds $3"; }
