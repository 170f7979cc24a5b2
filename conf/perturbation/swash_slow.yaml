# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the swash time constant x 2.
plant:
  name: swash_slow
  T_w: 2.0
