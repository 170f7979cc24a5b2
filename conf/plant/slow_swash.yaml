# A slower swash actuator: T_w = 2 s, twice Table 2's.
defaults:
  - nominal
  - _self_

name: slow_swash
T_w: 2.0
