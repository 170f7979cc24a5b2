# @package _global_
# Case 4 (section 5.4): compensation with high measurement noise on z_w and zdot_w.
defaults:
  - override /noise: high
  - override /disturbance: none
scenario:
  name: noise_high
  reference: null
