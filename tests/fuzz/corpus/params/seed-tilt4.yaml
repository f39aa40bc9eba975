# tilt4 model of Appendix B with the catalogue values of Table B.2 and no link friction,
# exactly the model whose linearisation at rest gives (B.15). SI units.
model: tilt4
D: 0.3            # [m] half the distance between the Y motors; x = D is the beam centre
L: 0.15           # [m] pivot to link centre of mass
m_Y1: 9.12        # [kg] Y1 motor
m_Y2: 9.12        # [kg] Y2 motor
m_X: 9.12         # [kg] X motor
m_p: 0.04         # [kg] link
m_b: 32.08        # [kg] X beam
I_p: 8.0e-4       # [kg m^2] link inertia about its centre of mass ("1/1250" in M44 of (B.5))
I_b: 0.9624       # [kg m^2] beam inertia about its centre, m_b D^2 / 3 as in M22 of (B.5)
k_m: 74.4         # [N/A] motor constant ("372/5 k_m" in (B.7) is k_m itself)
c_s: 0.0          # [N m] link bearing Coulomb level (acts on theta' - phi')
c_v: 0.0          # [N m s/rad] link bearing viscous friction
varphi: 0.0       # [s/rad] arctan sharpness
