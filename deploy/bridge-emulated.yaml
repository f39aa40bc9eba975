# hdrive-bridge on the emulated rig: the same bridge path as on the real card (calibration, unit
# conversion, homing, limits, enable, watchdog), with a plant model behind the electrical level.
# Units SI; every key is described in docs/bridge.md.
bridge:
  device: emulated
  period: 0.0005              # [s] sample period (2 kHz)
  velocity_cutoff: 200.0      # [Hz] velocity filter corner
  encoders:                   # counts per metre (X, Y1, Y2) or per radian (link); home [m, rad]
    x:    {counts_per_unit: 1.0e6, sign: 1, home: 0.3}
    y1:   {counts_per_unit: 1.0e6, sign: 1, home: 0.5}
    y2:   {counts_per_unit: 1.0e6, sign: -1, home: 0.5}   # mounted mirrored
    link: {counts_per_unit: 1273.2395447351628, sign: 1, home: 0.0}   # 8000 counts/rev
  amplifiers:                 # current-mode amplifiers [A/V]
    x:  {gain: 1.0, sign: 1}
    y1: {gain: 1.0, sign: 1}
    y2: {gain: 1.0, sign: -1}   # wired reversed
  dac: {bits: 16, v_min: -10.0, v_max: 10.0}
  safety:
    current_limit: 5.0            # [A] commands clamped to this
    trip_current: 7.5             # [A] a command beyond this trips
    command_timeout_periods: 10   # no command for more samples than this trips
    max_command_age_periods: 4    # a command answering an older sample trips
    position_min: {x: 0.02, y1: 0.05, y2: 0.05}   # [m] soft limits
    position_max: {x: 0.58, y1: 0.95, y2: 0.95}
    max_skew: 0.005               # [m] |Y1 - Y2|
  emulated:
    plant: rigid3                 # rigid3 | tilt4
    params: sim/params/rigid3-table-4-1.yaml
    counts_at_zero: {x: 123456, y1: -98765, y2: 4242, link: 17}   # arbitrary: homing removes them
    amplifier_current_limit: 10.0 # [A] the amplifiers' own saturation
    substeps: 1
