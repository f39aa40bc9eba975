#!/bin/bash
# The independent subscribers (vendor APIs + IDL only) receive hdrive/supervisor_telemetry from
# the probe publisher on both vendors, over loopback UDP with unicast peers.
#   interop.sh SUBSCRIBER(cyclone|fastdds) PUBLISHER_VENDOR(cyclonedds|fastdds) DOMAIN
set -u
SUBKIND=$1; VENDOR=$2; DOMAIN=$3; N=50
WORK_DIR="${WORK}/interop-$SUBKIND-$VENDOR"; rm -rf "$WORK_DIR" && mkdir -p "$WORK_DIR"
if [ "$SUBKIND" = cyclone ]; then
  export CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery>'
  "$CYCLONE_SUB" "$DOMAIN" $N 30 > "$WORK_DIR/sub.out" 2>&1 &
else
  "$FASTDDS_SUB" "$DOMAIN" $N 30 127.0.0.1 127.0.0.1 > "$WORK_DIR/sub.out" 2>&1 &
fi
SUB=$!
trap 'kill $SUB $PUB 2>/dev/null' EXIT
for i in $(seq 200); do grep -q ready=1 "$WORK_DIR/sub.out" && break; sleep 0.1; done
"$PROBE" --role pub --topic supervisor_telemetry --count 400 --rate 100 --tag 5 --linger 0 \
  --domain "$DOMAIN" --interface lo --multicast off --peer 127.0.0.1 --shm off --dds "$VENDOR" > "$WORK_DIR/pub.out" 2>&1 &
PUB=$!
wait $SUB; rc=$?
cat "$WORK_DIR/sub.out" "$WORK_DIR/pub.out"
[ $rc -eq 0 ] && grep -Eq "samples=$N " "$WORK_DIR/sub.out" || { echo FAIL; exit 1; }
echo PASS
