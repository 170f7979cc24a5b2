"""Benchmark: training speed of our DDPG (`ahc.agents.training.Trainer`) against Stable-Baselines3's DDPG.

    .venv/bin/python bench/train_speed.py [--minutes 3] [--seed 0] [--trainers ours,sb3] [--agent ddpg]
        [--settle-s 5] [--eval-every 30] [--threads 1] [agent.KEY=VALUE | train.KEY=VALUE ...]

Each trainer gets ``--minutes`` of training wall time (``--threads`` torch threads, default 1) on the
paper's moderate-sea training env (a pool of 16 x 3000 s histories, EnvConfig() defaults) with the paper's DDPG settings
(AgentConfig() defaults, one gradient update per env step, TrainConfig().init_random_frames = 800 uniform
random steps first); ours can take another entry of the ``agent`` config group instead (``--agent
ddpg_error``, the shipped policy's setting), SB3 always has the paper's. Every
``--eval-every`` s of training time the deterministic policy runs on the same held-out history
(moderate sea, seed 1000, 1000 s at dt 0.1 s: the moderate history of ``ahc-train``'s validation)
through `ahc.evaluation.harness.run_actor`; the clock is paused while it does, so all times below
are training time. The budget is checked between collector batches (ours: 800 env steps and 800
updates) and after every env step (SB3), so ours can overrun it by one batch.

Ours: ahc-train's ``train`` keys (8 envs stepped together, 800 steps per batch, then 800 updates) with
its own evaluations and checkpoints disabled. SB3 (if installed): ``GymHeaveEnv.paper_moderate(seed)``,
one env, one update after every env step (train_freq 1, gradient_steps 1, learning_starts = the default
init_random_frames, 800, whatever overrides ours gets).
Where the two differ:
- learning rate: SB3 has one for actor and critic: 1e-3 (ours: actor 1e-3, critic 2e-3);
- critic: ours is the paper's two-branch net (obs -> 64, action/u_max -> 32, concatenated -> 512 -> Q,
  ReLU); SB3's critic is one MLP on [obs, action/u_max] (its actions are stored in [-1, 1]).
  ``--sb3-qf 96,512`` (default) is the closest: a dense 5 -> 96 first layer of which ours is the
  block-diagonal special case, then 512, with the same compute per update; the literal
  ``--sb3-qf 64,32,512`` chains 64 and 32 in series (a 32-unit bottleneck ours lacks) at ~40 % of
  the critic's multiply-adds;
- OU noise: ours adds theta 0.15, sigma 0.0005, dt 1 in u_p units; SB3 adds its noise to the action
  scaled to [-1, 1], so it gets sigma 0.0005 / u_max with dt 1 (SB3's default dt is 0.01): the same
  process. Both restart it with each episode;
- data: ours collects 800 steps from 8 winches between update blocks; SB3 alternates 1 step, 1 update.
Both bootstrap through truncation (episodes only truncate) and use the MSE critic loss.

Scores leave out the first ``--settle-s`` = 5 s (the start-up from rest, as ``ahc-train``'s
``settle_s``). The optimal bound of the held-out history (`ahc.optimal.oracle`, what any controller
can at most reach) is printed first: 100.00 % from 5 s on (98.28 % with ``--settle-s 0``: over
the whole 1000 s the start-up from rest weighs). Trailing Hydra overrides change our agent and
trainer (``agent.tau=0.002 train.utd_ratio=0.5``). Prints per trainer the held-out
compensation over training time, then a summary (training wall time, env steps, gradient updates,
updates/s, minutes to reach 98.5 %). Last line:
``minutes_to_98_5=<minutes or nan>`` for our trainer (absent when ours is not run).
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time

import numpy as np
import torch

from ahc.agents import AgentConfig, make_agent
from ahc.agents.training import TrainConfig, Trainer
from ahc.config import build_heave_model
from ahc.apps.train import training_pool
from ahc.envs import EnvConfig
from ahc.evaluation.harness import (Exogenous, Scenario, exogenous, metrics_table, oracle_table, run_actor, signals,
                                    synthetic_heave)
from ahc.optimal.oracle import OracleConfig
from ahc.prediction.preview import PreviewConfig
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.winch import WinchParams

TARGET_PCT = 98.5
NEVER = 10**12  # frames: Trainer's own evaluations and checkpoints never fall due


def held_out(seed: int = 1000, duration: float = 1000.0, dt: float = 0.1) -> Exogenous:
    """The moderate history of ahc-train's validation (the seeds depend on the sea's index among the four)."""
    models = {name: build_heave_model(sea, {}, {}) for name, sea in PAPER_SEA_STATES.items()}
    seas, seeds, z, zdot = synthetic_heave(models, [seed], duration, dt, dt)
    i = seas.index("moderate")
    return exogenous(seas[i:i + 1], seeds[i:i + 1], z[i:i + 1], zdot[i:i + 1], dt, dt)


def compensation_pct(actor: torch.nn.Module, exo: Exogenous, env_cfg: EnvConfig, settle_s: float) -> float:
    """Held-out compensation [%] from settle_s [s] on of a module observation (B, 4) -> u_p (B, 1)."""
    winch = WinchParams()
    rollout = run_actor(actor, exo, winch, env_cfg.n_substeps, env_cfg.u_max)
    table = metrics_table(exo, signals(exo, rollout), "bench", Scenario(), winch, env_cfg.u_max, settle_s)
    return float(table["compensation_pct"].iloc[0])


class Clock:
    """Training wall time [s] with the evaluations taken out; evaluates every ``every`` s and at the end.

    actor(): the current deterministic policy as a module; counters(): (env steps, gradient updates).
    ``rows``: (training s, env steps, updates, held-out compensation %).
    """

    def __init__(self, budget_s, every_s, exo, env_cfg, actor, counters, settle_s):
        self.budget_s, self.every_s, self.exo, self.env_cfg, self.settle_s = budget_s, every_s, exo, env_cfg, settle_s
        self.actor, self.counters = actor, counters
        self.rows, self.eval_s, self.last, self.t0 = [], 0.0, 0.0, None

    def start(self) -> None:
        self.t0 = time.perf_counter()

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0 - self.eval_s

    def tick(self) -> bool:
        """Evaluate if due; True once the budget is spent (after a final evaluation)."""
        t = self.elapsed()
        done = t >= self.budget_s
        if done or t - self.last >= self.every_s:
            e0 = time.perf_counter()
            pct = compensation_pct(self.actor(), self.exo, self.env_cfg, self.settle_s)
            self.eval_s += time.perf_counter() - e0
            self.rows.append((t, *self.counters(), pct))
            self.last = t
        return done


class _BudgetSpent(Exception):
    pass


class _ClockHook:
    """Stands in for the Trainer's checkpointer, whose ``save`` the loop calls after every batch's updates:
    ticks the clock, stops the run once the budget is spent, and saves nothing."""

    def __init__(self, inner, clock: Clock):
        self.inner, self.clock = inner, clock

    def restore(self):
        return self.inner.restore()

    def save(self, frames: int, force: bool = False):
        if self.clock.tick():
            raise _BudgetSpent
        return None


def our_configs(name: str, overrides: list[str] = ()) -> tuple[AgentConfig, TrainConfig]:
    """The ``agent`` config group's entry ``name`` (conf/agent/<name>.yaml) and ahc-train's ``train``
    keys, with Hydra overrides of either (``agent.tau=0.002``, ``train.utd_ratio=0.5``); the Trainer's
    own evaluations and checkpoints never fall due."""
    from hydra import compose, initialize_config_module

    from ahc.apps.train import build_agent_config
    from ahc.config import build, to_dict

    unknown = [o for o in overrides if not o.startswith(("agent.", "train."))]
    if unknown:
        raise SystemExit(f"train_speed.py: overrides must set agent.* or train.* keys, got {unknown}")
    with initialize_config_module(config_module="ahc.conf", version_base="1.3"):
        cfg = compose(config_name="train", overrides=[f"agent={name}", *overrides])
    never = {"total_frames": NEVER, "eval_every": NEVER, "checkpoint_every": NEVER}
    return build_agent_config(cfg.agent), build(TrainConfig, {**to_dict(cfg.train), **never}, "train")


def train_ours(args, exo: Exogenous) -> Clock:
    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    (agent_cfg, cfg), env_cfg = our_configs(args.agent, args.overrides), EnvConfig()
    agent = make_agent(agent_cfg, env_cfg.u_max, cfg.envs)
    with tempfile.TemporaryDirectory() as out:
        pool = training_pool(build_heave_model(PAPER_SEA_STATES[cfg.sea_state], {}, {}), cfg, env_cfg.dt, args.seed,
                             PreviewConfig())  # ahc-train's own pool (train.pool_* keys included)
        trainer = Trainer(agent, cfg, env_cfg, WinchParams(), pool, exo, out, args.seed)
        clock = Clock(args.minutes * 60, args.eval_every, exo, env_cfg, agent.policy,
                      lambda: (trainer.state.frames, trainer.state.updates), args.settle_s)
        trainer.checkpointer = _ClockHook(trainer.checkpointer, clock)
        clock.start()
        try:
            trainer.run({}, progress=False)
        except _BudgetSpent:
            pass
    return clock


class _SB3Actor(torch.nn.Module):
    """SB3's deterministic actor (tanh output in [-1, 1]) as observation (B, 4) -> u_p (B, 1)."""

    def __init__(self, actor: torch.nn.Module, u_max: float):
        super().__init__()
        self.actor, self.u_max = actor, float(u_max)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.u_max * self.actor(obs)


