# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the bulk modulus x 0.25.
plant:
  name: oil_quarter
  K_oil: 4.5e8
