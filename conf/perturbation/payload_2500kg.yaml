# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): a 2.5 t payload.
plant:
  name: payload_2500kg
  m: 2500.0
