# hdrive-bridge on the rig: a comedi DAQ card (counters, analogue outputs, digital I/O).
# Subdevice and channel numbers are examples: take them from `comedi_board_info /dev/comedi0`.
# Units SI; every key is described in docs/bridge.md.
bridge:
  device: comedi
  period: 0.0005
  velocity_cutoff: 200.0
  encoders:
    x:    {counts_per_unit: 1.0e6, sign: 1, home: 0.3}
    y1:   {counts_per_unit: 1.0e6, sign: 1, home: 0.5}
    y2:   {counts_per_unit: 1.0e6, sign: -1, home: 0.5}
    link: {counts_per_unit: 1273.2395447351628, sign: 1, home: 0.0}
  amplifiers:
    x:  {gain: 1.0, sign: 1}
    y1: {gain: 1.0, sign: 1}
    y2: {gain: 1.0, sign: -1}
  dac: {bits: 16, v_min: -10.0, v_max: 10.0}
  safety:
    current_limit: 5.0
    trip_current: 7.5
    command_timeout_periods: 10
    max_command_age_periods: 4
    position_min: {x: 0.02, y1: 0.05, y2: 0.05}
    position_max: {x: 0.58, y1: 0.95, y2: 0.95}
    max_skew: 0.005
  comedi:
    file: /dev/comedi0
    encoder_subdevice: 4
    encoder_channels: [0, 1, 2, 3]   # X, Y1, Y2, link
    counter_bits: 24
    dac_subdevice: 1
    dac_channels: [0, 1, 2]          # X, Y1, Y2
    dac_range: 0                     # comedi range index of -10..10 V
    input_subdevice: 2
    limit_channels: [0, 1, 2, 3, 4, 5]   # X-, X+, Y1-, Y1+, Y2-, Y2+
    fault_channels: [6, 7, 8]            # X, Y1, Y2 amplifier fault
    inputs_active_low: true              # normally-closed switches: 0 = tripped
    enable_subdevice: 3
    enable_channel: 0
    enable_active_low: false
