# TD3 on error features (docs/training.md, docs/optimal.md): the compensated motion and its rate as
# features (agent.features=error) scaled to order one, a 2 s discount horizon, small exploration.
defaults:
  - td3
  - _self_
features: error
obs_scale: [0.01, 0.01, 0.5, 0.5]
gamma: 0.95
expl_sigma: 0.01
