#!/bin/bash
# Two concurrent graphs, same topic, SHM on, one RouDi, domains 66 and 67: each subscriber gets
# exactly its own publisher's samples (tagged) and none of the other's.
source "$(dirname "$0")/lib.sh"
A=$(tflags 66 on); B=$(tflags 67 on); N=200
start sub_a --role sub --topic measured_state --count $N --tag 21 --timeout 40 --require-shm --require-iox $A
start sub_b --role sub --topic measured_state --count $N --tag 22 --timeout 40 --require-shm --require-iox $B
wait_line sub_a "ready=1" 20; wait_line sub_b "ready=1" 20
start pub_a --role pub --topic measured_state --count $N --rate 100 --tag 21 --require-loans $A
start pub_b --role pub --topic measured_state --count $N --rate 100 --tag 22 --require-loans $B
finish pub_a; finish pub_b; finish sub_a; finish sub_b
expect sub_a "received=$N .* gaps=0 foreign=0 .* matched=1"
expect sub_b "received=$N .* gaps=0 foreign=0 .* matched=1"
echo PASS
