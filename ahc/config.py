"""Build the simulator's typed objects from (Hydra/OmegaConf) config mappings, with clear errors."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any, TypeVar

from omegaconf import ListConfig

from ahc.config_keys import is_number, refuse_unknown, to_dict
from ahc.controllers import CONTROLLERS, LinearLaw
from ahc.controllers.mpc import MPCConfig, ModelPredictiveController
from ahc.envs.heave_env import EnvConfig
from ahc.evaluation.harness import Scenario
from ahc.evaluation.traces import TraceSelection
from ahc.ocean.rao import load_rao
from ahc.ocean.ship_motion import CraneGeometry, WinchHeaveModel
from ahc.ocean.spectra import SeaState
from ahc.ocean.waves import WavesConfig
from ahc.optimal.oracle import OracleConfig
from ahc.prediction.autoregressive import ARConfig
from ahc.prediction.preview import PreviewConfig
from ahc.signals import BandLimitedSignal, FlatSpectrum, OffsetProfile
from ahc.winch import WinchParams

T = TypeVar("T")


def build(cls: type[T], node: Any, key: str) -> T:
    """cls(**node), refusing unknown keys with the allowed ones named."""
    values = to_dict(node)
    refuse_unknown(values, [f.name for f in dataclasses.fields(cls)], key)
    return cls(**values)


def build_seeds(node: Any, key: str) -> list[int]:
    """A non-empty list of integer seeds >= 0 from a list (or a single int) at config ``key``."""
    seeds = [node] if isinstance(node, int) else list(node)
    if not seeds or not all(isinstance(s, int) and s >= 0 for s in seeds):
        raise ValueError(f"{key} must be a non-empty list of integers >= 0, got {seeds!r}")
    return seeds


def build_headings(node: Any, key: str, default: float) -> list[float]:
    """Wave headings [deg] from a list (or one number) at config ``key``; null: [default]."""
    if node is None:
        return [float(default)]
    values = [node] if is_number(node) else list(node) if isinstance(node, (list, tuple, ListConfig)) else None
    if not values or not all(is_number(v) and math.isfinite(v) for v in values):
        raise ValueError(f"{key} must be null or a non-empty list of finite headings [deg], got {node!r}")
    return [float(v) for v in values]


def build_sea_states(node: Mapping) -> dict[str, SeaState]:
    """{name: SeaState} from the ``sea_state`` group (name -> {hs, tp, [spectrum, gamma]})."""
    states = {}
    for name, params in to_dict(node).items():
        if not isinstance(params, Mapping):
            raise ValueError(f"sea_state.{name} must be a mapping with keys hs, tp; got {params!r}")
        states[name] = build(SeaState, {**params, "name": name}, f"sea_state.{name}")
    if not states:
        raise ValueError("sea_state is empty: give at least one sea state")
    return states


def build_waves(node: Mapping) -> WavesConfig:
    """The ``waves`` group (`WavesConfig`): each key checked, the offending one named."""
    return build(WavesConfig, node, "waves")


def build_heave_model(sea_state: SeaState, ship: Mapping, waves: Mapping) -> WinchHeaveModel:
    """The winch-heave model of one sea state from the ``ship`` and ``waves`` groups."""
    ship = to_dict(ship)
    refuse_unknown(ship, ("rao", "heading_deg", "crane"), "ship")
    crane = build(CraneGeometry, ship.get("crane", {}), "ship.crane")
    return WinchHeaveModel(
        sea_state, load_rao(ship.get("rao", "kcs")), float(ship.get("heading_deg", 135.0)), crane,
        **build_waves(waves).synthesis(),
    )


def build_winch(node: Mapping) -> WinchParams:
    return build(WinchParams, node, "winch")


def build_env_config(node: Mapping) -> EnvConfig:
    return build(EnvConfig, node, "env")


SIGNAL_KINDS = ("none", "band_limited")


def _build_signal(node: Mapping, dt: float, key: str, channels: int) -> BandLimitedSignal | None:
    values = to_dict(node)
    kind = values.pop("kind", None)
    if kind not in SIGNAL_KINDS:
        raise ValueError(f"{key}.kind must be one of {SIGNAL_KINDS}, got {kind!r}")
    if kind == "none":
        return None
    return BandLimitedSignal(build(FlatSpectrum, values, key), dt, channels=channels, name=key)


def build_noise(node: Mapping, dt: float) -> BandLimitedSignal | None:
    """Measurement noise on (z_w, zdot_w) from the ``noise`` group, or None."""
    return _build_signal(node, dt, "noise", channels=2)


def build_disturbance(node: Mapping, dt: float) -> BandLimitedSignal | None:
    """External disturbance acceleration on zdot_w from the ``disturbance`` group, or None."""
    return _build_signal(node, dt, "disturbance", channels=1)


#: Keys of every ``controller`` that are not the law's tuning: how the evaluation runs it (`build_runner`).
RUNNER_KEYS = ("latency_compensation",)


def build_controller(node: Mapping, winch: WinchParams) -> LinearLaw:
    """The law of the ``controller`` group: ``kind`` (one of `CONTROLLERS`) and its tuning keys."""
    values = {k: v for k, v in to_dict(node).items() if k not in RUNNER_KEYS}
    kind = values.pop("kind", None)
    if kind not in CONTROLLERS:
        raise ValueError(f"controller.kind must be one of {list(CONTROLLERS)}, got {kind!r}")
    config_cls, make = CONTROLLERS[kind]
    return make(build(config_cls, values, "controller"), winch)


def base_law_spec(kind: str, dt: float, u_max: float) -> dict:
    """The ``controller``-group mapping of a residual policy's base law (``agent.base``): the law's default
    tuning at the policy's control step dt [s] and bound u_max; `build_controller` builds it, policy.json keeps it."""
    if kind not in CONTROLLERS:
        raise ValueError(f"agent.base must be one of {list(CONTROLLERS)}, got {kind!r}")
    config = dataclasses.replace(CONTROLLERS[kind][0](), dt=float(dt), u_max=float(u_max))
    return {"kind": kind, **dataclasses.asdict(config)}


