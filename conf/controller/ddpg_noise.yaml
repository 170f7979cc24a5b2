# The DDPG policy shipped for the noise cases (ahc/data/policies/ddpg_noise): the setting of `ddpg`
# trained with the low measurement noise on z_w and zdot_w (ahc-train noise=low; docs/training.md),
# so it passes less sensor noise to the winch; runs at its own control step (0.1 s, 10 sub-steps).
kind: policy
path: builtin:ddpg_noise
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
