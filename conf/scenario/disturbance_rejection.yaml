# @package _global_
# Case 3 (section 5.3): compensation with the band-limited disturbance on the rope acceleration.
defaults:
  - override /noise: none
  - override /disturbance: band_limited
scenario:
  name: disturbance_rejection
  reference: null
