# The policy shipped for every sea and heading with the heave preview predicted from the measured heave
# (ahc/data/policies/td3_preview): an actor fitted to the MPC with that preview (ahc-train imitation=mpc, one
# iteration: behaviour cloning on the MPC's closed loop; 512 x 512 with a linear path beside it, agent.actor_skip;
# 25 predicted samples 0.2 s apart and the drive's signals) in a TD3 run whose 2,400 frames only warmed its critic,
# so the actor is the imitation (docs/training.md, "Imitating the MPC", "A linear path beside the MLP"); runs at
# its own control step (0.1 s, 10 sub-steps).
kind: policy
path: builtin:td3_preview
predictor:          # its preview's predictor starts at once (trained behind the one that holds for 68.8 s;
  startup_order: 6  # docs/training.md, "A predictor that starts at once")
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
