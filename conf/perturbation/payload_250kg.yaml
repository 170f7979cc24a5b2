# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): a 0.25 t payload (Table 2: 1 t).
plant:
  name: payload_250kg
  m: 250.0
