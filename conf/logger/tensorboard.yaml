# TensorBoard event files (torchrl TensorboardLogger) in <run>/<dir>[/<exp_name>]:
#   tensorboard --logdir runs/train/<date>/tb       (or --logdir runs/train: every run)
# Needs the tensorboard package (pip install tensorboard, or pip install 'ahc[tracking]').
kind: tensorboard
exp_name: null        # a subfolder of dir (null: none)
dir: tb               # relative to the run directory (or absolute)
log_hparams: true     # the resolved config, flattened (HPARAMS tab; a timestamped sub-run of add_hparams)
log_final: true       # final/<sea_state>/{compensation_pct, oracle_pct, fraction_of_oracle} at the last step
