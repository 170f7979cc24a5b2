# @package _global_
# Case 2 (section 5.2, Fig. 7): compensation about a commanded payload offset [m] (positive up):
# raised-cosine ramps of `ramp` s from `start` s, held `hold` s (docs/evaluation.md).
defaults:
  - override /noise: none
  - override /disturbance: none
scenario:
  name: offset_tracking
  reference: {amplitude: 1.0, start: 100.0, ramp: 10.0, hold: 200.0}
