# The DDPG policy shipped for plants that differ from the design model (ahc/data/policies/ddpg_robust): it observes
# the drive (swash angle, rope speed) and the load pressure beside the measurements; session 21's policy (trained on
# payloads drawn from 250 kg to 10 t, then fine-tuned with the swash time constant, 0.5-2 s, and the drive latency,
# 0-0.1 s, drawn too: ahc/data/policies/ddpg_robust/init) polished 1,000 steps through the env on drawn plants and
# the four seas (polish=gradient, the best of 40 validations kept at 750; docs/robustness.md); runs at its own
# control step (0.1 s, 10 sub-steps).
kind: policy
path: builtin:ddpg_robust
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
