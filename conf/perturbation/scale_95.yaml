# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the sensor reports 95 % of the heave (an MRU's 5 % specification).
sensor:
  scale: 0.95
