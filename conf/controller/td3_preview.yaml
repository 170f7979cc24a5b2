# The policy shipped for every sea and heading with the heave preview predicted from the measured heave
# (ahc/data/policies/td3_preview): session 18's actor fitted to the MPC with that preview (ahc-train imitation=mpc,
# one iteration; 512 x 512 with a linear path beside it, agent.actor_skip; 25 predicted samples 0.2 s apart and the
# drive's signals; ahc/data/policies/td3_preview/init) polished 400 steps through the env on every sea and heading
# behind the predictor that starts at once (polish=gradient), then 400 more on 90-135 deg with the compensation loss
# (docs/training.md, "Polishing td3_preview"); runs at its own control step (0.1 s, 10 sub-steps).
kind: policy
path: builtin:td3_preview
predictor:          # its preview's predictor starts at once (polished behind it: policy.json's; the actor it was
  startup_order: 6  # polished from was trained behind the one that holds for 68.8 s: docs/training.md)
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
