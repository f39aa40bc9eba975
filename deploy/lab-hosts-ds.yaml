# The lab of deploy/lab-hosts.yaml with Fast DDS Discovery Server discovery instead of peer
# lists: every process is a Fast DDS client of one server on the control host, started there first:
#   control: fast-discovery-server -i 0 -l 10.80.0.2 -p 11811   (Debian package fastdds-tools)
#            hdrive launch deploy/lab-hosts-ds.yaml --host control
#   rig:     hdrive launch deploy/lab-hosts-ds.yaml --host rig
#   desk:    hdrive launch deploy/lab-hosts-ds.yaml --host desk
#            hdrive status --dds fastdds --discovery-server 10.80.0.2:11811 --multicast off
# Server id 0 is the one the clients expect (its default GUID prefix). docs/deployment.md.
# Differences from lab-hosts.yaml (docs/deployment.md "Fast DDS Discovery Server"):
# - control has no `interface:`: with an interface whitelist (lab0 only) a client on the server's
#   own host never reaches the server (Fast DDS sends to a local address through loopback, which
#   the whitelist excludes): the supervisor stayed unmatched.
# - realtime as in lab-hosts.yaml, on the loop threads only (after the participant and the
#   endpoints, so every Fast DDS thread keeps SCHED_OTHER: under SCHED_FIFO they stalled the sim on
#   a loaded machine, 2 s of plant time in 15 s of wall time). docs/deployment.md "Real-time settings".
transport:
  domain: 0
  multicast: false
  dds: fastdds
  discovery_server: 10.80.0.2:11811   # no peer list: the server tells each client the others
  shm: auto
hosts:
  rig:
    address: 10.80.0.1
    interface: lab0
    roudi: launch        # or system: deploy/systemd/iox-roudi.service
  control:
    address: 10.80.0.2     # no interface: (see above); the server listens here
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
    realtime: {policy: fifo, priority: 81, cpus: [1], lock_memory: true}
  servo:
    host: rig            # with its plant source: the fast path stays on shared memory
    controller: vimfc
    current_limit: 5
    realtime: {policy: fifo, priority: 80, cpus: [1], lock_memory: true}
  supervisor:
    host: control
    realtime: {policy: fifo, priority: 70, cpus: [1], lock_memory: true}
    # [periods] 100 ms at 2 kHz without a sample before it latches "plant source dead": it sits
    # across the network; the servo beside the plant holds after its own 10 ms (setpoint_timeout).
    sample_timeout: 200
