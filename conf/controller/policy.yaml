# A trained policy: the `policy` folder of an ahc-train run (policy.pt2 + policy.json); it runs at
# the control step and with the sub-steps it was trained with.
kind: policy
path: ???
name: null   # its name in metrics.csv and the reports (null: the agent, e.g. ddpg)
predictor: null   # a policy with a predicted preview: ARConfig keys replacing the ones it was trained with
                  # (e.g. {startup_order: 6}, docs/prediction.md); null: policy.json's
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
