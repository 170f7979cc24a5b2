# ahc-fold: a preview policy's preview replaced by one fixed linear heave predictor from its last `history`
# frames, folded into its first layer (docs/training.md, "Folding a fixed predictor into td3_preview"): a policy
# that observes history and no preview. Writes <run>/policy/, predictor.csv (the coefficients per input, lag and
# horizon), prediction_error.csv (the predictor's normalised RMS error on the fit and check histories),
# histories.csv (their draws), config.yaml and run.json.
defaults:
  - sea_state: paper
  - ship: kcs
  - waves: paper
  - winch: paper
  - train_seas: all_seas   # the fit histories' seas and headings, drawn as ahc-train's pool
  - _self_

policy: builtin:td3_preview  # a one-frame policy with a heave preview (builtin:<name> or a policy folder)
history: 64                  # the predictor's lags: the folded policy's frames (6.4 s at 0.1 s)
fit:
  records: 160               # synthetic histories the predictor is fitted on (one least-squares solve)
  duration: 1000.0           # s each
  seed: 4242                 # their draws' and synthesis's seed (never an evaluation seed)
  ridge: 1.0e-8              # Tikhonov weight relative to the Gram matrix's mean diagonal, in (0, 1]
  rate: true                 # the predictor also reads the heave's rate (the frames' zdot_winch channel)
  hold: true                 # per horizon the heave's weights sum to one, the rate's to zero: a constant history
                             # (the start-up's padding) holds instead of predicting motion (docs/prediction.md)
  sea_state: moderate        # train_seas kind fixed only: the one sea
check:
  records: 32                # other histories the predictor's error is also reported on
  seed: 4343
train_seas:
  heading_deg: [90.0, 135.0] # td3_preview's and ddpg_allsea's training headings
threads: 1

hydra:
  run:
    dir: runs/fold/${now:%Y-%m-%d_%H-%M-%S}
