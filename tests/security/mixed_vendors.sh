#!/bin/bash
# A secured deployment is single-vendor: a deployment file mixing Cyclone DDS and Fast DDS with
# transport.security is refused with the documented reason (exit 2), and so is a service moved
# to the other vendor by HDRIVE_DDS; shm: on with security is refused too. Nothing starts.
source "$(dirname "$0")/lib.sh"
set -e
init_dir
REASON="DDS Security between Cyclone DDS and Fast DDS does not interoperate (authentication fails both ways: cyclonedds#1547, Fast-DDS#3802)"
deployment() {  # deployment FILE SHM SERVO_DDS
  sed -e "s|^  shm: auto.*|  shm: $2\n  security: {dir: $SEC}|" -e "s|^  servo:$|  servo:\n    dds: $3|" "$SRC/deploy/sim-graph.yaml" \
    | sed "s|params: ../sim/params|params: $SRC/sim/params|" > "$1"
}
# refused NAME FILE PATTERN [ENV...]: hdrive-servo exits 2 and prints PATTERN.
refused() {
  local name=$1 file=$2 pattern=$3; shift 3
  set +e; env "$@" timeout 20 "$SERVO" --config "$file" > "$WORK_DIR/$name.out" 2>&1; local rc=$?; set -e
  [ $rc -eq 2 ] || fail "$name: exit code $rc, expected 2"
  grep -Fq -- "$pattern" "$WORK_DIR/$name.out" || fail "$name: expected '$pattern'"
}
deployment "$WORK_DIR/mixed.yaml" auto fastdds
refused mixed "$WORK_DIR/mixed.yaml" "transport.security: mixed vendors (cyclonedds: logger, sim, supervisor; fastdds: servo): $REASON"
deployment "$WORK_DIR/single.yaml" auto cyclonedds
refused env_override "$WORK_DIR/single.yaml" "transport.dds: fastdds in a secured deployment of cyclonedds: $REASON" HDRIVE_DDS=fastdds
deployment "$WORK_DIR/shm_on.yaml" on cyclonedds
refused shm_on "$WORK_DIR/shm_on.yaml" "transport.shm: is on but transport.security is set"
echo PASS
