# @package _global_
# Case 1 (paper section 5.1): heave compensation, no disturbance, no noise.
defaults:
  - override /noise: none
  - override /disturbance: none
scenario:
  name: compensation
  reference: null
