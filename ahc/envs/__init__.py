"""The batched TorchRL environment and the histories it draws from."""

from ahc.envs.heave_env import EnvConfig, HeaveCompensationEnv
from ahc.envs.reward import compensation_reward, squared_reward
from ahc.envs.sources import RecordedHeave, RecordedSignal, SyntheticHeave

__all__ = [
    "EnvConfig",
    "HeaveCompensationEnv",
    "RecordedHeave",
    "RecordedSignal",
    "SyntheticHeave",
    "compensation_reward",
    "squared_reward",
]
