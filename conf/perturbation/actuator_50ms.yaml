# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the command reaches the swash 50 ms late.
actuator:
  latency_s: 0.05
