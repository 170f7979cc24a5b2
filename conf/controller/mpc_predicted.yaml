# The MPC with the heave preview predicted from the measured heave only (the AR predictor,
# docs/prediction.md): the fair preview-aware comparison for a learnt policy with `preview=predicted`.
defaults:
  - mpc
  - _self_
preview: predicted
