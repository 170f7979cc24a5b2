# @package _global_
# Case 4 (section 5.4): compensation with low measurement noise on z_w and zdot_w.
defaults:
  - override /noise: low
  - override /disturbance: none
scenario:
  name: noise_low
  reference: null
