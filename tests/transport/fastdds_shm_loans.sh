#!/bin/bash
# Fast DDS <-> Fast DDS on one host with SHM on: data-sharing delivery with zero-copy loans.
# Proof, per fast-path type (CurrentCommand: plain per fastddsgen; MeasuredState: plain by the
# layout check of fast_types.cpp): the writer's DataWriter::loan_sample succeeds and the loaned
# buffer lies in a /dev/shm mapping (shm=1 loans=1); the reader's loaned take returns samples
# that lie in a /dev/shm mapping, i.e. read in place from the writer's segment (zero_copy_takes).
source "$(dirname "$0")/lib.sh"
F=$(vflags 212 on fastdds); N=200
for topic in current_command measured_state; do
  start sub --role sub --topic $topic --count $N --tag 21 --timeout 40 --require-shm --require-zero-copy $F
  wait_line sub "ready=1" 20
  start pub --role pub --topic $topic --count $N --rate 100 --tag 21 --require-shm --require-loans $F
  finish pub; finish sub
  expect pub "shm=1 loans=1"; expect pub "published=$N failed=0"
  expect sub "shm=1"; expect sub "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0 in_order=1 matched=1 zero_copy_takes=[1-9]"
  echo "$topic: $(grep received= "$WORK_DIR/sub.out")"
done
echo PASS
