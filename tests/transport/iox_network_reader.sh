#!/bin/bash
# Per endpoint, not per deployment: a writer on the iceoryx fast path writes to DDS only for a
# reader that is not on its iceoryx (here a reader with shm off, as a remote host or a third-party
# tool would be), and the local iceoryx reader beside it still gets every sample exactly once
# (the DDS copies reach it too and are dropped by their writer's token: a duplicate would show
# up as a gap). Then the other direction: a writer off our iceoryx (shm off) reaches an iceoryx
# reader through DDS, which wakes the reader's iceoryx WaitSet.
source "$(dirname "$0")/lib.sh"
N=600
for vendor in cyclonedds fastdds; do
  start local --role sub --topic measured_state --count $N --tag 12 --timeout 60 --require-shm $(vflags 69 on $vendor)
  start net --role sub --topic measured_state --count $N --tag 12 --timeout 60 $(vflags 69 off $vendor)
  wait_line local "ready=1" 20; wait_line net "ready=1" 20
  start pub --role pub --topic measured_state --count $N --rate 300 --tag 12 --require-loans $(vflags 69 on $vendor)
  finish pub; finish local; finish net
  expect pub "published=$N failed=0"; expect pub "iox_samples=$N dds_samples=$N network_readers=1"
  expect local "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0"; expect local "iox_samples=$N dds_samples=0 dds_local_dropped=[1-9]"
  expect net "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0"
  echo "$vendor: pub $(grep iox_samples "$WORK_DIR/pub.out"); local reader $(grep iox_samples "$WORK_DIR/local.out")"

  start local --role sub --topic measured_state --count $N --tag 13 --timeout 60 --require-shm $(vflags 69 on $vendor)
  wait_line local "ready=1" 20
  start pub --role pub --topic measured_state --count $N --rate 300 --tag 13 $(vflags 69 off $vendor)
  finish pub; finish local
  expect local "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0"; expect local "iox_samples=0 dds_samples=$N"
  echo "$vendor: UDP writer -> iceoryx reader $(grep iox_samples "$WORK_DIR/local.out")"
done
echo PASS
