# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the swash time constant x 0.5.
plant:
  name: swash_fast
  T_w: 0.5
