# Polish the actor by the gradient of its compensation through the batched env before the RL updates
# (ahc.agents.polish, docs/training.md): each iteration one Adam step (lr) on the mean loss of `envs` episodes of
# horizon_s from rest, scored from settle_s, each on its own training window and drawn plant (loss: log, the log
# relative squared error ln(e_rms^2 / z_rms^2); compensation, e_rms / z_rms = 1 - compensation % / 100; power,
# (e_rms / z_rms)^power, between the two); an episode above max_error relative RMS error (an unstable loop) is
# left out of the step; the gradient's norm clipped at clip; the actor of the best validation (every
# validate_every iterations, a fixed batch of 4 x envs episodes) kept.
kind: gradient
loss: log
iterations: 600
lr: 1.0e-4
envs: 32
horizon_s: 30.0
settle_s: 10.0
max_error: 0.5
clip: 1.0
validate_every: 25
power: 0.5          # loss: power, the mean of (e_rms / z_rms)^power (1: compensation; towards 0: as log)
workers: 1          # processes each step's episodes and the validation's batches are split among (2 on 2 cores)
