# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the sensor reports 105 % of the heave.
sensor:
  scale: 1.05
