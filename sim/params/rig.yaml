# The digital twin of the rig (issue 17, docs/twin.md): tilt4 (Appendix B, Table B.2 masses) with
# every effect the report blames for its sim-versus-rig differences switched on. SI units.
# Where a value comes from: [report] the internship report, [config] this repository's rig
# configuration, [lit] a cited source or the usual range for this hardware, [choice] a reasoned
# choice where nothing is measured (to be replaced by identification on the rig).
# Use: hdrive simulate --plant tilt4 --params sim/params/rig.yaml, or services.sim.params.
model: tilt4
D: 0.3            # [m] half the distance between the Y motors [report, Table B.2]
L: 0.15           # [m] pivot to link centre of mass [report, Table B.2]
m_Y1: 9.12        # [kg] Y1 motor [report, Table B.2]
m_Y2: 9.12        # [kg] Y2 motor
m_X: 9.12         # [kg] X motor
m_p: 0.04         # [kg] link
m_b: 32.08        # [kg] X beam
I_p: 8.0e-4       # [kg m^2] link inertia about its centre of mass
I_b: 0.9624       # [kg m^2] beam inertia about its centre, m_b D^2 / 3
k_m: 74.4         # [N/A] motor constant
c_s: 0.0          # [N m] arctan bearing friction off: the LuGre bearing below replaces it
c_v: 0.0          # [N m s/rad]
varphi: 0.0       # [s/rad]
# Beam joints (issue 17's extension of Appendix B; tilt4.h joint_stiffness, joint_damping): left
# off (Appendix B's free tilt) until they are identified; nothing on the rig measures them. A
# guess of a 20 Hz tilt mode with 5 % damping (k_phi = (2 pi 20)^2 M22 = 4.112e4 N m/rad,
# d_phi = 32.72 N m s/rad, M22 = I_b + (m_Y1 + m_Y2) D^2 = 2.604 kg m^2) changes documented results:
# in A.5's chained run (equal Y currents, no Y1/Y2 loops) the free beam drifts to a 2.3 degree
# tilt and the jointed one stays within 3e-5 rad, and the X current's broadband part, which
# excites the flexible modes, falls tenfold, so the 155 Hz peak sinks to 1.9 times its
# surroundings (docs/twin.md).

# Axis friction (guides, cable chains, seals) [choice]: the report assumes it compensated by the
# servos (3.1) and measures currents "significantly larger" than simulated (4.2, 4.4) without
# figures. Levels of 6-14 N (0.08-0.19 A at k_m = 74.4 N/A) are usual for profile-rail guided
# linear motor stages of this size; stiction about 1.3 F_c and v_s = 5 mm/s are the usual Stribeck
# shape [lit: Armstrong-Helouvry, Dupont, Canudas de Wit, Automatica 30(7) 1994]. Y2 a little
# rougher than Y1, so the beam is pushed to tilt as on the rig.
friction_x_coulomb: 6.0
friction_x_stiction: 8.0
friction_x_stribeck_velocity: 0.005
friction_x_viscous: 15.0
friction_y1_coulomb: 10.0
friction_y1_stiction: 13.0
friction_y1_stribeck_velocity: 0.005
friction_y1_viscous: 25.0
friction_y2_coulomb: 11.0
friction_y2_stiction: 14.0
friction_y2_stribeck_velocity: 0.005
friction_y2_viscous: 25.0
friction_smoothing: 1.0e-4    # [m/s] tanh sign width: small against the motion, stable with twin_substeps (checked)

# Link bearing, LuGre [lit: Canudas de Wit et al. 1995]. F_c and sigma2 are Table 4.1's arctan
# model (c_s = 0.3320 I, c_v = 0.0217 I with I = 8e-4) [report]; the report says the continuous
# model underestimates static friction (abstract, 4.2), so F_s = 1.5 F_c [choice, the usual
# 1.2-2 range, lit above]. sigma0 from a presliding deflection F_c / sigma0 of about 2e-4 rad,
# under one link encoder count (7.9e-4 rad) [choice]; sigma1 = sqrt(sigma0 I_pivot) gives the
# bristle-link oscillation a damping ratio of 0.5 (the 1995 paper's choice), I_pivot = m_p L^2 + I_p.
bearing_sigma0: 1.3
bearing_sigma1: 0.047
bearing_sigma2: 1.736e-5
bearing_coulomb: 2.656e-4
bearing_stiction: 4.0e-4
bearing_stribeck_velocity: 0.02   # [rad/s] [choice] a tenth of the link rates of the experiments

