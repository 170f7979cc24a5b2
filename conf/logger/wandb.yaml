# Weights & Biases (torchrl WandbLogger), offline by default: <run>/<dir>/wandb/offline-run-*;
# upload later with `wandb sync <run>/wandb/offline-run-*`. Needs the wandb package (pip install wandb).
kind: wandb
exp_name: null        # the W&B run name (null: the run directory's name)
dir: .                # wandb's dir, relative to the run directory (or absolute)
project: ahc
offline: true
log_hparams: true     # the resolved config, flattened, as the run's config
log_final: true
