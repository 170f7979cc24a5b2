"""The plant: the winch the closed loop simulates, which may differ from the design model (``winch``).

The classical laws, the MPC and training use the design model; the evaluation simulates the plant and
solves the bound on it. A plant is the design model with any Table 2 key replaced by an absolute value in
SI units (``plant.m=5000``); ``plant=nominal`` replaces none, so it is the design model exactly.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ahc.config_keys import refuse_unknown, to_dict
from ahc.winch import WinchParams
from ahc.winch.params import check_param

#: The Table 2 keys a plant can set (WinchParams' fields).
PLANT_KEYS = tuple(f.name for f in dataclasses.fields(WinchParams))


@dataclass(frozen=True)
class PlantConfig:
    """name: the plant's label (metrics.csv ``plant``); overrides: {Table 2 key: value in SI units}."""

    name: str = "nominal"
    overrides: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"plant.name must be a non-empty string, got {self.name!r}")
        refuse_unknown(dict(self.overrides), PLANT_KEYS, "plant")
        for key, value in self.overrides.items():
            check_param(key, value, "plant")

    def params(self, design: WinchParams) -> WinchParams:
        """The plant's parameters: the design model's, with the overrides."""
        return dataclasses.replace(design, **self.overrides)


def build_plant(node: Mapping | Any) -> PlantConfig:
    """The ``plant`` group: ``name`` and the Table 2 keys, null meaning "as the design model"."""
    values = to_dict(node or {})
    name = values.pop("name", "nominal")
    refuse_unknown(values, PLANT_KEYS, "plant")
    return PlantConfig(name, {k: v for k, v in values.items() if v is not None})
