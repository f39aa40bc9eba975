#!/bin/bash
# Without RouDi (private mount namespace with empty /tmp and /dev/shm, so the shared RouDi is not
# visible): shm on fails at once with a message saying how to start RouDi; shm auto runs over UDP
# and says so on stderr. The failure's time is asserted below 10 s against iceoryx's 60 s wait-and-abort.
source "$(dirname "$0")/lib.sh"
[ "$(id -u)" = 0 ] || { echo "needs root for unshare -m"; exit 77; }
# /tmp is replaced inside the namespace: a build or checkout under /tmp (a CI clone) would vanish,
# so the probe and the outputs live in /var/tmp while the namespace runs.
OUT=/var/tmp/hdrive-roudi-absent-$$
mkdir -p "$OUT" && cp "$PROBE" "$OUT/probe" || fail "cannot stage to $OUT"
trap 'cleanup; rm -rf "$OUT"' EXIT
cat > "$OUT/inner.sh" <<INNER
set -u
mount -t tmpfs tmpfs /tmp && mount -t tmpfs tmpfs /dev/shm || exit 90
F="--domain 68 --interface lo --multicast off --peer 127.0.0.1"
start=\$(date +%s.%N)
timeout 10 "$OUT/probe" --role pub --count 1 --linger 0 \$F --shm on > "$OUT/on.out" 2>&1
echo "rc=\$? elapsed=\$(echo "\$(date +%s.%N) - \$start" | bc)" >> "$OUT/on.out"
timeout 30 "$OUT/probe" --role sub --count 20 --tag 31 --timeout 20 \$F --shm auto > "$OUT/auto_sub.out" 2>&1 &
sub=\$!
timeout 30 "$OUT/probe" --role pub --count 20 --rate 50 --tag 31 \$F --shm auto > "$OUT/auto_pub.out" 2>&1
echo "rc=\$?" >> "$OUT/auto_pub.out"
wait \$sub; echo "rc=\$?" >> "$OUT/auto_sub.out"
INNER
unshare -m bash "$OUT/inner.sh" || fail "namespace set-up failed ($?)"
cp "$OUT"/*.out "$WORK_DIR"/
cat "$WORK_DIR/on.out"
expect on "^rc=2 "
# Failing "at once" asserted: iceoryx's own behaviour is a 60 s wait, then SIGABRT; ours answers
# from one connect() on RouDi's socket, so 10 s (the hang guard) separates the two on any machine.
elapsed=$(sed -n 's/^rc=[0-9]* elapsed=//p' "$WORK_DIR/on.out")
[ -n "$elapsed" ] && [ "$(echo "$elapsed < 10" | bc)" = 1 ] || fail "shm: on without RouDi took ${elapsed:-?} s to fail (iceoryx's 60 s wait?)"
expect on "RouDi is not running .* Start it with \`iox-roudi -c deploy/roudi.toml\`"
expect auto_pub "RouDi is not running \(/tmp/roudi\); shm: auto, so running without shared memory"
expect auto_pub "shm=0 loans=0"; expect auto_pub "^rc=0"
expect auto_sub "received=20 first=0 last=19 gaps=0"; expect auto_sub "^rc=0"
echo PASS
