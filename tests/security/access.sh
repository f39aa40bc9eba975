#!/bin/bash
# access.sh CASE VENDOR DOMAIN: who gets a sample to a secured hdrive/current_command reader
# (identity logger). In every case the permitted writer (identity servo, tag 5) must deliver all
# 20 samples to it, so the reader demonstrably works; then
#   unauthenticated: a participant without security matches nothing: its writer finds no reader
#                    (error=no_match) and its reader receives nothing (matched=0) from servo;
#   no_permission:   identity sim (not a writer of current_command) is refused its writer;
#   permitted:       servo alone (the positive case).
# No sample from an intruder (tag 6) may arrive: the reader counts them as foreign (must be 0).
TEST_NAME="access-$1-$2"
source "$(dirname "$0")/lib.sh"
CASE=$1 VENDOR=$2 DOMAIN=$3
init_dir
LOGGER=$(secured "$VENDOR" "$DOMAIN" logger)
SERVO=$(secured "$VENDOR" "$DOMAIN" servo)
PLAIN="--domain $DOMAIN --dds $VENDOR --shm off --multicast off --peer 127.0.0.1 --interface lo"
# run_servo: the permitted writer; the reader must get all 20 of its samples and nothing else.
run_servo() {
  start servo --role pub --topic current_command --count 20 --rate 50 --tag 5 --match-timeout 15 --linger 1 --transport-config "$SERVO"
  finish servo
  finish reader
  expect reader "received=20 .* foreign=0 in_order=1 matched=1"
  expect reader "dds_samples=20"
}
start_reader() {
  start reader --role sub --topic current_command --count 20 --tag 5 --timeout 25 --transport-config "$LOGGER"
  wait_line reader "ready=1" 15
}
start_reader
case $CASE in
  unauthenticated)
    # Two phases: two unauthenticated probes at once would match each other.
    start intruder_sub --role sub --topic current_command --count 20 --tag 5 --timeout 8 $PLAIN
    wait_line intruder_sub "ready=1" 15
    run_servo
    set +e; wait "$PID_intruder_sub"; rc=$?; set -e
    [ $rc -eq 1 ] || fail "unauthenticated reader: exit $rc, expected 1 (nothing received)"
    expect intruder_sub "received=0 .* matched=0"
    expect intruder_sub "dds_samples=0"
    mv "$WORK_DIR/reader.out" "$WORK_DIR/reader_phase1.out"
    start_reader
    start intruder_pub --role pub --topic current_command --count 20 --rate 100 --tag 6 --match-timeout 8 $PLAIN
    run_servo
    set +e; wait "$PID_intruder_pub"; rc=$?; set -e
    [ $rc -eq 1 ] || fail "unauthenticated writer: exit $rc, expected 1 (no match)"
    expect intruder_pub "error=no_match"
    ;;
  no_permission)
    set +e; timeout 20 "$PROBE" --role pub --topic current_command --count 20 --tag 6 --match-timeout 8 \
      --transport-config "$(secured "$VENDOR" "$DOMAIN" sim)" > "$WORK_DIR/intruder_pub.out" 2>&1; rc=$?; set -e
    [ $rc -eq 2 ] || fail "identity sim publishing current_command: exit $rc, expected 2 (writer refused)"
    expect intruder_pub "creating writer for hdrive/current_command"
    if [ "$VENDOR" = cyclonedds ]; then expect intruder_pub "Not Allowed By Security"; else expect intruder_pub "not found in allow rule"; fi
    run_servo
    ;;
  permitted) run_servo ;;
  *) fail "unknown case $CASE" ;;
esac
echo "PASS: $CASE on $VENDOR (domain $DOMAIN)"
