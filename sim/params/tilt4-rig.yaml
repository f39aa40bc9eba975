# tilt4 model for simulating the rig: the masses of Table B.2 plus the link bearing friction of
# Table 4.1 (c_s = 0.3320 I, c_v = 0.0217 I with I = 8e-4 as printed there, varphi = 100).
# The bearing sits on the X carriage, so the friction acts on the relative rate theta' - phi'. SI units.
model: tilt4
D: 0.3            # [m] half the distance between the Y motors; x = D is the beam centre
L: 0.15           # [m] pivot to link centre of mass
m_Y1: 9.12        # [kg] Y1 motor
m_Y2: 9.12        # [kg] Y2 motor
m_X: 9.12         # [kg] X motor
m_p: 0.04         # [kg] link
m_b: 32.08        # [kg] X beam
I_p: 8.0e-4       # [kg m^2] link inertia about its centre of mass
I_b: 0.9624       # [kg m^2] beam inertia about its centre, m_b D^2 / 3
k_m: 74.4         # [N/A] motor constant
c_s: 2.656e-4     # [N m] 0.3320 * 8e-4: Coulomb level (Table 4.1)
c_v: 1.736e-5     # [N m s/rad] 0.0217 * 8e-4: viscous friction (Table 4.1)
varphi: 100.0     # [s/rad] arctan sharpness (Table 4.1)
