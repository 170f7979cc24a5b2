# The paper's DDPG with the observation divided by 0.05 (m, m/s): the setting of the policy shipped until
# session 4 (now agent=ddpg_error); it learns and generalises much better than the unscaled default.
defaults:
  - ddpg
  - _self_
obs_scale: [0.05, 0.05, 0.05, 0.05]
