#!/bin/bash
# A supervision-profile reader is told when its writer goes silent (deadline missed) while the
# writer process stays alive (liveliness not lost).
source "$(dirname "$0")/lib.sh"
F=$(tflags 65 on)
start sub --role sub --topic status --wait-event deadline --timeout 30 $F
wait_line sub "ready=1" 20
start pub --role pub --topic status --rate 20 --silent-after 20 --linger 15 $F
finish sub
expect sub "event=deadline_missed received=20 alive=1 .* liveliness_lost=0"
echo PASS