def train_sb3(args, exo: Exogenous) -> Clock:
    from stable_baselines3 import DDPG
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.noise import OrnsteinUhlenbeckActionNoise

    from ahc.envs.gymnasium_env import GymHeaveEnv

    agent_cfg, env_cfg, cfg = AgentConfig(), EnvConfig(), TrainConfig()
    env = GymHeaveEnv.paper_moderate(args.seed, cfg.pool_records, cfg.pool_duration)
    u_max = env.env.config.u_max
    noise = OrnsteinUhlenbeckActionNoise(np.zeros(1), np.full(1, agent_cfg.ou_sigma / u_max),
                                         theta=agent_cfg.ou_theta, dt=1.0)
    model = DDPG(
        "MlpPolicy", env, learning_rate=agent_cfg.actor_lr, buffer_size=agent_cfg.buffer_size,
        learning_starts=cfg.init_random_frames, batch_size=agent_cfg.batch_size, tau=agent_cfg.tau,
        gamma=agent_cfg.gamma, train_freq=1, gradient_steps=1, action_noise=noise,
        policy_kwargs=dict(net_arch=dict(pi=[256, 256], qf=args.sb3_qf)), seed=args.seed, device="cpu",
    )
    clock = Clock(args.minutes * 60, args.eval_every, exo, env_cfg,
                  lambda: _SB3Actor(model.policy.actor, u_max), lambda: (model.num_timesteps, model._n_updates),
                  args.settle_s)

    class Tick(BaseCallback):
        def _on_step(self) -> bool:
            return not clock.tick()

    clock.start()
    model.learn(total_timesteps=NEVER, callback=Tick())
    return clock


