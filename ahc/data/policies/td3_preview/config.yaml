sea_state:
  slight:
    hs: 1.5
    tp: 6.0
  moderate:
    hs: 4.0
    tp: 9.0
  rough:
    hs: 6.0
    tp: 12.0
  very_rough:
    hs: 8.5
    tp: 14.0
ship:
  rao: kcs
  heading_deg: 135.0
  crane:
    x: -1.5
    'y': 2.0
    slew_deg: 30.0
    boom: 3.0
waves:
  duration: 10000.0
  dt: 0.1
  repeat_period: null
  n_components: null
  omega_min: 0.0
  omega_max: .inf
  jitter: true
winch:
  g: 9.8
  K_oil: 1800000000.0
  V_c: 0.002
  D_p: 4.0e-05
  D_m: 4.0e-06
  omega_p: 45.0
  k_1p: 0.0
  k_1m: 0.0
  T_w: 1.0
  k: 200.0
  r: 0.5
  eta_m: 0.65
  J_w: 150.0
  b: 10000.0
  m: 1000.0
  x_p_max: 1.0
env:
  dt: 0.1
  n_substeps: 10
  u_max: 10.0
  episode_steps: 3000
  initial_state: paper
  heave_rate: analytic
  kernel: auto
  reward: paper
  reward_scale: 0.05
  observe_drive: true
  observe_pressure: false
agent:
  kind: td3
  critic: paper
  actor_lr: 0.001
  critic_lr: 0.002
  tau: 0.005
  gamma: 0.95
  batch_size: 128
  buffer_size: 50000
  ou_theta: 0.15
  ou_sigma: 0.0005
  expl_sigma: 0.01
  features: error
  obs_scale:
  - 1
  - 1
  - 1
  - 1
  actor_bias: true
  actor_out_init: null
  actor_hidden:
  - 512
  - 512
  actor_skip: true
  history: 1
  history_inputs: all
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
  alpha_init: 1.0
  alpha_lr: 0.0003
  base: null
  actor_warmup: 10000
  init_policy: /work/main/runs/s32/pw2/polish_log/policy
  critic_plant: false
noise:
  kind: none
sensor:
  kind: ideal
  latency_s: 0.0
  scale: 1.0
  rate_hz: null
actuator:
  latency_s: 0.0
estimator:
  kind: none
disturbance:
  kind: none
preview:
  steps: 25
  stride: 2
  kind: predicted
  predictor:
    order: 128
    fit_window: 1200.0
    refit_every: 60.0
    ridge: 1.0e-08
    startup_order: 6
    startup_refit_every: 5.0
train_seas:
  kind: random
  seas:
  - slight
  - moderate
  - rough
  - very_rough
  - hs:
    - 2.0
    - 8.0
    tp:
    - 7.0
    - 13.0
  weights: null
  heading_deg:
  - 90
  - 135
  slew_deg: null
  sampling: random
train_plant:
  kind: fixed
imitation:
  kind: none
polish:
  kind: gradient
  loss: compensation
  iterations: 400
  lr: 0.0001
  envs: 32
  horizon_s: 30.0
  settle_s: 10.0
  max_error: 0.5
  clip: 1.0
  validate_every: 25
  power: 0.5
  workers: 2
logger:
  kind: csv
  exp_name: logs
  dir: .
  log_hparams: false
  log_final: false
seed: 0
threads: 1
progress: false
resume: null
settle_s: 5.0
train:
  sea_state: moderate
  envs: 8
  total_frames: 0
  frames_per_batch: 800
  init_random_frames: 0
  utd_ratio: 1.0
  pool_records: 32
  pool_duration: 3000.0
  pool_scale:
  - 1.0
  - 1.0
  eval_every: 20000
  checkpoint_every: 20000
  select_on: all
validation:
  duration: 1000.0
  seeds:
  - 1000
  headings:
  - 135
  - 90
  plants: 0
  plant_ends: false
final:
  duration: 3000
  seeds:
  - 2000
  headings:
  - 135
  - 90
oracle:
  enabled: true
  window: 1000.0
  overlap: 50.0
  r_u: 1.0e-08
