# The simulator graph with its dashboard, all on one host (docs/dashboard.md, docs/deployment.md).
#   hdrive launch deploy/sim-dashboard.yaml   then open http://127.0.0.1:8080/ (printed as
#   "[dashboard] hdrive dashboard: http://127.0.0.1:8080/ (domain 0)"); Foxglove: ws://127.0.0.1:8080/.
# The dashboard starts and stops with the graph on the graph's transport; if it dies, the launcher
# says so and the graph runs on (it is not in the control path). The loops as in sim-graph.yaml.
transport:
  domain: 0
  shm: auto              # the loops' fast path; the dashboard itself always uses UDP
graph:
  rate: 2000
  timing: realtime
  experiment: periodic
  duration: 0            # the experiment's own; start it from the page
services:
  logger:
    out: run.db
    overwrite: true
  sim:
    plant: rigid3
    params: ../sim/params/rigid3-table-4-1.yaml
    realtime: {policy: fifo, priority: 81, cpus: [1], lock_memory: true}
  supervisor:
    realtime: {policy: fifo, priority: 70, cpus: [1], lockstep_cpus: [0], lock_memory: true}
  servo:
    controller: vimfc
    current_limit: 5
    realtime: {policy: fifo, priority: 80, cpus: [1], lock_memory: true}
  telemetry:
    rate: 100            # [Hz] the plots' stream (the dashboard's Foxglove channels go out at 60 Hz at most)
  dashboard:
    bind: 127.0.0.1      # off this host (0.0.0.0, a lab address) it needs token or token_file
    port: 8080
    # token_file: dashboard.token   # a file beside this one holding the secret (one line)
    read_only: false     # true: no operator commands and no parameter sets from the page or Foxglove
