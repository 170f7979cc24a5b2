# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the heave reaches the controller 200 ms late.
sensor:
  latency_s: 0.2
