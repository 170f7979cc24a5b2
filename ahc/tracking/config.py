"""The ``logger`` group (conf/logger/*.yaml) as a typed, validated `LoggerConfig`."""

from __future__ import annotations

from dataclasses import dataclass
from importlib.resources import files
from typing import Any

from omegaconf import OmegaConf

from ahc.config_keys import refuse_unknown, to_dict

LOGGER_KINDS = ("csv", "tensorboard", "mlflow", "wandb", "none")
_COMMON = ("kind", "exp_name", "dir", "log_hparams", "log_final")
#: The keys each kind takes (a key of another kind is refused).
LOGGER_KEYS = {
    "csv": _COMMON, "tensorboard": _COMMON, "mlflow": (*_COMMON, "tracking_uri"),
    "wandb": (*_COMMON, "project", "offline"), "none": ("kind",),
}


@dataclass(frozen=True)
class LoggerConfig:
    """kind: one of `LOGGER_KINDS`; exp_name: csv/tensorboard: a subfolder of dir (null: none), mlflow: the
    experiment (null: the app's name), wandb: the run name (null: the run directory's); dir: where the
    files go, relative to the run directory (or absolute); tracking_uri: mlflow's store (null:
    file:<run>/<dir>); project, offline: wandb's; log_hparams: log the resolved config; log_final: log
    ahc-train's final metrics. The defaults are ahc-train's before the group: CSV in <run>/logs."""

    kind: str = "csv"
    exp_name: str | None = "logs"
    dir: str = "."
    tracking_uri: str | None = None
    project: str | None = None
    offline: bool = True
    log_hparams: bool = False
    log_final: bool = False

    def __post_init__(self) -> None:
        if self.kind not in LOGGER_KINDS:
            raise ValueError(f"logger.kind must be one of {list(LOGGER_KINDS)}, got {self.kind!r}")
        if isinstance(self.exp_name, (int, float)) and not isinstance(self.exp_name, bool):
            object.__setattr__(self, "exp_name", str(self.exp_name))  # logger.exp_name=2024 parses as an int
        for key in ("exp_name", "tracking_uri", "project"):
            v = getattr(self, key)
            if v is not None and not isinstance(v, str):
                raise ValueError(f"logger.{key} must be a string or null, got {v!r}")
        if not (isinstance(self.dir, str) and self.dir):
            raise ValueError(f"logger.dir must be a non-empty path, got {self.dir!r}")
        if self.tracking_uri == "":
            raise ValueError("logger.tracking_uri must be a URI (e.g. file:/abs/mlruns) or null")
        for key in ("offline", "log_hparams", "log_final"):
            if not isinstance(getattr(self, key), bool):
                raise ValueError(f"logger.{key} must be true or false, got {getattr(self, key)!r}")


def build_logger_config(node: Any, default: str = "csv") -> LoggerConfig:
    """The `LoggerConfig` of a ``logger`` mapping, refusing an unknown kind and keys the kind does not
    take; None (a config saved before the group): the preset of ``default``."""
    values = to_dict(node) if node is not None else logger_preset(default)
    kind = values.get("kind")
    if kind not in LOGGER_KINDS:
        raise ValueError(f"logger.kind must be one of {list(LOGGER_KINDS)}, got {kind!r}")
    refuse_unknown(values, LOGGER_KEYS[kind], "logger")
    return LoggerConfig(**values)


def logger_preset(kind: str, overrides: list[str] = ()) -> dict:
    """conf/logger/<kind>.yaml (the values ``logger=<kind>`` composes) with ``key=value`` overrides."""
    if kind not in LOGGER_KINDS:
        raise ValueError(f"logger.kind must be one of {list(LOGGER_KINDS)}, got {kind!r}")
    preset = OmegaConf.create((files("ahc.conf") / "logger" / f"{kind}.yaml").read_text())
    bad = [o for o in overrides if "=" not in o]
    if bad:
        raise ValueError(f"logger options must be KEY=VALUE, got {bad}")
    return to_dict(OmegaConf.merge(preset, OmegaConf.from_dotlist(list(overrides))))
