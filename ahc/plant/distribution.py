"""The plants of robust training (the ``train_plant`` group): each training episode draws its winch and
delays from ranges of the same keys the evaluation's ``plant``, ``sensor`` and ``actuator`` groups take.

``kind: fixed`` trains on the design model with the sensor and actuator groups as they are. ``kind: random``
draws, for every env at every reset, each key of ``ranges`` from its [lo, hi]: a Table 2 key [SI units]
log-uniformly when lo > 0 (payload, bulk modulus and time constants are scales), else uniformly (leakage);
``sensor_latency_s`` and ``actuator_latency_s`` [s] uniformly, rounded to the plant sub-step;
``sensor_scale`` [-] uniformly. A key left out keeps the design model's (or the group's) value.
``design_share`` (0 by default) is the probability that an episode runs the design model with the sensor
and actuator groups as they are instead of a draw (validation plants always draw).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import torch

from ahc.config_keys import is_number, refuse_unknown, to_dict
from ahc.plant.actuator import ActuatorConfig
from ahc.plant.plant import PLANT_KEYS
from ahc.sensor import SensorConfig
from ahc.winch import WinchParams
from ahc.winch.params import check_param

DISTRIBUTION_KINDS = ("fixed", "random")
DELAY_KEYS = ("sensor_latency_s", "actuator_latency_s")
#: What can be drawn: the Table 2 keys but x_p_max (the observation's drive signals are scaled by the
#: design model's), the two delays and the sensor's scale.
RANDOM_KEYS = tuple(k for k in PLANT_KEYS if k != "x_p_max") + DELAY_KEYS + ("sensor_scale",)


@dataclass(frozen=True)
class PlantDraw:
    """One env's episode: its winch, its sensor (latency and scale) and its drive delay [sub-steps]."""

    params: WinchParams
    sensor: SensorConfig
    drive_delay: int


