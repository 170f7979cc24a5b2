# The same 25 samples 0.2 s apart, predicted from past heave measurements only (docs/prediction.md).
steps: 25
stride: 2
kind: predicted
predictor:
  order: 128
  fit_window: 1200.0
  refit_every: 60.0
  ridge: 1.0e-8
  startup_order: 0          # before the first fit (68.8 s): hold the last value; q > 0: fits of order q
  startup_refit_every: 5.0
