#!/bin/bash
# Fast DDS <-> Fast DDS with SHM off: UDP loopback only, no data-sharing (the writer's loans, if
# any, are not in shared memory and no take reads in place), all samples in order; then a
# supervision type with string fields.
source "$(dirname "$0")/lib.sh"
F=$(vflags 70 off fastdds); N=1200
start sub --role sub --topic measured_state --count $N --tag 22 --timeout 40 $F
wait_line sub "ready=1" 20
start pub --role pub --topic measured_state --count $N --rate 250 --tag 22 $F
finish pub; finish sub
expect pub "participant_shm=0"; expect pub "shm=0"; expect pub "published=$N failed=0"
expect sub "shm=0"; expect sub "received=$N first=0 last=$((N - 1)) gaps=0 foreign=0 in_order=1 matched=1 zero_copy_takes=0"
start ssub --role sub --topic status --count 10 --tag 23 --timeout 30 $F
wait_line ssub "ready=1" 20
start spub --role pub --topic status --count 40 --rate 20 --tag 23 $F
finish ssub; finish spub
expect ssub "name=probe-23"; expect ssub "event=none received=[0-9]+ bad_name=0"
echo PASS
