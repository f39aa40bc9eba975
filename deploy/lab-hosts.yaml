# The lab: rig (real-time PC wired to the rig), control (supervisor), desk (logger and operator
# tools). docs/deployment.md describes every key.
#   rig:     hdrive launch deploy/lab-hosts.yaml --host rig
#   control: hdrive launch deploy/lab-hosts.yaml --host control
#   desk:    hdrive launch deploy/lab-hosts.yaml --host desk
#            hdrive status --multicast off --peer 10.80.0.1 --peer 10.80.0.2 --peer 10.80.0.3
# On one machine `hdrive launch deploy/lab-hosts.yaml` starts everything.
# realtime: loop thread only, when permitted (docs/deployment.md "Real-time settings"); the rig's
# loop services share CPU 1 (2-core PCs), the logger and tools stay SCHED_OTHER.
transport:
  domain: 0
  multicast: false       # lab networks: unicast discovery through the hosts' addresses
  shm: auto
hosts:
  rig:
    address: 10.80.0.1
    interface: lab0
    roudi: launch        # or system: deploy/systemd/iox-roudi.service
  control:
    address: 10.80.0.2
    interface: lab0
    roudi: none          # one process: UDP only
  desk:
    address: 10.80.0.3
    interface: lab0
    roudi: none
graph:
  rate: 2000
  timing: realtime
  experiment: periodic
  duration: 20
services:
  logger:
    host: desk
    out: run.db
    overwrite: true
  sim:
    host: rig
    plant: rigid3
    params: ../sim/params/rigid3-table-4-1.yaml
    realtime: {policy: fifo, priority: 81, cpus: [1], lock_memory: true}   # the loop's pace: above everything else on the rig
  servo:
    host: rig            # with its plant source: the fast path stays on shared memory
    controller: vimfc
    current_limit: 5
    realtime: {policy: fifo, priority: 80, cpus: [1], lock_memory: true}
  supervisor:
    host: control
    realtime: {policy: fifo, priority: 70, cpus: [1], lock_memory: true}   # a 10 ms stall of its set-points makes the servo hold
    # [periods] 100 ms at 2 kHz without a sample before it latches "plant source dead": it sits
    # across the network; the servo beside the plant holds after its own 10 ms (setpoint_timeout).
    sample_timeout: 200
