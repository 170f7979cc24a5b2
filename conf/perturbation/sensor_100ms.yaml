# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the heave reaches the controller 100 ms late.
sensor:
  latency_s: 0.1
