# ahc-predict: the error of the causal heave predictor (ahc.prediction) vs horizon over sea states x
# seeds; writes prediction_error.csv next to the resolved config. The predictor is fed the measured
# winch heave (with the noise group's measurement noise) and scored against the true heave.
defaults:
  - sea_state: paper
  - ship: kcs
  - waves: paper
  - noise: none
  - _self_

predictor:            # ahc.prediction.ARConfig (the same defaults)
  order: 128          # past samples per prediction
  fit_window: 1200.0  # seconds of past data per least-squares fit
  refit_every: 60.0   # seconds between fits
  ridge: 1.0e-8       # Tikhonov weight relative to the Gram matrix's mean diagonal
  startup_order: 0    # before the first fit: 0 holds the last value, q in [1, order) fits order q on 15 q rows
  startup_refit_every: 5.0  # seconds between those startup fits
horizons_s: [0.5, 1, 2, 3, 5, 7.5, 10]  # reported horizons [s], multiples of waves.dt
warmup: ${predictor.fit_window}  # seconds left out of the error (the fits on a partly filled window)
seeds: [0]            # one realisation of sea and noise per seed and sea state
threads: 1            # torch.set_num_threads (the predictor is numpy: set OMP_NUM_THREADS)

hydra:
  run:
    dir: runs/predict/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: runs/predict-multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
