# Model predictive control with heave preview (docs/optimal.md): horizon H steps of dt [s] (the
# preview length, 5 s), r_u the weight on u_p^2 [m^2], preview perfect | predicted | none, the AR
# predictor of `predicted` (docs/prediction.md), the tolerance eps (OSQP; DAQP: primal) and iteration cap.
kind: mpc
horizon: 50
dt: 0.1
u_max: 10.0
r_u: 1.0e-6
preview: perfect
predictor:
  order: 128
  fit_window: 1200.0
  refit_every: 60.0
  ridge: 1.0e-8
  startup_order: 0          # before the first fit (68.8 s): hold the last value; q > 0: fits of order q
  startup_refit_every: 5.0
eps: 1.0e-6
max_iter: 4000
qp: dense    # dense: each run exact (DAQP) | batch: one OSQP problem | per_run: OSQP per run (docs/optimal.md)
latency_compensation: none   # none | predict: the heave predicted forward by sensor.latency_s (docs/robustness.md)