# Cogging [choice]: iron-core linear motors have magnet pitches of about 24 mm (N to N) and
# cogging of about 0.5-1 % of their peak force (here 10 A * 74.4 N/A = 744 N) [lit: Zhu et al.
# 2002; manufacturers' data sheets]: 4 N fundamental, 1.5 N second harmonic.
cogging_pitch: 0.024
cogging_amplitude: 4.0
cogging_amplitude_2: 1.5
cogging_phase_2: 0.0

# Link plane not horizontal (Appendix A.1-A.3) [report + choice]: alpha = 1 degree (the report
# levels the platform with "a very basic spirit level" and corrects the tilt heuristically), so
# T_g = m_p L g sin(alpha) = 0.04 * 0.15 * 9.81 * sin(1 deg) = 1.027e-3 N m; the preferred angle
# is the mean remaining link error on the levelled platform, (-2.85 - 0.95)/2 = -1.9 degrees
# (Tables A.2, A.3) [report].
gravity_torque: 1.027e-3
gravity_angle: -0.0332

# Flexible modes (Appendix A.5, Figure A.9) [report]: 85 Hz seen in r_x, r_y and theta (so on X and
# on Y), 155 Hz only in r_y and theta (r_y moves with the X motor: on X only). Damping 2 % [choice:
# lightly damped steel structure]. Gains [choice]: each peak 5 times (14 dB) the rigid-body
# response at its frequency, g = 10 zeta / m with m the mass one motor moves (X: m_X + m_p =
# 9.16 kg; one Y motor: half the Y-moving mass, 59.48 / 2 = 29.74 kg). Figure A.9's heights are
# not in the text; the bounds: a peak below the rigid-body response (the earlier choice, a quarter
# of it) adds at most 25 % to the motion at its frequency and shows no peak in the residual
# spectrum (docs/twin.md, "Welch spectrum"), and at 10 times the vimfc X loop oscillates at 155 Hz
# (growing from 0.1 to 0.9 mm within 10 s of the circle): 5 keeps it a gain margin of 2 against
# the modes, as the rig's servos evidently have.
mode1_frequency: 85.0
mode1_damping: 0.02
mode1_gain_x: 2.183e-2
mode1_gain_y: 6.725e-3
mode2_frequency: 155.0
mode2_damping: 0.02
mode2_gain_x: 2.183e-2
mode2_gain_y: 0.0

# Encoders [config]: 1e6 counts/m on X, Y1, Y2 and 8000 counts/rev on the link
# (deploy/bridge-emulated.yaml, deploy/bridge-comedi.yaml). Noise [choice]: half a count on the
# linear axes (read-head jitter, vibration), none beyond quantisation on the link.
encoder_x: 1.0e-6
encoder_y1: 1.0e-6
encoder_y2: 1.0e-6
encoder_link: 7.853981633974483e-4   # 2 pi / 8000
noise_x: 5.0e-7
noise_y1: 5.0e-7
noise_y2: 5.0e-7
noise_link: 0.0
noise_seed: 17
velocity_cutoff: 200.0   # [Hz] the bridge's velocity filter (deploy/bridge-*.yaml velocity_cutoff) [config]

# Amplifiers [config + choice]: saturation 10 A (deploy/bridge-emulated.yaml
# amplifier_current_limit); current-loop bandwidth 1 kHz [choice: PWM servo amplifiers have
# 1-3 kHz]; the controller's output is latched at the next sample: one sample of delay.
amplifier_current_limit: 10.0
amplifier_bandwidth: 1000.0
delay_samples: 1
twin_substeps: 8   # h = 62.5 us at 2 kHz: the axis friction's stability bound needs h * slope / m < 2
