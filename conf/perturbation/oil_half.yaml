# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the bulk modulus x 0.5 (aerated oil).
plant:
  name: oil_half
  K_oil: 9.0e8
