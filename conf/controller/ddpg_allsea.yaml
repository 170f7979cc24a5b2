# The policy shipped for every sea and heading without the preview (ahc/data/policies/ddpg_allsea): a residual on
# the LQI (agent.base=lqi; the law at the policy's 0.1 s step, designed on the design winch) that sees the last 64
# frames (6.4 s) of the measurements, the drive's signals, the load pressure and the law's command, polished through
# the env from the law itself (a zero residual) on every sea at 90-135 deg in two stages: 600 steps of
# polish.loss=compensation (ahc/data/policies/ddpg_allsea/init), then 300 of polish.loss=power (docs/training.md,
# "One stage at 64 frames, then the power loss"); runs at its own control step (0.1 s, 10 sub-steps). Polished on
# the design model only: docs/robustness.md.
kind: policy
path: builtin:ddpg_allsea
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
