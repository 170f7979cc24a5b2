# The policy shipped for every sea and heading without the preview (ahc/data/policies/ddpg_allsea): td3_preview with
# its heave preview replaced by one fixed linear predictor of the heave and its rate from the last 64 frames (6.4 s),
# folded into its first layer (ahc-fold; ahc/data/policies/ddpg_allsea/fold), then polished through the env on every
# sea at 90-135 deg with the start-up scored: 200 steps of polish.loss=power, polish.settle_s=5 (docs/training.md,
# "Folding a fixed predictor into td3_preview"); it observes the 4 measurements and the drive's 2 signals of each
# frame, runs at its own control step (0.1 s, 10 sub-steps). Polished on the design model only: docs/robustness.md.
kind: policy
path: builtin:ddpg_allsea
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
