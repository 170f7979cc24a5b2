# The same 25 samples 0.2 s apart, predicted from past heave measurements only (docs/prediction.md).
steps: 25
stride: 2
kind: predicted
predictor:
  order: 128
  fit_window: 1200.0
  refit_every: 60.0
  ridge: 1.0e-8
