"""Experiment trackers: the run's scalars through torchrl.record.loggers (the ``logger`` group).

`LoggerConfig` (`config`) validates the group, `make_logger` (`loggers`) builds the tracker and
`records` turns configs and metrics tables into what the apps log. Usage: docs/tracking.md.
"""

from ahc.tracking.config import LOGGER_KINDS, LoggerConfig, build_logger_config, logger_preset
from ahc.tracking.loggers import close_logger, make_logger, require, run_name
from ahc.tracking.records import final_scalars, flat_params, log_hparams, log_once, log_scalars, table_scalars

__all__ = [
    "LOGGER_KINDS", "LoggerConfig", "build_logger_config", "close_logger", "final_scalars", "flat_params",
    "log_hparams", "log_once", "log_scalars", "logger_preset", "make_logger", "require", "run_name",
    "table_scalars",
]
