"""Agent settings (the ``agent`` config group). Defaults: DDPG as in the paper's section 4."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ahc.config_keys import check_count
from ahc.envs.observation import HISTORY_INPUTS

AGENTS = ("ddpg", "td3", "sac")
#: the networks' input features: the observation as it is, or its first two entries replaced by the
#: compensated motion and its rate, [z_w + z_winch, zdot_w + zdot_winch, z_winch, zdot_winch, ...]
FEATURES = ("paper", "error")
#: the classical laws a residual policy can correct (``agent.base``; `ahc.envs.base_law`), at their
#: controller group's default tuning, designed on the design winch
BASE_LAWS = ("pd", "feedforward", "lqi", "sliding_mode")


@dataclass(frozen=True)
class AgentConfig:
    """kind: ddpg | td3 | sac; critic: paper | paper_code (networks.CRITICS); actor_lr, critic_lr (Adam);
    tau: soft target update rate; gamma: discount; batch_size; buffer_size (replay, transitions);
    ou_theta, ou_sigma: Ornstein-Uhlenbeck exploration noise on u_p (DDPG; TD3 uses Gaussian
    noise of std ``expl_sigma``); features: one of FEATURES (a fixed linear map of the observation
    in front of the networks); obs_scale: divide the 4 features by these numbers (1 = none);
    actor_bias: false drops the actor's biases, so (before its tanh) the policy is positively
    homogeneous, u(s obs) = s u(obs) for s > 0, as the linear winch's ideal unsaturated law is:
    what it learns in one sea scales to calmer and rougher ones (docs/training.md);
    actor_out_init: the actor's output layer starts uniform in +-this (DDPG's 3e-3, Lillicrap et al.
    2016), so that the tanh starts unsaturated; null: PyTorch's default initialisation; actor_hidden: the
    actor's hidden layer widths (the paper: 256, 256); actor_skip: a bias-free linear path from the features
    to the tanh's input beside the MLP, starting at zero (DDPG and TD3): the MPC's unconstrained law is linear
    in the state and the preview, so an imitating actor fits it there exactly (docs/training.md);
    history: the networks see the last ``history`` observation frames (TorchRL's ``CatFrames``;
    1 = the current one only, the paper); history_inputs: all | heave | rope, what the older frames carry to the
    networks (heave: the MRU's heave and rate only; rope: the rope's motion only: `ahc.envs.observation`);
    policy_noise, noise_clip, policy_delay: TD3's target smoothing and delayed actor updates;
    alpha_init, alpha_lr: SAC's initial entropy coefficient and its learning rate (target entropy -1);
    base: null, or one of BASE_LAWS: the actor learns a residual on that law's command (DDPG and TD3);
    actor_warmup: gradient updates in which only the critic learns (the actor as initialised, e.g. a
    residual ~ 0: the critic first learns the base law's value before the actor follows its gradient);
    init_policy: null, or a policy folder (``builtin:<name>`` or a path, as ``controller.path``) whose
    actor the training starts from (fine-tuning; its observation layout, step and bound must be this run's);
    critic_plant: the critic also takes each episode's drawn plant (the env's ``plant``: a privileged,
    asymmetric critic, Pinto et al., RSS 2018), the actor still only its observation (DDPG, whose loss passes
    the critic's own keys to its actor loss, as TorchRL 0.15's TD3 loss does not; ``train_plant.kind: random``)."""

    kind: str = "ddpg"
    critic: str = "paper"
    actor_lr: float = 1e-3
    critic_lr: float = 2e-3
    tau: float = 0.005
    gamma: float = 0.998
    batch_size: int = 128
    buffer_size: int = 50000
    ou_theta: float = 0.15
    ou_sigma: float = 0.0005
    expl_sigma: float = 0.1
    features: str = "paper"
    obs_scale: tuple = field(default=(1.0, 1.0, 1.0, 1.0))
    actor_bias: bool = True
    actor_out_init: float | None = None
    actor_hidden: tuple = field(default=(256, 256))
    actor_skip: bool = False
    history: int = 1
    history_inputs: str = "all"
    policy_noise: float = 0.2
    noise_clip: float = 0.5
    policy_delay: int = 2
    alpha_init: float = 1.0
    alpha_lr: float = 3e-4
    base: str | None = None
    actor_warmup: int = 0
    init_policy: str | None = None
    critic_plant: bool = False

    def __post_init__(self) -> None:
        if self.kind not in AGENTS:
            raise ValueError(f"agent.kind must be one of {list(AGENTS)}, got {self.kind!r}")
        if self.features not in FEATURES:
            raise ValueError(f"agent.features must be one of {list(FEATURES)}, got {self.features!r}")
        if self.init_policy is not None and not (isinstance(self.init_policy, str) and self.init_policy):
            raise ValueError(f"agent.init_policy must be null or a policy folder, got {self.init_policy!r}")
        if self.base is not None and self.base not in BASE_LAWS:
            raise ValueError(f"agent.base must be null or one of {list(BASE_LAWS)}, got {self.base!r}")
        if self.base is not None and self.kind == "sac":
            raise ValueError("agent.base (a residual on a classical law) needs a deterministic actor: "
                             f"agent.kind ddpg or td3, got {self.kind!r}")
        v = self.actor_out_init
        if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"agent.actor_out_init must be null or a finite number > 0, got {v!r}")
        for key in ("actor_bias", "actor_skip", "critic_plant"):
            if not isinstance(getattr(self, key), bool):
                raise ValueError(f"agent.{key} must be true or false, got {getattr(self, key)!r}")
        if self.critic_plant and self.kind != "ddpg":
            raise ValueError("agent.critic_plant (a critic told the drawn plant) is for agent.kind ddpg (TorchRL's "
                             f"{self.kind.upper()} loss leaves the critic's own keys out of its actor loss), got "
                             f"{self.kind!r}")
        if self.actor_skip and self.kind == "sac":
            raise ValueError("agent.actor_skip (a linear path beside the actor's MLP) needs a deterministic actor: "
                             f"agent.kind ddpg or td3, got {self.kind!r}")
        object.__setattr__(self, "obs_scale", tuple(float(v) for v in self.obs_scale))
        hidden = tuple(self.actor_hidden) if isinstance(self.actor_hidden, (list, tuple)) else ()
        if not hidden or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in hidden):
            raise ValueError(f"agent.actor_hidden must be a non-empty list of integers >= 1, got {self.actor_hidden!r}")
        object.__setattr__(self, "actor_hidden", hidden)
        for key in ("actor_lr", "critic_lr", "tau", "gamma", "ou_theta", "ou_sigma", "expl_sigma",
                    "policy_noise", "noise_clip", "alpha_init", "alpha_lr"):
            v = getattr(self, key)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"agent.{key} must be a finite number >= 0, got {v!r}")
        if not (0 < self.tau <= 1 and 0 < self.gamma < 1):
            raise ValueError(f"agent.tau must be in (0, 1] and agent.gamma in (0, 1), got {self.tau}, {self.gamma}")
        check_count(self.actor_warmup, "agent.actor_warmup", 0)
        if self.history_inputs not in HISTORY_INPUTS:
            raise ValueError(f"agent.history_inputs must be one of {list(HISTORY_INPUTS)}, got {self.history_inputs!r}")
        for key in ("batch_size", "buffer_size", "policy_delay", "history"):
            check_count(getattr(self, key), f"agent.{key}")
