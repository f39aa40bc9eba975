#!/bin/bash
# The iceoryx fast path between two local processes, on both vendors and across them: each pair
# exchanges 1500 fast-path samples (past iceoryx's 256 held-chunk limit, so a leaked chunk would
# stall it) with zero-copy loans on the writer, all of them over iceoryx and none over DDS (no
# reader off this host's iceoryx exists, so nothing is written to the network), in order.
source "$(dirname "$0")/lib.sh"
N=1500
# The reader's queue holds half a second at the writer's 500 Hz: on a loaded 2-core VM a reader
# descheduled for more than the default 8 samples (16 ms) lost its oldest one (seen in CI).
# This test is about chunks and loans, not about keeping up through a stall.
printf 'transport:\n  qos: {fast_path_depth: 256}\n' > "$WORK_DIR/deep-reader.yaml"
for pair in "cyclonedds cyclonedds" "fastdds fastdds" "cyclonedds fastdds" "fastdds cyclonedds"; do
  set -- $pair
  start sub --role sub --topic measured_state --count $N --tag 11 --timeout 60 --require-shm --require-iox \
    --transport-config "$WORK_DIR/deep-reader.yaml" $(vflags 62 on "$2")
  wait_line sub "ready=1" 20
  start pub --role pub --topic measured_state --count $N --rate 500 --tag 11 --require-shm --require-loans --require-iox $(vflags 62 on "$1")
  finish pub; finish sub
  expect pub "shm=1 loans=1"; expect pub "published=$N failed=0"
  expect pub "iox_samples=$N dds_samples=0 network_readers=0"
  expect sub "shm=1"; expect sub "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0 in_order=1"
  expect sub "iox_samples=$N dds_samples=0"
  echo "$1 -> $2: $(grep iox_samples "$WORK_DIR/sub.out")"
done
echo PASS
