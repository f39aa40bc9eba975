#!/bin/bash
# Cyclone DDS writer -> Fast DDS reader and Fast DDS writer -> Cyclone DDS reader on loopback
# (unicast peers, no multicast; cross-vendor traffic is UDP: the two SHM mechanisms never talk),
# for a fast-path type (MeasuredState, all samples in order) and a supervision type with string
# fields (ServiceStatus, name == "probe-<tag>" on every sample).
source "$(dirname "$0")/lib.sh"
N=200
pair() {  # pair DOMAIN WRITER_VENDOR READER_VENDOR TAG
  local W; W=$(vflags "$1" off "$2"); local R; R=$(vflags "$1" off "$3")
  start sub --role sub --topic measured_state --count $N --tag "$4" --timeout 40 $R
  wait_line sub "ready=1" 20
  start pub --role pub --topic measured_state --count $N --rate 100 --tag "$4" $W
  finish pub; finish sub
  expect pub "published=$N failed=0"
  expect sub "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0 in_order=1 matched=1"
  start ssub --role sub --topic status --count 10 --tag "$4" --timeout 30 $R
  wait_line ssub "ready=1" 20
  start spub --role pub --topic status --count 40 --rate 20 --tag "$4" $W
  finish ssub; finish spub
  expect ssub "name=probe-$4"; expect ssub "event=none received=[0-9]+ bad_name=0"
  echo "$2 -> $3: $(grep received= "$WORK_DIR/sub.out") / $(grep event= "$WORK_DIR/ssub.out")"
}
pair 71 cyclonedds fastdds 24
pair 72 fastdds cyclonedds 25
echo PASS
