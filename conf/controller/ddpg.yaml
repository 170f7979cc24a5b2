# The DDPG policy shipped with ahc (ahc/data/policies/ddpg: trained by ahc-train on the moderate sea,
# its config.yaml and metrics.csv beside it); runs at its own control step (0.1 s, 10 winch sub-steps).
kind: policy
path: builtin:ddpg
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