def minutes_to_target(clock: Clock) -> float:
    return next((t / 60 for t, _, _, pct in clock.rows if pct >= TARGET_PCT), math.nan)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--minutes", type=float, default=3.0, help="training wall time per trainer [min]")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-every", type=float, default=30.0, help="training time between evaluations [s]")
    parser.add_argument("--trainers", default="ours,sb3", help="comma-separated: ours, sb3")
    parser.add_argument("--threads", type=int, default=1, help="torch threads of both trainers (this CPU: 2 cores)")
    parser.add_argument("--agent", default="ddpg", help="our agent: an entry of conf/agent (ddpg: the paper's)")
    parser.add_argument("overrides", nargs="*",
                        help="Hydra overrides of our agent and trainer, e.g. agent.tau=0.002 train.utd_ratio=0.5")
    parser.add_argument("--settle-s", type=float, default=5.0,
                        help="start-up [s] left out of the held-out score (ahc-train's settle_s; 0: the whole history)")
    parser.add_argument("--sb3-qf", default="96,512", type=lambda s: [int(v) for v in s.split(",")],
                        help="SB3 critic hidden layers (see the module docstring)")
    args = parser.parse_args()
    if args.threads < 1:
        raise SystemExit(f"train_speed.py: --threads must be >= 1, got {args.threads}")
    torch.set_num_threads(args.threads)
    trainers = [t.strip() for t in args.trainers.split(",")]
    if "sb3" in trainers:
        try:
            import stable_baselines3  # noqa: F401
        except ImportError:
            print("stable_baselines3 is not installed: SB3 skipped")
            trainers.remove("sb3")
    exo = held_out()
    bound = float(oracle_table(exo, OracleConfig(dt=exo.dt, settle=args.settle_s), WinchParams())["oracle_pct"].iloc[0])
    print(f"held-out moderate history: optimal bound {bound:.3f} %")
    names = {"ours": f"ahc Trainer ({args.agent})", "sb3": f"SB3 DDPG (qf={args.sb3_qf})"}
    results = {}
    for name in ("ours", "sb3"):
        if name not in trainers:
            continue
        clock = (train_ours if name == "ours" else train_sb3)(args, exo)
        results[name] = clock
        print(f"\n{names[name]}: held-out moderate compensation over training time")
        print(f"{'train_min':>9} {'env_steps':>9} {'updates':>8} {'comp_pct':>8}")
        for t, steps, updates, pct in clock.rows:
            print(f"{t / 60:9.2f} {steps:9d} {updates:8d} {pct:8.3f}")
    print(f"\nsummary (torch threads {args.threads}, {args.minutes} min per trainer, seed {args.seed})")
    print(f"{'trainer':<28} {'train_s':>7} {'eval_s':>6} {'env_steps':>9} {'updates':>8} {'updates/s':>9} "
          f"{'steps/s':>8} {'final_pct':>9} {'best_pct':>8} {'min_to_98.5':>11}")
    for name, clock in results.items():
        t, steps, updates, pct = clock.rows[-1]
        best = max(r[3] for r in clock.rows)
        print(f"{names[name]:<28} {t:7.1f} {clock.eval_s:6.1f} {steps:9d} {updates:8d} {updates / t:9.1f} "
              f"{steps / t:8.1f} {pct:9.3f} {best:8.3f} {minutes_to_target(clock):11.2f}")
    if "ours" in results:
        print(f"minutes_to_98_5={minutes_to_target(results['ours']):.2f}")


if __name__ == "__main__":
    main()
