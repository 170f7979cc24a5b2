# The paper's DDPG with the observation divided by 0.05 (m, m/s): the setting of the shipped policy,
# which learns and generalises to the other sea states much better than the unscaled default.
defaults:
  - ddpg
  - _self_
obs_scale: [0.05, 0.05, 0.05, 0.05]
