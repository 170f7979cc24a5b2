# ahc-train: train an agent on one sea state (train.sea_state, the paper: moderate; or on the train_seas
# distribution), select the policy on held-out histories of every sea state (and validation.headings),
# evaluate it on fresh ones. Outputs in the run directory: pool.csv (the training histories' draws),
# learning_curve.csv, validation.csv, metrics.csv (final evaluation), policy/ (policy.pt2, policy.onnx, policy.json),
# checkpoints/, logs/ (CSVLogger scalars; logger=tensorboard | mlflow | wandb | none: docs/tracking.md),
# learning_curve.rrd.
defaults:
  - sea_state: paper
  - ship: kcs
  - waves: paper
  - winch: paper
  - env: paper
  - agent: ddpg
  - noise: none
  - sensor: ideal        # sensor.latency_s, sensor.scale: the heave the policy observes, late and scaled
  - actuator: ideal      # actuator.latency_s: its commands reach the swash late (docs/robustness.md)
  - estimator: none     # kalman: the policy observes the heave through the Kalman filter (docs/estimation.md)
  - disturbance: none
  - preview: none       # perfect | predicted: the agent also observes the future heave (docs/optimal.md)
  - train_seas: fixed   # all_seas: each training history draws its sea and heading (docs/training.md)
  - train_plant: fixed  # robust: each episode draws its payload, oil, swash and delays (docs/robustness.md)
  - imitation: none     # mpc: DAgger from the MPC before the RL updates (docs/training.md)
  - polish: none        # gradient: the actor's compensation polished through the env before the RL updates
  - logger: csv         # the scalars' tracker: csv (<run>/logs) | tensorboard | mlflow | wandb | none
  - _self_

seed: 0
threads: 2
progress: true          # tqdm progress bar with the latest episode's reward and compensation
resume: null            # a checkpoint (or a run's checkpoints/ folder) to continue from
settle_s: 5.0           # s of start-up left out of the held-out scores and the bound (ahc-evaluate's settle_s)

train:
  sea_state: moderate   # must be one of the sea_state group's entries
  envs: 8
  total_frames: 450000  # the paper: 150 episodes x 3000 steps
  frames_per_batch: 800
  init_random_frames: 800  # uniform random actions first: one batch (2000 before session 6; docs/training.md)
  utd_ratio: 1.0        # gradient updates per collected transition
  pool_records: 16      # training histories (the paper: one of 300 s)
  pool_duration: 3000.0
  pool_scale: [1.0, 1.0] # each history's amplitude times a log-uniform gain in [lo, hi] (domain randomisation)
  eval_every: 20000
  checkpoint_every: 20000
  select_on: moderate   # a sea state (its held-out compensation, mean over the headings) or all (every run)

validation:             # held-out histories for policy selection (every train.eval_every frames)
  duration: 1000.0
  seeds: [1000]
  headings: null        # wave headings [deg] of the held-out histories (null: ship.heading_deg)
  plants: 0             # also on this many plants drawn from train_plant (robust); the score: the worst plant's
  plant_ends: false     # also on each drawn key's range ends, one key at a time (<key>_lo, <key>_hi)
final:                  # fresh histories for the selected policy's report (metrics.csv)
  duration: 10000.0
  seeds: [2000]
  headings: null
oracle:                 # the optimal bound on the final histories (oracle_pct in metrics.csv; docs/optimal.md)
  enabled: true
  window: 1000.0
  overlap: 50.0
  r_u: 1.0e-8

hydra:
  run:
    dir: runs/train/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: runs/train-multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
