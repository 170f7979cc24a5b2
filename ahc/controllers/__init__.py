"""Classical controllers (paper eqs. 27-28 and the authors' comparative study), as `LinearLaw`s.

Each has a tuning config (a dataclass) and a builder; `CONTROLLERS` maps the config group's
``kind`` to both. `controller_policy` turns any law into a TorchRL policy over the env's keys.
"""

from ahc.controllers.feedforward import FeedforwardConfig, feedforward_law
from ahc.controllers.law import MEASUREMENTS, LinearLaw
from ahc.controllers.lqi import LQIConfig, lqi_law
from ahc.controllers.pd import PDConfig, pd_law
from ahc.controllers.policy import LinearLawModule, controller_policy, controller_primer
from ahc.controllers.sliding_mode import SlidingModeConfig, sliding_mode_law

#: kind -> (tuning config class, builder(config, winch params) -> LinearLaw)
CONTROLLERS = {
    "pd": (PDConfig, lambda cfg, winch: pd_law(cfg)),
    "feedforward": (FeedforwardConfig, feedforward_law),
    "lqi": (LQIConfig, lqi_law),
    "sliding_mode": (SlidingModeConfig, sliding_mode_law),
}

__all__ = [
    "CONTROLLERS",
    "MEASUREMENTS",
    "FeedforwardConfig",
    "LQIConfig",
    "LinearLaw",
    "LinearLawModule",
    "PDConfig",
    "SlidingModeConfig",
    "controller_policy",
    "controller_primer",
    "feedforward_law",
    "lqi_law",
    "pd_law",
    "sliding_mode_law",
]
