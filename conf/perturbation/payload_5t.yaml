# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): a 5 t payload.
plant:
  name: payload_5t
  m: 5000.0
