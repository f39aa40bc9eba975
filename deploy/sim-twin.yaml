# The service graph on the digital twin (docs/twin.md): deploy/sim-graph.yaml with the simulator's
# plant the twin of sim/params/rig.yaml (friction, LuGre bearing, cogging, link gravity, flexible
# modes, encoders and noise, amplifiers and delay) on tilt4, "the rig" of issue 17.
# hdrive launch deploy/sim-twin.yaml    starts RouDi if needed and the four services.
# realtime: on the loop thread of sim, servo and supervisor when the process may (root or
# CAP_SYS_NICE), one warning line each when not (docs/deployment.md "Real-time settings"):
# FIFO priorities in the order the loop is paced (sample clock > servo > supervisor), all three
# on CPU 1 of a 2-core machine (one hand-off chain, CPU 0 left to middleware threads, logger,
# RouDi and tools), memory locked. The logger stays SCHED_OTHER.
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
    plant: tilt4         # rig.yaml is a tilt4 (Appendix B) parameter set
    params: ../sim/params/rig.yaml
    realtime: {policy: fifo, priority: 81, cpus: [1], lock_memory: true}   # the sample clock
  supervisor:
    # lockstep_cpus: in lockstep (hdrive demo --lockstep) the supervisor works a sample ahead on
    # CPU 0, overlapping with the sim and servo on CPU 1 (docs/deployment.md "Real-time settings").
    realtime: {policy: fifo, priority: 70, cpus: [1], lockstep_cpus: [0], lock_memory: true}
  servo:
    controller: vimfc    # vimfc: servo loops with IO-law feed-forward; ideal: IO-law currents only
    current_limit: 5     # [A] per amplifier
    realtime: {policy: fifo, priority: 80, cpus: [1], lock_memory: true}
