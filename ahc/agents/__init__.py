"""RL agents composed from TorchRL modules: the paper's DDPG (section 4) and TD3, their training loop
(`training.Trainer`) and the exported policies (`export`)."""

from ahc.agents.config import AGENTS, AgentConfig
from ahc.agents.export import export_policy, load_policy
from ahc.agents.networks import CRITICS, DeterministicPolicy, make_actor, make_critic
from ahc.agents.off_policy import Agent, make_agent

__all__ = [
    "AGENTS",
    "CRITICS",
    "Agent",
    "AgentConfig",
    "DeterministicPolicy",
    "export_policy",
    "load_policy",
    "make_actor",
    "make_agent",
    "make_critic",
]
