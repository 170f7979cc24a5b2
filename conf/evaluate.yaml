# ahc-evaluate: a controller in a case (scenario) over sea states x seeds; writes metrics.csv,
# psd.csv and traces.rrd next to the resolved config. Cases set noise and disturbance (scenario=...);
# either can be overridden after it (noise=high).
defaults:
  - heave: synthetic
  - sea_state: paper
  - ship: kcs
  - waves: paper
  - winch: paper      # the design model: the classical laws, the MPC and training use it
  - plant: nominal    # the winch the closed loop simulates (nominal: the design model; docs/robustness.md)
  - sensor: ideal     # the heave the controller is told: latency_s, scale
  - estimator: none   # kalman | lowpass: the heave and rate estimated from the noisy measurement (docs/estimation.md)
  - actuator: ideal   # the drive: latency_s from a command to the swash
  - controller: pd
  - noise: none
  - disturbance: none
  - scenario: compensation
  - logger: none       # mlflow | tensorboard | wandb | csv: also log metrics.csv's values (docs/tracking.md)
  - _self_

seeds: [0]          # one realisation of sea, noise and disturbance per seed and sea state
n_substeps: 1       # winch sub-steps per control step
settle_s: 5.0       # s of start-up left out of every metric and the bound (the winch starts at rest while the
                    # ship is mid-wave; 0: score the whole history)
traces:             # traces.rrd (Rerun; docs/traces.md); traces=false: none
  enabled: true
  rate_hz: null     # samples per second kept (null: every record step, 1 / waves.dt); must divide 1 / waves.dt
  window_s: null    # null: the whole history; or [[start, end], ...] s, negative from the end, end null = the end:
                    # [[0, 600], [-600, null]] keeps the first and last 600 s
threads: 2          # torch.set_num_threads (and onnxruntime's threads with policy_runtime=onnx)
policy_runtime: torch  # a policy runs as policy.pt2 (torch) | policy.onnx in onnxruntime (onnx: what a deployment
                       # runs, docs/deployment.md; the actions agree to 3e-5)
skip_existing: false  # skip a job whose metrics.csv exists from the same config (re-running a killed sweep)
oracle:             # the optimal bound (oracle_pct, fraction_of_oracle in metrics.csv; docs/optimal.md)
  enabled: true     # about 0.6 s per 1000 s of history
  window: 1000.0    # s per QP
  overlap: 50.0     # s solved but not kept
  r_u: 1.0e-8       # weight on u_p^2 [m^2], a regulariser

hydra:
  run:
    dir: runs/evaluate/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: runs/evaluate-multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
