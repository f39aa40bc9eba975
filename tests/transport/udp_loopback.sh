#!/bin/bash
# The same exchange over UDP loopback with SHM off: neither side uses SHM or loans (the writer
# falls back to its own loan pool) and all samples arrive in order. A user's CYCLONEDDS_URI naming
# a non-existent interface is ignored: the configuration comes from hdrive's own settings only.
source "$(dirname "$0")/lib.sh"
export CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name="hdrive-no-such-if0"/></Interfaces></General>'
F=$(tflags 63 off); N=1200
start sub --role sub --topic measured_state --count $N --tag 12 --timeout 60 $F
wait_line sub "ready=1" 20
start pub --role pub --topic measured_state --count $N --rate 250 --tag 12 $F
finish pub; finish sub
expect pub "shm=0 loans=0"; expect pub "published=$N failed=0"
expect sub "shm=0"; expect sub "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0 in_order=1"
echo PASS
