# The service graph on the simulator, all on one host (docs/deployment.md).
# hdrive launch deploy/sim-graph.yaml    starts RouDi if needed and the four services.
transport:
  domain: 0
  shm: auto              # shared memory when RouDi runs, else UDP (said on stderr)
graph:
  rate: 2000             # [Hz] control rate, 1..10000
  timing: realtime       # realtime: paced by the wall clock; lockstep: deterministic, as fast as possible
  experiment: periodic   # periodic (4.1) or constant (third-order profile); also the initial state
  duration: 20           # [s] experiment length (0: the experiment's own)
services:
  logger:
    out: run.db
    overwrite: true
  sim:
    plant: rigid3        # rigid3 (3.2) or tilt4 (Appendix B)
    params: ../sim/params/rigid3-table-4-1.yaml
  supervisor: {}
  servo:
    controller: vimfc    # vimfc: servo loops with IO-law feed-forward; ideal: IO-law currents only
    current_limit: 5     # [A] per amplifier
