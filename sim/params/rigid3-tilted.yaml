# The tilted platform of Appendix A.3 (Tables A.4-A.9): the nominal rigid3 plant (Table 4.1, as
# sim/params/rigid3-table-4-1.yaml) with a gravity torque on the link and no other twin effect.
# Use: hdrive study --params sim/params/rigid3-tilted.yaml (hdrive simulate takes it too).
model: rigid3
k_m: 74.4         # [N/A] motor constant
m_x: 16.304016    # [kg] 0.21914 k_m
m_y: 10.465104    # [kg] 0.14066 k_m
m_3: 0.04         # [kg] link mass
I: 8.0e-4         # [kg m^2] link inertia in (3.2)
l: 0.15           # [m] pivot to link centre of mass
c_s: 2.656e-4     # [N m] 0.3320 I
c_v: 1.736e-5     # [N m s/rad] 0.0217 I
varphi: 100.0     # [s/rad]

# tau_g(theta) = T_g sin(psi - theta) (common/twin/link_gravity.h). Direction [report, A.4]: after
# the heuristic correction "the equilibrium position of the link must be just over 180 degrees"
# and the gravity torque "is about zero when the reference angle equals 5 degrees": the stable
# equilibrium psi = 185 degrees, the unstable one at 5 degrees. Magnitude [choice]: the report
# corrected the levelled platform's tilt (1 degree in rig.yaml) "heuristically", without equipment
# to measure it; half of it remains: T_g = m3 l g sin(0.5 deg) = 0.04 * 0.15 * 9.81 * 0.008727.
gravity_torque: 5.136e-4
gravity_angle: 3.2288591161895095
