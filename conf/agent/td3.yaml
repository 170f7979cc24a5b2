# TD3 (TorchRL's TD3Loss): twin critics of the paper's shape, target policy smoothing (policy_noise,
# noise_clip as fractions of u_max), delayed actor updates; Gaussian exploration of std expl_sigma u_max.
defaults:
  - ddpg
  - _self_
kind: td3
