# Internal leakage of the pump and the motor, Q = k dp: each leaks 1e-12 m^3/(s Pa), 3.5e-5 m^3/s at
# 35 MPa, about 2 % of the pump's 1.8e-3 m^3/s (a volumetric efficiency of 98 % per unit, typical of
# axial piston units). Holding the 1 t payload (9.4 MPa) then takes a steady 1 % of swash.
defaults:
  - nominal
  - _self_

name: leakage
k_1p: 1.0e-12
k_1m: 1.0e-12
