# The rope-limit suite: every controller on the paper's four seas at 135 deg (the paper's heading) and at
# 90 deg (beam seas, where the roll at the crane's offset adds heave and the rope-speed limit binds), on
# the same fresh histories, with the bound (oracle_pct, fraction_of_oracle). One command, one table and
# one figure (docs/evaluation.md, "The rope-limit suite"):
#   ahc-evaluate --config-name suite                      # runs/suite/<date_time>/<job>/metrics.csv
#   ahc-report runs/suite/<date_time>                     # -> report/table_suite.csv, figures/suite.png
# Jobs run in one process (the basic launcher), so each heading's bound is solved once and shared.
defaults:
  - evaluate
  - _self_

seeds: [5000]       # never a training seed (ahc-train draws its pool, validation 1000 and final 2000 elsewhere)
traces:
  enabled: false    # 16 jobs x 4 seas x 10000 s; traces.enabled=true to keep them
skip_existing: true # re-running the command with hydra.sweep.dir=<dir> completes a killed suite

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      controller: pd,feedforward,lqi,sliding_mode,mpc_predicted,ddpg,ddpg_allsea,td3_preview
      ship.heading_deg: 135,90
  sweep:
    dir: runs/suite/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
