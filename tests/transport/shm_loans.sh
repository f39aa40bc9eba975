#!/bin/bash
# Two processes exchange fast-path samples over iceoryx SHM with zero-copy loans: both sides
# report SHM in use, the writer reports loans, and all samples arrive in order (seq 0..N-1).
source "$(dirname "$0")/lib.sh"
F=$(tflags 201 on); N=300
start sub --role sub --topic measured_state --count $N --tag 11 --timeout 40 --require-shm $F
wait_line sub "ready=1" 20
start pub --role pub --topic measured_state --count $N --rate 100 --tag 11 --require-shm --require-loans $F
finish pub; finish sub
expect pub "shm=1 loans=1"; expect pub "published=$N failed=0"
expect sub "shm=1"; expect sub "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0 in_order=1"
echo PASS
