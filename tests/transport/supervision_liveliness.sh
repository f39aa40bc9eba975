#!/bin/bash
# A supervision-profile reader is told when its writer process is killed (liveliness lost,
# no alive writer left), with SHM on in the domain.
source "$(dirname "$0")/lib.sh"
F=$(tflags 64 on)
start sub --role sub --topic status --wait-event liveliness --timeout 30 $F
wait_line sub "ready=1" 20
start pub --role pub --topic status --count 0 --rate 20 $F
wait_line sub "first_sample=1" 20
kill -9 "$PID_pub"
finish sub
expect sub "event=liveliness_lost .* alive=0 not_alive=1 peer_lost=1"
echo PASS
