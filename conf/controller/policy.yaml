# A trained policy: the `policy` folder of an ahc-train run (policy.pt2 + policy.json); it runs at
# the control step and with the sub-steps it was trained with.
kind: policy
path: ???
name: null   # its name in metrics.csv and the reports (null: the agent, e.g. ddpg)
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
