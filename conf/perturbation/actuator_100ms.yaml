# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the command reaches the swash 100 ms late.
actuator:
  latency_s: 0.1
