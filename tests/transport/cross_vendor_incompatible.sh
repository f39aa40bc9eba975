#!/bin/bash
# A QoS mismatch across vendors is reported, not silently ignored: a supervision writer offering
# a 2 s deadline and a reader requesting 0.5 s (transport.qos.supervision_deadline differs between
# the two processes' files) never match; the writer's and the reader's incompatible_qos counters
# count it, on Cyclone and on Fast DDS, in both directions. The writer is created first: a
# Cyclone 0.10.2 writer created after an incompatible remote reader is already known did not
# always count offered_incompatible_qos (about 1 run in 3; the reader side always counted).
source "$(dirname "$0")/lib.sh"
printf 'transport:\n  qos:\n    supervision_deadline: 2.0\n' > "$WORK_DIR/slow.yaml"
pair() {  # pair DOMAIN WRITER_VENDOR READER_VENDOR
  start pub --role pub --topic status --count 0 --rate 20 --expect-incompatible --match-timeout 20 --linger 1 \
    --transport-config "$WORK_DIR/slow.yaml" $(vflags "$1" off "$2")
  wait_line pub "role=pub" 20
  start sub --role sub --topic status --wait-event incompatible --timeout 30 $(vflags "$1" off "$3")
  finish sub; finish pub
  expect sub "event=incompatible_qos incompatible_qos=[1-9][0-9]* matched=0 received=0"
  expect pub "incompatible_qos=[1-9][0-9]* matched=0"
  echo "$2 writer (deadline 2 s) -> $3 reader (0.5 s): $(grep incompatible_qos= "$WORK_DIR/pub.out") / $(grep event= "$WORK_DIR/sub.out")"
}
pair 73 cyclonedds fastdds
pair 74 fastdds cyclonedds
echo PASS
