# The winch the closed loop simulates (docs/robustness.md). null: the design model's value (the `winch`
# group, which the classical laws, the MPC and training use); a number: this plant's, absolute, SI units.
# plant=nominal sets none, so it is the design model exactly. ahc-evaluate plant.m=5000 plant.name=m5t
name: nominal
g: null         # [m/s^2]
K_oil: null     # [Pa]
V_c: null       # [m^3]
D_p: null       # [m^3]
D_m: null       # [m^3]
omega_p: null   # [-]
k_1p: null      # [m^3/(s Pa)]
k_1m: null      # [m^3/(s Pa)]
T_w: null       # [s]
k: null         # [-]
r: null         # [m]
eta_m: null     # [-]
J_w: null       # [kg m^2]
b: null         # [Table 2: viscous friction]
m: null         # [kg]
x_p_max: null   # [-]
