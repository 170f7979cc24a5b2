# The paper's DDPG on error features with a bias-free actor (docs/training.md, the shipped policy):
# the compensated motion and its rate as features (agent.features=error) scaled to order one, a 2 s
# discount horizon, and an actor without biases, positively homogeneous like the linear winch's
# ideal unsaturated law, so that what it learns on the moderate sea carries to the other seas.
defaults:
  - ddpg
  - _self_
features: error
obs_scale: [0.01, 0.01, 0.5, 0.5]
gamma: 0.95
actor_bias: false
actor_out_init: 3.0e-3  # the tanh starts unsaturated (a saturated one has no gradient to leave by)
