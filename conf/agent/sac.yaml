# SAC (TorchRL's SACLoss): a TanhNormal actor on [-u_max, u_max] (its deterministic action u_max tanh(loc)),
# twin critics of the paper's shape, entropy coefficient learnt from alpha_init (target entropy -1).
defaults:
  - ddpg
  - _self_
kind: sac
alpha_init: 1.0
alpha_lr: 3.0e-4
