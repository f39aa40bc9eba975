#!/bin/bash
# CTest fixture: "start" runs iox-roudi -c deploy/roudi.toml in the background unless a RouDi
# already answers; "stop" stops it only if "start" started it (pid file in $WORK).
set -u
PIDFILE="$WORK/roudi-fixture.pid"
mkdir -p "$WORK"
case "$1" in
  start)
    "$PROBE" --role check-roudi; rc=$?
    if [ $rc = 0 ]; then echo "RouDi already running; using it"; exit 0; fi
    if [ $rc = 3 ]; then echo "a RouDi runs but is stuck (not reading its socket): restart it (docs/transport.md)"; exit 1; fi
    # As hdrive launch starts it: FIFO 85 on CPU 0 where permitted, else SCHED_OTHER whatever
    # ctest runs with (docs/deployment.md "Real-time settings").
    policy=(chrt --other 0); chrt -f 85 true 2> /dev/null && policy=(chrt -f 85 taskset -c 0)
    setsid "${policy[@]}" iox-roudi -c "$SRC/deploy/roudi.toml" > "$WORK/roudi.log" 2>&1 < /dev/null &
    echo $! > "$PIDFILE"
    for i in $(seq 50); do "$PROBE" --role check-roudi && { echo "started RouDi pid $(cat "$PIDFILE")"; exit 0; }; sleep 0.1; done
    echo "RouDi did not come up:"; cat "$WORK/roudi.log"; exit 1 ;;
  stop)
    [ -f "$PIDFILE" ] || { echo "RouDi not started by the fixture; leaving it"; exit 0; }
    pid=$(cat "$PIDFILE"); rm -f "$PIDFILE"
    kill -TERM "$pid" 2>/dev/null
    for i in $(seq 50); do kill -0 "$pid" 2>/dev/null || { echo "stopped RouDi pid $pid"; exit 0; }; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null; echo "RouDi pid $pid killed"; exit 0 ;;
esac
echo "usage: roudi_fixture.sh start|stop"; exit 2
