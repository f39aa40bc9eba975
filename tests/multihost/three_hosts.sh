#!/bin/bash
# Three "hosts" on one machine (network namespaces joined by veth pairs to a bridge in a fourth
# namespace): rig (RouDi, sim, servo), control (supervisor), desk (logger, hdrive status/echo/cmd).
# Multicast off. MODE peers (default): Cyclone DDS, peer-list discovery from the deployment
# file's hosts: addresses (deploy/lab-hosts.yaml). MODE ds: Fast DDS everywhere, discovery through
# a Fast DDS Discovery Server (fast-discovery-server, fastdds-tools) on the control host
# (deploy/lab-hosts-ds.yaml); no peer lists.
#  1. the periodic experiment runs across them; tracking error small after the transient (log);
#  2. the control link is cut mid-motion: the servo holds (servo_telemetry status bit 3) and the
#     logger records the outage; the link comes back and the operator re-enables, nothing restarted.
# `ip netns exec` gives each command its own mount namespace (it unshares CLONE_NEWNS to remount
# /sys), with / made a slave of the host's: mounts made inside stay inside. So each host mounts
# private tmpfs on /tmp and /dev/shm there (RouDi's lock, socket and segments) instead of
# `unshare -m`, and never sees the machine's RouDi. Each host also gets its own UTS namespace
# with the host's name, so `hdrive status` shows where every service runs. Needs root.
# Usage: three_hosts.sh BIN_DIR WORK_DIR DOMAIN [peers|ds]
set -u
BIN=$1 WORK=$2 DOMAIN=$3 MODE=${4:-peers}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
# Inside each host /tmp and /dev/shm are private tmpfs: whatever the hosts run or read must live
# elsewhere. A checkout or build under /tmp (a CI clone, say) is staged to /var/tmp first.
STAGE=/var/tmp/hdrive-mh-$$
PARAMS_DIR=$SRC/sim/params
case "$BIN$SRC$WORK" in *"/tmp/"*|/tmp*)
  mkdir -p "$STAGE" && cp -a "$BIN" "$STAGE/bin" && cp -a "$SRC/sim/params" "$STAGE/params" || { echo "FAIL: cannot stage to $STAGE"; exit 1; }
  BIN=$STAGE/bin PARAMS_DIR=$STAGE/params
  case "$WORK" in /tmp/*|/dev/shm/*) WORK=$STAGE/work ;; esac ;;
esac
TAG=hm$$
SW=$TAG-sw
declare -A ADDR=([rig]=10.80.0.1 [control]=10.80.0.2 [desk]=10.80.0.3)
PIDS=() DS_PID= DS=
fail() { echo "FAIL: $*"; exit 1; }
cleanup() {
  for p in "${PIDS[@]}" $DS_PID; do kill -INT "$p" 2>/dev/null; done
  sleep 3
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
  [ -n "$DS_PID" ] && kill -KILL "$DS_PID" 2>/dev/null
  for h in rig control desk; do ip netns del $TAG-$h 2>/dev/null; done
  ip netns del $SW 2>/dev/null
  [ -d "$STAGE/bin" ] && rm -rf "$STAGE/bin" "$STAGE/params"
}
trap cleanup EXIT
rm -rf "$WORK" && mkdir -p "$WORK" || fail "cannot create $WORK"
case "$WORK" in /tmp/*|/dev/shm/*) fail "WORK_DIR must not be under /tmp or /dev/shm (private tmpfs there)";; esac

ip netns add $SW 2>"$WORK/netns.err" || fail "ip netns add refused: $(cat "$WORK/netns.err") (needs root and iproute2)"
ip -n $SW link add br0 type bridge && ip -n $SW link set br0 up || fail "bridge in $SW"
for h in rig control desk; do
  ip netns add $TAG-$h || fail "ip netns add $TAG-$h"
  ip link add $TAG-${h:0:1}a type veth peer name $TAG-${h:0:1}b || fail "veth for $h"
  ip link set $TAG-${h:0:1}a netns $TAG-$h && ip -n $TAG-$h link set $TAG-${h:0:1}a name lab0 || fail "move veth $h"
  ip link set $TAG-${h:0:1}b netns $SW && ip -n $SW link set $TAG-${h:0:1}b master br0 up || fail "attach veth $h"
  ip -n $TAG-$h addr add ${ADDR[$h]}/24 dev lab0 && ip -n $TAG-$h link set lab0 up && ip -n $TAG-$h link set lo up \
    || fail "address $h"
done
ip netns exec $TAG-desk ping -c1 -W5 10.80.0.1 >/dev/null || fail "desk cannot reach rig over the veth bridge"

# The deployment file under test, with absolute paths and this run's log.
case "$MODE" in
  peers) FILE=lab-hosts.yaml
         PEERS="--multicast off --peer 10.80.0.1 --peer 10.80.0.2 --peer 10.80.0.3 --domain $DOMAIN" ;;
  ds)    FILE=lab-hosts-ds.yaml DS=10.80.0.2:11811
         [ -x /usr/bin/fast-discovery-server ] || fail "no /usr/bin/fast-discovery-server (Debian package fastdds-tools)"
         PEERS="--multicast off --dds fastdds --discovery-server $DS --domain $DOMAIN" ;;
  *)     fail "MODE must be peers or ds, got '$MODE'" ;;
esac
sed -e "s|out: run.db|out: $WORK/run.db|" -e "s|params: ../sim/params|params: $PARAMS_DIR|" \
    -e "s|duration: 20|duration: ${HDRIVE_MH_DURATION:-16}|" "$SRC/deploy/$FILE" > "$WORK/lab.yaml"
grep -q "^  discovery_server: $DS" "$WORK/lab.yaml" 2>/dev/null || [ "$MODE" = peers ] || fail "$FILE names another server"

# Runs a command on a host with private /tmp and /dev/shm and the host's name.
HOST_SH='hostname "$0" && mount -t tmpfs tmpfs /tmp && mount -t tmpfs tmpfs /dev/shm && exec "$@"'
on_host() {
  local h=$1; shift
  ip netns exec $TAG-$h unshare -u sh -c "$HOST_SH" $h "$@"
}
probe=$(ip netns exec $TAG-rig sh -c 'mount -t tmpfs tmpfs /tmp && touch /tmp/'$TAG'-private && echo ok')
[ "$probe" = ok ] || fail "cannot mount a private /tmp inside ip netns exec"
[ -e /tmp/$TAG-private ] && fail "a mount inside ip netns exec leaked to the host's /tmp"

start_on_host() {  # background form: exec (ip netns exec, unshare and sh exec too) keeps pid = $!
  local h=$1; shift
  exec ip netns exec $TAG-$h unshare -u sh -c "$HOST_SH" $h "$@"
}
if [ "$MODE" = ds ]; then
  start_on_host control /usr/bin/fast-discovery-server -i 0 -l ${DS%:*} -p ${DS#*:} > "$WORK/server.out" 2>&1 &
  DS_PID=$!
  sleep 1
  kill -0 $DS_PID 2>/dev/null || { cat "$WORK/server.out"; fail "fast-discovery-server did not start"; }
fi
for h in rig control desk; do
  start_on_host $h "$BIN/hdrive" launch "$WORK/lab.yaml" --host $h --domain $DOMAIN > "$WORK/$h.out" 2>&1 &
  PIDS+=($!)
done
desk() { on_host desk "$BIN/hdrive" "$@" $PEERS; }
sleep 3
desk cmd enable --timeout 30 || { tail -n 20 "$WORK"/*.out; fail "enable from desk"; }
desk cmd start periodic || fail "start periodic from desk"
desk status --listen 3 | tee "$WORK/status.txt"
declare -A PLACED=([sim]=rig [servo]=rig [supervisor]=control [logger]=desk)
for s in sim servo supervisor logger; do
  grep -Eq "^$s +${PLACED[$s]} " "$WORK/status.txt" || fail "hdrive status on desk misses $s on ${PLACED[$s]}"
done
desk echo hdrive/supervisor_telemetry --count 1 --timeout 10 || fail "echo from desk"

# Mid-motion: cut the control host's link.
sleep 4
ip -n $SW link set $TAG-cb down || fail "link down"
echo "control link down"
sleep 3
ip -n $SW link set $TAG-cb up || fail "link up"
echo "control link up"
sleep 4
# The supervisor was enabled (running, or in hold if the experiment had ended) when its samples
# stopped for 3 s, so it must have latched "measured state missing": the reset has to be
# accepted. No refusal is tolerated: "no fault to reset" would mean the outage went unnoticed.
desk cmd reset --timeout 20 || { tail -n 20 "$WORK"/control.out; fail "reset after the outage refused or unanswered (see its answer above): the supervisor should have latched a fault while cut off"; }
desk cmd enable --timeout 20 || fail "re-enable after the outage"
desk cmd start periodic --timeout 20 || fail "restart the experiment after the outage"
sleep "${HDRIVE_MH_DURATION:-16}"
for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null || fail "a launcher ended during the run (see $WORK/*.out)"; done
for p in "${PIDS[@]}"; do kill -INT "$p"; done
for p in "${PIDS[@]}"; do wait "$p" || fail "a launcher reported an unclean stop (exit $?, see $WORK/*.out)"; done
PIDS=()
if [ -n "$DS_PID" ]; then kill -0 $DS_PID 2>/dev/null || fail "the discovery server ended during the run"; kill -INT $DS_PID; wait $DS_PID; DS_PID=; fi
/usr/bin/python3 "$SRC/tests/multihost/check_run.py" "$WORK/run.db" || { tail -n 30 "$WORK"/*.out; fail "log checks"; }
echo "PASS"
