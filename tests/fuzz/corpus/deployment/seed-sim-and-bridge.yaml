# The simulator and the hardware bridge in one graph (docs/bridge.md "Runtime swap"): develop on
# the simulator, then `hdrive cmd select-plant hardware` (idle, amplifiers off) moves the running
# servo, supervisor and logger to the rig, `select-plant sim` back. The sim starts selected.
# hdrive launch deploy/sim-and-bridge.yaml
# realtime: as deploy/sim-graph.yaml; sim and bridge (one of them paces the loop at a time) share
# the top priority.
transport:
  domain: 0
  shm: auto
graph:
  rate: 2000             # [Hz] = 1 / bridge.period of the bridge file
  timing: realtime       # the bridge runs in real time only
  experiment: periodic
  duration: 20
services:
  logger:
    out: run.db
    overwrite: true
  sim:
    plant: rigid3
    params: ../sim/params/rigid3-table-4-1.yaml
    realtime: {policy: fifo, priority: 81, cpus: [1], lock_memory: true}
  supervisor:
    realtime: {policy: fifo, priority: 70, cpus: [1], lock_memory: true}
  servo:
    controller: vimfc
    current_limit: 5
    realtime: {policy: fifo, priority: 80, cpus: [1], lock_memory: true}
  bridge:
    config: bridge-emulated.yaml   # the emulated rig; bridge-comedi.yaml for the card
    realtime: {policy: fifo, priority: 81, cpus: [1], lock_memory: true}
