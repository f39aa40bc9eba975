# Helpers of the security tests (sourced): the transport tests' helpers (start, wait_line,
# finish, expect, fail) plus a fresh `hdrive security init` folder and secured configurations.
source "$(dirname "$0")/../transport/lib.sh"
# The EXIT trap's kill of a probe that already ended must not fail a script under set -e.
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; }

# A script run as several tests names its own scratch folder (TEST_NAME) so they can run at once.
if [ -n "${TEST_NAME:-}" ]; then
  WORK_DIR="${WORK}/${TEST_NAME}"
  rm -rf "$WORK_DIR" && mkdir -p "$WORK_DIR"
fi

# init_dir [OPTIONS]: writes $SEC with hdrive security init (only the identities the tests use).
SEC="$WORK_DIR/sec"
init_dir() {
  "$HDRIVE" security init "$SEC" --services sim,servo,logger --tools operator,viewer --days 2 "$@" > "$WORK_DIR/init.out" 2>&1 \
    || fail "hdrive security init failed: $(cat "$WORK_DIR/init.out")"
}

# secured VENDOR DOMAIN IDENTITY: a transport file for a secured loopback participant; prints its path.
secured() {
  local f="$WORK_DIR/$3-$1.yaml"
  printf 'transport:\n  domain: %s\n  dds: %s\n  shm: off\n  multicast: false\n  peers: [127.0.0.1]\n  interface: lo\n  security: {dir: %s, identity: %s}\n' \
    "$2" "$1" "$SEC" "$3" > "$f"
  echo "$f"
}