@dataclass(frozen=True)
class PlantDistribution:
    """kind: ``fixed`` or ``random``; ranges: {key: (lo, hi)}; design_share [-]: the share of episodes on the
    design model (see the module)."""

    kind: str = "fixed"
    ranges: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    design_share: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in DISTRIBUTION_KINDS:
            raise ValueError(f"train_plant.kind must be one of {DISTRIBUTION_KINDS}, got {self.kind!r}")
        if self.kind == "fixed" and self.ranges:
            raise ValueError(f"train_plant.kind = 'fixed' draws nothing: drop {sorted(self.ranges)} or use 'random'")
        share = self.design_share
        if not (is_number(share) and math.isfinite(share) and 0 <= share < 1):
            raise ValueError(f"train_plant.design_share must be a number in [0, 1), got {share!r}")
        if self.kind == "fixed" and share:
            raise ValueError("train_plant.design_share needs kind 'random' (kind 'fixed' runs the design model always)")
        object.__setattr__(self, "design_share", float(share))
        refuse_unknown(dict(self.ranges), RANDOM_KEYS, "train_plant")
        clean = {}
        for key, value in self.ranges.items():
            pair = list(value) if isinstance(value, (list, tuple)) else None
            if not (pair and len(pair) == 2 and all(is_number(v) and math.isfinite(v) for v in pair)
                    and pair[0] <= pair[1]):
                raise ValueError(f"train_plant.{key} must be [lo, hi] with lo <= hi, got {value!r}")
            for v in pair:
                if key in PLANT_KEYS:
                    check_param(key, v, "train_plant")
                elif v < 0 or (key == "sensor_scale" and v <= 0):
                    raise ValueError(f"train_plant.{key} must be {'> 0' if key == 'sensor_scale' else '>= 0 s'}, "
                                     f"got {value!r}")
            clean[key] = (float(pair[0]), float(pair[1]))
        object.__setattr__(self, "ranges", clean)

    def draw(self, n: int, design: WinchParams, sensor: SensorConfig, actuator: ActuatorConfig, substep_s: float,
             generator: torch.Generator, stratified: bool = False) -> list[PlantDraw]:
        """n episodes' plants; substep_s [s]: the plant sub-step the delays are rounded to; stratified: a Latin
        hypercube (each key's n draws one in each of n equal strata of its range, the strata shuffled per key),
        so that a few validation plants cover every range, and never the design model by ``design_share``."""
        u = torch.rand(n, len(self.ranges), generator=generator, dtype=torch.float64)
        if stratified:
            strata = torch.stack([torch.randperm(n, generator=generator) for _ in self.ranges], dim=1)
            u = (strata + u) / n
        # drawn only with a share, so that the draws without one are those of the runs before the key
        on_design = (torch.rand(n, generator=generator, dtype=torch.float64) < self.design_share).tolist() \
            if self.design_share and not stratified else [False] * n
        draws = []
        for i in range(n):
            values = {}  # on the design model none is drawn: every key keeps the design model's or group's value
            for j, (key, (lo, hi)) in enumerate(() if on_design[i] else self.ranges.items()):
                log = key in PLANT_KEYS and lo > 0
                v = math.exp(math.log(lo) + (math.log(hi) - math.log(lo)) * u[i, j].item()) if log \
                    else lo + (hi - lo) * u[i, j].item()
                values[key] = _on_substeps(key, v, substep_s)
            draws.append(_plant_draw(values, design, sensor, actuator, substep_s))
        return draws

    def range_ends(self, design: WinchParams, sensor: SensorConfig, actuator: ActuatorConfig,
                   substep_s: float) -> list[tuple[str, PlantDraw]]:
        """Each drawn key at the lo and at the hi end of its range, one key at a time (every other key at the
        design model's or group's value), named ``<key>_lo`` / ``<key>_hi``; an end that is the design model's
        own value is left out. The corners a Latin hypercube of a few plants rarely reaches: validation
        plants that guard each range's ends (the delays rounded to the plant sub-step, as drawn)."""
        base = {"sensor_latency_s": sensor.latency_s, "actuator_latency_s": actuator.latency_s,
                "sensor_scale": sensor.scale}
        ends = []
        for key, pair in self.ranges.items():
            for side, v in zip(("lo", "hi"), pair):
                v = _on_substeps(key, v, substep_s)
                if math.isclose(v, getattr(design, key) if key in PLANT_KEYS else base[key], rel_tol=1e-12,
                                abs_tol=1e-15) or (side == "hi" and pair[0] == pair[1]):
                    continue
                ends.append((f"{key}_{side}", _plant_draw({key: v}, design, sensor, actuator, substep_s)))
        return ends

    def context(self, draw: PlantDraw, substep_s: float) -> list[float]:
        """An episode's drawn values, one per key of ``ranges`` in order, each mapped onto [-1, 1] over its range
        as it is drawn (log-spaced for a log-uniform key; 0 for a range of one value; a design-model episode's
        values can lie outside): what a privileged critic is told of the plant (``agent.critic_plant``)."""
        out = []
        for key, (lo, hi) in self.ranges.items():
            v = getattr(draw.params, key) if key in PLANT_KEYS else {
                "sensor_latency_s": draw.sensor.latency_s, "sensor_scale": draw.sensor.scale,
                "actuator_latency_s": draw.drive_delay * substep_s}[key]
            if key in PLANT_KEYS and lo > 0:
                v, lo, hi = math.log(v), math.log(lo), math.log(hi)
            out.append(0.0 if hi == lo else 2 * (v - lo) / (hi - lo) - 1)
        return out

    @property
    def max_drive_delay_s(self) -> float | None:
        """The longest drive delay it can draw [s] (None: the actuator group's)."""
        return self.ranges["actuator_latency_s"][1] if "actuator_latency_s" in self.ranges else None


def _on_substeps(key: str, value: float, substep_s: float) -> float:
    """A delay [s] rounded to whole plant sub-steps; any other key's value as it is."""
    return round(value / substep_s) * substep_s if key in DELAY_KEYS else value


def _plant_draw(values: Mapping[str, float], design: WinchParams, sensor: SensorConfig, actuator: ActuatorConfig,
                substep_s: float) -> PlantDraw:
    """The episode of ``values`` ({key: value}, delays on sub-steps): every key it lacks at the design model's or
    the sensor / actuator group's value."""
    params = replace(design, **{k: v for k, v in values.items() if k in PLANT_KEYS})
    seen = replace(sensor, latency_s=values.get("sensor_latency_s", sensor.latency_s),
                   scale=values.get("sensor_scale", sensor.scale))
    return PlantDraw(params, seen, round(values.get("actuator_latency_s", actuator.latency_s) / substep_s))


def build_plant_distribution(node: Mapping | Any) -> PlantDistribution:
    """The ``train_plant`` group: ``kind`` and, for ``random``, a [lo, hi] per key to draw."""
    values = to_dict(node or {})
    kind, share = values.pop("kind", "fixed"), values.pop("design_share", 0.0)
    return PlantDistribution(kind, {k: v for k, v in values.items() if v is not None}, share)
