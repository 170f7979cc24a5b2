# Polish the actor by the gradient of its compensation through the batched env before the RL updates
# (ahc.agents.polish, docs/training.md): each iteration one Adam step (lr) on the mean log relative squared
# error of `envs` episodes of horizon_s from rest, scored from settle_s, each on its own training window and
# drawn plant; an episode above max_error relative RMS error (an unstable loop) is left out of the step; the
# gradient's norm clipped at clip; the actor of the best validation (every validate_every iterations, a fixed
# batch of 4 x envs episodes) kept.
kind: gradient
iterations: 600
lr: 1.0e-4
envs: 32
horizon_s: 30.0
settle_s: 10.0
max_error: 0.5
clip: 1.0
validate_every: 25
