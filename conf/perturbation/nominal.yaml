# @package _global_
# The robustness grid (conf/robustness.yaml, docs/robustness.md): the design model, no delay: every axis's reference point.
