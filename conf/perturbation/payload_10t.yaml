# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): a 10 t payload.
plant:
  name: payload_10t
  m: 10000.0
