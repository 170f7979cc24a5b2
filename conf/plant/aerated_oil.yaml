# Entrained air softens the oil: an effective bulk modulus of a third of Table 2's 1.8 GPa (a few
# per cent of free air at the line pressure does this, e.g. Merritt, Hydraulic Control Systems, ch. 2).
defaults:
  - nominal
  - _self_

name: aerated_oil
K_oil: 6.0e8
