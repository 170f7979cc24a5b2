# CSV files (torchrl CSVLogger), ahc-train's default: <run>/<dir>/<exp_name>/scalars/<name>.csv, i.e.
# <run>/logs/scalars/loss_actor.csv etc. (the run's config and metrics.csv already hold the hparams and
# final metrics; true adds logs/texts/hparams0.txt and logs/scalars/final/<sea>/*.csv).
kind: csv
exp_name: logs        # the subfolder of dir
dir: .                # relative to the run directory (or absolute)
log_hparams: false
log_final: false
