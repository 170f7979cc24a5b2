# The robustness study: every controller on every point of the perturbation grid (conf/perturbation/: the
# payload, the oil's bulk modulus, the swash time constant, the sensor's latency and scale, the drive's
# latency, one at a time), on the same fresh histories, the bound solved on each plant (docs/robustness.md):
#   ahc-evaluate --config-name robustness                        # runs/robustness/<date_time>/<job>/metrics.csv
#   ahc-evaluate --config-name robustness hydra/launcher=basic   # the jobs one after another in this process
#   ahc-report runs/robustness/<date_time>                       # -> report/table_robustness.csv, figures
# The jobs run in parallel on every core (hydra-joblib-launcher; hydra.launcher.n_jobs=N for N workers): the whole
# grid in 8.7 min on 2 cores (bench/robustness_grid.py). The laws and the MPC are designed on the nominal winch and
# told nothing of the perturbation.
defaults:
  - evaluate
  - perturbation: nominal
  - override hydra/launcher: joblib
  - _self_

seeds: [6000]       # never a training seed, nor the suite's
waves:
  duration: 3000.0
n_substeps: 10      # plant sub-steps per control step: delays resolve to 1 ms (laws) and 10 ms (the MPC)
traces:
  enabled: false
threads: 1          # small jobs: torch on 2 threads beside another job on 2 cores runs the policies 6x slower
policy_runtime: onnx  # the policies as policy.onnx in onnxruntime: the deployed function, 4-9x faster per step than
                      # the .pt2 program at the batch of 4 (docs/benchmarks.md)
skip_existing: true # re-running the command with hydra.sweep.dir=<dir> completes a killed study

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      controller: pd,feedforward,lqi,sliding_mode,mpc_predicted,ddpg,ddpg_allsea,ddpg_noise,ddpg_robust,td3_preview
      perturbation: glob(*)
  sweep:
    dir: runs/robustness/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
