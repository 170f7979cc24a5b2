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
  - 90.0
  - 135.0
  slew_deg: null
  sampling: random
policy: builtin:td3_preview
history: 64
fit:
  records: 160
  duration: 1000.0
  seed: 4242
  ridge: 1.0e-08
  rate: true
  hold: true
  sea_state: moderate
check:
  records: 32
  seed: 4343
threads: 1
