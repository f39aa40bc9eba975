# rigid3 plant/controller model (3.2) with the identified values of Table 4.1. SI units.
# Table 4.1 quotes the masses as multiples of k_m and the friction coefficients as multiples of I;
# the products are written out here. Its unit labels for c_s [Ns/m] and c_v [N] do not fit (3.2),
# where c_s is a torque and c_v a torque per rad/s. I = 8e-4 is used as printed (Table 4.1 lists
# it as the link inertia of (3.2), i.e. about the pivot).
model: rigid3
k_m: 74.4         # [N/A] motor constant
m_x: 16.304016    # [kg] 0.21914 k_m: mass along r_x per unit i_Y (half the Y-moving mass, (3.3))
m_y: 10.465104    # [kg] 0.14066 k_m: mass along r_y, m_X + m_3 (3.3)
m_3: 0.04         # [kg] link mass
I: 8.0e-4         # [kg m^2] link inertia in (3.2)
l: 0.15           # [m] pivot to link centre of mass (Table 4.1's "L")
c_s: 2.656e-4     # [N m] 0.3320 I: Coulomb level of the arctan friction
c_v: 1.736e-5     # [N m s/rad] 0.0217 I: viscous friction
varphi: 100.0     # [s/rad] arctan sharpness (a rough estimate in the report, not identified)
