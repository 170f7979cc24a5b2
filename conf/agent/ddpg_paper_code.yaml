# DDPG as the paper's public code set it: tau 0.001, critic branches 32/32 and 32, then 256/256.
defaults:
  - ddpg
  - _self_
critic: paper_code
tau: 0.001