def build_mpc(node: Mapping, winch: WinchParams) -> ModelPredictiveController:
    """The MPC of ``controller=mpc``: `MPCConfig`'s keys, ``predictor`` a mapping of `ARConfig`'s."""
    values = {k: v for k, v in to_dict(node).items() if k not in RUNNER_KEYS}
    values.pop("kind", None)
    predictor = build(ARConfig, values.pop("predictor", None) or {}, "controller.predictor")
    return ModelPredictiveController(build(MPCConfig, {**values, "predictor": predictor}, "controller"), winch)


def build_preview(node: Mapping | None) -> PreviewConfig:
    """The observed heave preview of the ``preview`` group (`PreviewConfig`; ``predictor`` as `ARConfig`)."""
    values = to_dict(node or {})
    predictor = build(ARConfig, values.pop("predictor", None) or {}, "preview.predictor")
    return build(PreviewConfig, {**values, "predictor": predictor}, "preview")


def build_oracle(node: Mapping | None, dt: float, u_max: float, settle_s: float = 0.0) -> OracleConfig | None:
    """The bound of the ``oracle`` keys (``enabled`` and `OracleConfig`'s window, overlap, r_u; absent:
    the defaults) on the record grid dt [s] with the controller's u_max, scored from settle_s [s] on (as
    the controller), or None when disabled."""
    values = to_dict(node or {})
    enabled = values.pop("enabled", True)
    if not isinstance(enabled, bool):
        raise ValueError(f"oracle.enabled must be true or false, got {enabled!r}")
    refuse_unknown(values, ("window", "overlap", "r_u"), "oracle")
    if not enabled:
        return None
    return build(OracleConfig, {**values, "dt": dt, "u_max": u_max, "settle": settle_s}, "oracle")


def build_traces(node: Mapping | bool) -> TraceSelection:
    """What of the histories traces.rrd keeps (`TraceSelection`); ``traces=false`` (a bare bool) turns
    it off, as it did before the keys existed."""
    if isinstance(node, bool):
        return TraceSelection(enabled=node)
    return build(TraceSelection, node, "traces")


def build_scenario(node: Mapping) -> Scenario:
    """The case of the ``scenario`` group: ``name`` and ``reference`` (null or an offset profile)."""
    values = to_dict(node)
    refuse_unknown(values, ("name", "reference"), "scenario")
    if not isinstance(values.get("name"), str):
        raise ValueError(f"scenario.name must be a string, got {values.get('name')!r}")
    ref = values.get("reference")
    return Scenario(values["name"], None if ref is None else build(OffsetProfile, ref, "scenario.reference"))
