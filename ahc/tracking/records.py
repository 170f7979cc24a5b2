"""What the apps log: the flattened config (hparams), metrics tables as scalars, one-shot logging."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from ahc.config_keys import to_dict
from ahc.tracking.config import LoggerConfig, build_logger_config
from ahc.tracking.loggers import close_logger, make_logger, run_name

#: Numeric columns of metrics.csv that describe the run rather than measure it (not logged).
NOT_METRICS = ("seed", "frames", "control_dt_s", "duration_s", "settle_s")
#: ahc-train's final metrics, per sea state (mean over the final seeds).
FINAL_METRICS = ("compensation_pct", "oracle_pct", "fraction_of_oracle")


def flat_params(cfg: Any, prefix: str = "") -> dict[str, Any]:
    """A resolved config as {"a.b.c": scalar}: numbers, bools and strings as they are, lists as JSON,
    null as "null" (what TensorBoard's hparams and MLflow's params take)."""
    out = {}
    for key, value in to_dict(cfg).items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flat_params(value, f"{name}."))
        elif value is None or isinstance(value, (list, tuple)):
            out[name] = json.dumps(value)
        else:
            out[name] = value
    return out


def log_hparams(logger, cfg: Any) -> None:
    """The flattened, resolved config as the run's hyperparameters (None: nothing)."""
    if logger is not None:
        logger.log_hparams(flat_params(cfg))


def table_scalars(table: pd.DataFrame) -> dict[str, float]:
    """One scalar per (sea_state, seed, metric) of a metrics table: ``moderate/seed_0/compensation_pct``."""
    columns = [c for c in table.select_dtypes("number").columns if c not in NOT_METRICS]
    return {f"{row['sea_state']}/seed_{int(row['seed'])}/{c}": float(row[c])
            for _, row in table.iterrows() for c in columns}


def final_scalars(table: pd.DataFrame) -> dict[str, float]:
    """ahc-train's final metrics per sea state, mean over seeds: ``final/moderate/compensation_pct``."""
    columns = [c for c in FINAL_METRICS if c in table]
    means = table.groupby("sea_state", sort=False)[columns].mean()
    return {f"final/{sea}/{c}": float(v) for sea, row in means.iterrows() for c, v in row.items()}


def log_scalars(logger, scalars: Mapping[str, float], step: int = 0) -> None:
    """Each scalar at ``step``, NaNs left out (None: nothing)."""
    for name, value in scalars.items() if logger is not None else ():
        if not math.isnan(value):
            logger.log_scalar(name, value, step=step)


def log_once(node: Any, out_dir: str | Path, scalars: Mapping[str, float], app: str, hparams: Any = None,
             step: int = 0, name: str | None = None) -> None:
    """Open the tracker of a ``logger`` mapping or `LoggerConfig` (None: none) in out_dir, log hparams
    (when its log_hparams) and the scalars, close it: ahc-evaluate's and ahc-report's metrics. name: the
    run's (default: from out_dir)."""
    cfg = node if isinstance(node, LoggerConfig) else build_logger_config(node, default="none")
    logger = make_logger(cfg, out_dir, name or run_name(Path(out_dir)), app=app)
    failed = True
    try:
        if cfg.log_hparams and hparams is not None:
            log_hparams(logger, hparams)
        log_scalars(logger, scalars, step)
        failed = False
    finally:
        close_logger(logger, failed)
