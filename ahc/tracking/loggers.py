"""`make_logger`: the torchrl logger of a `LoggerConfig` (csv, tensorboard, mlflow, wandb or none)."""

from __future__ import annotations

import os
from importlib.util import find_spec
from pathlib import Path

from ahc.tracking.config import LoggerConfig

#: kind -> (the module it imports, how to install it).
REQUIREMENTS = {
    "tensorboard": ("tensorboard", "pip install tensorboard (or pip install 'ahc[tracking]')"),
    "mlflow": ("mlflow", "pip install 'ahc[tracking]' (mlflow-skinny) or pip install mlflow"),
    "wandb": ("wandb", "pip install wandb"),
}


def require(kind: str) -> None:
    """Raise ModuleNotFoundError naming the package to install when logger=kind's tracker is missing."""
    if kind in REQUIREMENTS and find_spec(REQUIREMENTS[kind][0]) is None:
        module, hint = REQUIREMENTS[kind]
        raise ModuleNotFoundError(f"logger={kind} needs the {module} package, which is not installed: {hint}")


def run_name(out: Path) -> str:
    """A run's name from its directory: its name, with the sweep's for a multirun job (<date>/<job>)."""
    out = Path(out)
    return f"{out.parent.name}/{out.name}" if out.name.isdigit() and out.parent.name else out.name


def make_logger(cfg: LoggerConfig, out_dir: str | Path, run_name: str, app: str = "ahc"):
    """The torchrl ``Logger`` writing under ``out_dir`` (the run directory), or None for kind none.
    ``run_name`` names the MLflow/W&B run; ``app`` is MLflow's default experiment."""
    if cfg.kind == "none":
        return None
    require(cfg.kind)
    from torchrl.record import loggers

    where = Path(out_dir) / cfg.dir  # an absolute dir replaces out_dir
    if cfg.kind == "csv":
        return loggers.CSVLogger(exp_name=cfg.exp_name or "", log_dir=str(where))
    if cfg.kind == "tensorboard":
        return loggers.TensorboardLogger(exp_name=cfg.exp_name or "", log_dir=str(where))
    if cfg.kind == "wandb":
        return loggers.WandbLogger(exp_name=cfg.exp_name or run_name, offline=cfg.offline, save_dir=str(where),
                                   project=cfg.project)
    uri = cfg.tracking_uri or where.resolve().as_uri()
    if uri.startswith("file:") or "://" not in uri:  # MLflow >= 3.x refuses file stores without this opt-in
        os.environ.setdefault("MLFLOW_ALLOW_FILE_STORE", "true")
    import mlflow

    logger = loggers.MLFlowLogger(exp_name=cfg.exp_name or app, tracking_uri=uri)
    mlflow.set_tags({"mlflow.runName": run_name, "ahc.app": app, "ahc.run_dir": str(Path(out_dir).resolve())})
    return logger


def close_logger(logger, failed: bool = False) -> None:
    """Flush and close ``logger`` (None: nothing); an MLflow run ends FINISHED (or FAILED)."""
    if logger is None:
        return
    logger.shutdown()
    from torchrl.record.loggers import MLFlowLogger

    if isinstance(logger, MLFlowLogger):
        import mlflow

        mlflow.end_run("FAILED" if failed else "FINISHED")
