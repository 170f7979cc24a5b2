"""DDPG (Algorithm 1 of the paper), TD3 and SAC from TorchRL's losses: networks, targets, exploration,
optimisers."""

from __future__ import annotations

from dataclasses import dataclass

import torch
from tensordict.nn import TensorDictSequential
from torchrl.data import Bounded
from torchrl.modules import AdditiveGaussianModule, OrnsteinUhlenbeckProcessModule
from torchrl.objectives import DDPGLoss, SACLoss, SoftUpdate, TD3Loss

from ahc.agents.config import AgentConfig
from ahc.agents.networks import DeterministicPolicy, load_actor_weights, make_actor, make_critic, make_sac_actor
from ahc.envs.observation import ObservationLayout


@dataclass
class Agent:
    """What a training loop needs: the actor (TensorDictModule), the exploration policy, the loss
    (which holds the online and target networks), its target updater and the two optimisers."""

    config: AgentConfig
    actor: TensorDictSequential
    exploration: TensorDictSequential
    loss: torch.nn.Module
    target_updater: SoftUpdate
    actor_optim: torch.optim.Optimizer
    critic_optim: torch.optim.Optimizer
    u_max: float
    alpha_optim: torch.optim.Optimizer | None = None

    updates: int = 0

    def update(self, batch) -> dict[str, float]:
        """One gradient step of the critic (and of the actor: every step for DDPG, every
        ``policy_delay`` steps for TD3, none in the first ``actor_warmup`` updates), then the soft target
        update. The actor's loss uses detached critic parameters, so both losses backpropagate together
        before either optimiser steps."""
        losses = self.loss(batch)
        critic_loss = losses["loss_value"] if self.config.kind == "ddpg" else losses["loss_qvalue"]
        cadence = self.config.kind != "td3" or self.updates % self.config.policy_delay == 0
        actor_step = cadence and self.updates >= self.config.actor_warmup
        optims = [self.critic_optim, self.actor_optim] + ([self.alpha_optim] if self.alpha_optim else [])
        for optim in optims:
            optim.zero_grad(set_to_none=True)
        total = critic_loss + losses["loss_actor"] if actor_step else critic_loss
        if self.alpha_optim is not None:
            total = total + losses["loss_alpha"]
        total.backward()
        self.critic_optim.step()
        if self.alpha_optim is not None:
            self.alpha_optim.step()
        if actor_step:
            self.actor_optim.step()
        if cadence:
            self.target_updater.step()
        self.updates += 1
        return {k: float(v.detach()) for k, v in losses.items() if k.startswith("loss")}

    def policy(self) -> DeterministicPolicy:
        """A snapshot of the deterministic actor as a plain module obs (B, n_obs) -> u_p (B, 1)."""
        return DeterministicPolicy.from_actor(self.actor, self.u_max)


def make_agent(cfg: AgentConfig, u_max: float, batch_envs: int, device: str = "cpu",
               layout: ObservationLayout = ObservationLayout(), init_policy: torch.nn.Module | None = None,
               plant_keys: int = 0) -> Agent:
    """The agent of ``cfg`` for observations laid out as ``layout`` (the 4 measurements, a heave preview's,
    the drive's, frames of history); its actor (and target actor) start as ``init_policy`` if given (an
    exported deterministic policy, `load_actor_weights`); plant_keys: the keys the env's plants draw (the width
    of its ``plant``, which the critic takes with ``agent.critic_plant``). The Adam optimisers are fused (one kernel per
    step for all parameters: 20-25 % off an update on CPU)."""
    spec = Bounded(-u_max, u_max, shape=(1,))
    if cfg.kind == "sac":
        actor = make_sac_actor(u_max, cfg.obs_scale, hidden=cfg.actor_hidden, layout=layout, features=cfg.features,
                               bias=cfg.actor_bias, out_init=cfg.actor_out_init)
    else:
        actor = make_actor(u_max, cfg.obs_scale, hidden=cfg.actor_hidden, layout=layout, features=cfg.features,
                           bias=cfg.actor_bias, out_init=cfg.actor_out_init, skip=cfg.actor_skip)
    if init_policy is not None:
        if cfg.kind == "sac":
            raise ValueError("agent.init_policy starts a deterministic actor: agent.kind ddpg or td3, got 'sac'")
        load_actor_weights(actor, init_policy)
    if cfg.critic_plant and not plant_keys:
        raise ValueError("agent.critic_plant tells the critic each episode's drawn plant: it needs train_plant.kind "
                         "'random' with at least one range (e.g. train_plant=robust)")
    critic = make_critic(cfg.critic, u_max, cfg.obs_scale, layout, cfg.features,
                         context=plant_keys if cfg.critic_plant else 0)
    alpha_optim = None
    if cfg.kind == "sac":  # the actor samples its own exploration
        loss = SACLoss(actor, critic, num_qvalue_nets=2, delay_actor=False, delay_qvalue=True,
                       alpha_init=cfg.alpha_init, action_spec=spec)
        alpha_optim = torch.optim.Adam([loss.log_alpha], lr=cfg.alpha_lr, fused=True)
    elif cfg.kind == "ddpg":
        noise = OrnsteinUhlenbeckProcessModule(
            spec=spec, theta=cfg.ou_theta, sigma=cfg.ou_sigma, eps_init=1.0, eps_end=1.0, dt=1.0, safe=True,
        )
        loss = DDPGLoss(actor, critic, delay_actor=True, delay_value=True)
    else:
        noise = AdditiveGaussianModule(spec=spec, sigma_init=1.0, sigma_end=1.0, std=cfg.expl_sigma * u_max)
        loss = TD3Loss(
            actor, critic, action_spec=spec, policy_noise=cfg.policy_noise * u_max,
            noise_clip=cfg.noise_clip * u_max, delay_actor=True, delay_qvalue=True,
        )
    loss.make_value_estimator(gamma=cfg.gamma)
    exploration = actor if cfg.kind == "sac" else TensorDictSequential(actor, noise)
    critic_params = loss.value_network_params if cfg.kind == "ddpg" else loss.qvalue_network_params
    return Agent(
        cfg, actor, exploration, loss, SoftUpdate(loss, tau=cfg.tau),
        torch.optim.Adam(list(loss.actor_network_params.flatten_keys().values()), lr=cfg.actor_lr, fused=True),
        torch.optim.Adam(list(critic_params.flatten_keys().values()), lr=cfg.critic_lr, fused=True),
        float(u_max), alpha_optim,
    )
