#!/bin/bash
# private_roudi.sh ROUDI_TOML COMMAND [ARGS...]: run COMMAND with a RouDi of its own.
#
# iceoryx 2.0.3 cannot clean up after a process SIGKILLed while it holds a publisher port's
# (non-robust, process-shared) mutex: RouDi's monitor thread blocks on it for ever, and from
# then on no process can register (iceoryx#325, #779; docs/transport.md). The graph tests kill
# services on purpose, so each gets a private mount namespace with its own /tmp (RouDi's socket
# and lock) and /dev/shm (its segments) and its own RouDi: a wedged RouDi stays inside the test
# that wedged it. Paths under /tmp that COMMAND needs (the working directory and any argument
# under /tmp, e.g. a CI clone) are bound back into the private /tmp.
# Without root (no unshare -m), COMMAND runs as is, on the machine's RouDi.
# HDRIVE_PRIVATE_ROUDI_NONE=1: the private /tmp and /dev/shm without a RouDi (the test's
# `hdrive launch` starts its own); without root that test cannot run (exit 77, skipped).
set -u
[ $# -ge 2 ] || { echo "usage: private_roudi.sh ROUDI_TOML COMMAND [ARGS...]" >&2; exit 2; }
toml=$1; shift
if [ "$(id -u)" != 0 ] || ! command -v unshare > /dev/null; then
  if [ "${HDRIVE_PRIVATE_ROUDI_NONE:-}" = 1 ]; then echo "private_roudi.sh: needs root for a private /tmp: skipped" >&2; exit 77; fi
  echo "private_roudi.sh: not root, so running on the machine's RouDi" >&2
  exec "$@"
fi
if [ "${HDRIVE_PRIVATE_ROUDI_INNER:-}" != 1 ]; then
  stash=$(mktemp -d /var/tmp/hdrive-private-roudi.XXXXXX) || exit 1
  HDRIVE_PRIVATE_ROUDI_INNER=1 HDRIVE_PRIVATE_ROUDI_STASH=$stash unshare -m --propagation private bash "$0" "$toml" "$@"
  rc=$?
  rmdir "$stash" 2> /dev/null
  exit $rc
fi

# Inside the namespace: keep the /tmp entries in use, then replace /tmp and /dev/shm.
stash=$HDRIVE_PRIVATE_ROUDI_STASH
keep=()
for p in "$PWD" "$toml" "$@"; do
  case "$p" in /tmp/?*) top=${p#/tmp/}; keep+=("${top%%/*}") ;; esac
done
mount --bind /tmp "$stash" && mount -t tmpfs tmpfs /tmp && mount -t tmpfs tmpfs /dev/shm ||
  { echo "private_roudi.sh: cannot mount a private /tmp and /dev/shm" >&2; exit 1; }
for top in "${keep[@]}"; do
  [ -e "/tmp/$top" ] && continue
  if [ -d "$stash/$top" ]; then mkdir "/tmp/$top"; else touch "/tmp/$top"; fi
  mount --bind "$stash/$top" "/tmp/$top" || { echo "private_roudi.sh: cannot keep /tmp/$top" >&2; exit 1; }
done
cd "$PWD" || exit 1

if [ "${HDRIVE_PRIVATE_ROUDI_NONE:-}" = 1 ]; then exec "$@"; fi
log=/tmp/private-roudi.log
# As hdrive launch starts it: FIFO 85 on CPU 0 where permitted (docs/deployment.md).
policy=(chrt --other 0); chrt -f 85 true 2> /dev/null && policy=(chrt -f 85 taskset -c 0)
"${policy[@]}" iox-roudi -c "$toml" > "$log" 2>&1 < /dev/null &
roudi=$!
for _ in $(seq 100); do [ -S /tmp/roudi ] && break; kill -0 $roudi 2> /dev/null || break; sleep 0.05; done
if [ ! -S /tmp/roudi ]; then echo "private_roudi.sh: RouDi did not start:" >&2; cat "$log" >&2; exit 1; fi
"$@"
rc=$?
# A RouDi still alive but wedged does not stop on SIGTERM; its namespace goes with it anyway.
kill -TERM $roudi 2> /dev/null
for _ in $(seq 40); do kill -0 $roudi 2> /dev/null || break; sleep 0.05; done
if kill -0 $roudi 2> /dev/null; then
  echo "private_roudi.sh: this test's RouDi did not stop (wedged?); its log:" >&2
  tail -20 "$log" >&2
  kill -KILL $roudi 2> /dev/null
fi
exit $rc
