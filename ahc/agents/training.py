"""Off-policy training of DDPG, TD3 and SAC on the batched env: collection, replay, updates, held-out
evaluation, checkpoints and resume.

Per collector batch (``frames_per_batch`` transitions from ``envs`` winches stepped together, each
replaying a random window of a pool of training histories): extend the replay buffer, run
``utd_ratio`` gradient updates per collected transition, log the finished episodes (reward of eq. 26
and compensation %), and every ``eval_every`` transitions evaluate the deterministic policy on
held-out histories of every sea state (`ahc.evaluation.harness.run_actor`), keeping the best policy
by the compensation on ``select_on`` (with ``evaluate_start``, the actor as it starts, at frame 0, is the
first candidate). Checkpoints (`torchrl.checkpoint`) hold the networks and their targets, optimisers,
replay buffer, RNG states and counters, so ``resume`` continues a killed run to the same frame and
update counts. The env itself is re-seeded on resume (a new episode starts).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from torchrl.checkpoint import Checkpoint, GlobalRNGState, RunCheckpointer, StopOnSignal
from torchrl.collectors import Collector
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.envs import Compose, InitTracker, TransformedEnv

from ahc.agents.export import PROGRAM, export_onnx, export_policy
from ahc.agents.off_policy import Agent
from ahc.config_keys import check_count
from ahc.controllers.law import LinearLaw
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.envs.base_law import BaseLawObservation
from ahc.envs.delays import env_sensor_and_drive
from ahc.envs.heave_estimate import KalmanHeaveObservation
from ahc.envs.observation import history_transform
from ahc.estimation.kalman import KalmanHeaveEstimator
from ahc.prediction.preview import PreviewConfig
from ahc.evaluation.harness import Exogenous, Scenario, metrics_table, run_actor, signals
from ahc.plant import ActuatorConfig
from ahc.plant.distribution import PlantDistribution, PlantDraw
from ahc.sensor import SensorConfig
from ahc.runinfo import atomic_write_csv
from ahc.tracking import LoggerConfig, make_logger
from ahc.winch import WinchParams

#: What a transition keeps in the replay buffer (and, for a critic told the plant, ``plant`` and its next).
REPLAY_KEYS = ("observation", "action", ("next", "observation"), ("next", "reward"), ("next", "done"),
               ("next", "terminated"))
#: The checkpoint's component holding the run config as YAML, keys in composed order (torchrl stores ``config``
#: with sorted keys, and here the order is meaning: `ahc.config_keys.in_order_of`).
CONFIG_ORDER = "config_yaml"


def observation_transforms(env_cfg: EnvConfig, history: int, base_law: LinearLaw | None = None,
                           estimator: KalmanHeaveEstimator | None = None) -> list:
    """The env transforms between the env's observation and the networks', in order: the estimator (the law and
    the frames see its estimate), the base law's command (`BaseLawObservation`), the history's frames."""
    transforms = []
    if estimator is not None:
        transforms.append(KalmanHeaveObservation(estimator, env_cfg.episode_steps))
    if base_law is not None:
        transforms.append(BaseLawObservation(base_law, env_cfg.u_max))
    if history > 1:
        transforms.append(history_transform(history))
    return transforms


@dataclass(frozen=True)
class TrainConfig:
    """envs: winches stepped together; total_frames: transitions to collect (the paper: 150 episodes
    x 3000; 0: none, the starting policy of imitation, polish or agent.init_policy is the run's);
    frames_per_batch: transitions per collector batch (all envs); init_random_frames: uniform random actions
    first; utd_ratio: gradient updates per transition; pool_records, pool_duration [s]: the training histories
    (the paper: one of 300 s); eval_every: transitions between held-out evaluations; checkpoint_every: transitions
    between checkpoints; select_on: the sea state whose held-out compensation (mean over its headings) selects
    the best policy, or ``all`` (the mean over every held-out run); sea_state: the training sea (``train_seas=fixed``);
    pool_scale: [lo, hi], each training history's amplitude is multiplied by a factor drawn
    log-uniformly in it ([1, 1]: the sea as it is; > 1 reaches the rope-speed limit of a calmer sea)."""

    sea_state: str = "moderate"
    envs: int = 8
    total_frames: int = 450_000
    frames_per_batch: int = 800
    init_random_frames: int = 800
    utd_ratio: float = 1.0
    pool_records: int = 16
    pool_duration: float = 3000.0
    eval_every: int = 20_000
    checkpoint_every: int = 20_000
    select_on: str = "moderate"
    pool_scale: tuple[float, float] = (1.0, 1.0)

    def __post_init__(self) -> None:
        lo_hi = tuple(self.pool_scale) if isinstance(self.pool_scale, (list, tuple)) else ()
        if not (len(lo_hi) == 2 and all(isinstance(v, (int, float)) and math.isfinite(v) for v in lo_hi)
                and 0 < lo_hi[0] <= lo_hi[1]):
            raise ValueError(f"train.pool_scale must be [lo, hi] with 0 < lo <= hi, got {self.pool_scale!r}")
        object.__setattr__(self, "pool_scale", (float(lo_hi[0]), float(lo_hi[1])))
        for key in ("envs", "frames_per_batch", "pool_records", "eval_every", "checkpoint_every"):
            check_count(getattr(self, key), f"train.{key}")
        for key in ("total_frames", "init_random_frames"):
            check_count(getattr(self, key), f"train.{key}", 0)
        if self.frames_per_batch % self.envs:
            raise ValueError(
                f"train.frames_per_batch ({self.frames_per_batch}) must be a multiple of train.envs ({self.envs})"
            )
        if not (math.isfinite(self.utd_ratio) and self.utd_ratio > 0):
            raise ValueError(f"train.utd_ratio must be a finite number > 0, got {self.utd_ratio!r}")
        if not (math.isfinite(self.pool_duration) and self.pool_duration > 0):
            raise ValueError(f"train.pool_duration must be a finite number > 0 s, got {self.pool_duration!r}")


@dataclass
class RunState:
    """Counters and tables that a checkpoint carries (JSON-compatible)."""

    frames: int = 0
    updates: int = 0
    episodes: int = 0
    best: float = -math.inf
    best_frames: int = -1
    curve: list = field(default_factory=list)        # one row per finished episode
    validation: list = field(default_factory=list)   # one row per (evaluation, sea state)
    episode_acc: list = field(default_factory=list)  # per env: [sum reward, sum c^2, sum z^2, steps]

    def state_dict(self) -> dict:
        return dict(self.__dict__)

    def load_state_dict(self, state: dict) -> None:
        self.__dict__.update(state)


class Trainer:
    """Trains ``agent`` in ``out`` (learning_curve.csv, validation.csv, policy/, checkpoints/) and logs its
    scalars to the tracker of ``tracking`` (the ``logger`` group; default: CSV in out/logs), ``self.logger``."""

    def __init__(
        self, agent: Agent, cfg: TrainConfig, env_cfg: EnvConfig, winch: WinchParams, pool: RecordedHeave,
        validation: Exogenous, out: Path, seed: int, scenario: Scenario = Scenario(), noise=None, disturbance=None,
        resume_path: Path | None = None, run_config: dict | None = None, preview: PreviewConfig | None = None,
        settle_s: float = 0.0, tracking: LoggerConfig = LoggerConfig(), run_name: str | None = None,
        estimator: KalmanHeaveEstimator | None = None, sensor: SensorConfig | None = None,
        actuator: ActuatorConfig | None = None, plants: PlantDistribution | None = None,
        validation_plants: Sequence[tuple[str, Exogenous, PlantDraw]] = (), base_law: LinearLaw | None = None,
        evaluate_start: bool = False,
    ):
        self.agent, self.cfg, self.env_cfg, self.winch = agent, cfg, env_cfg, winch
        self.preview, self.settle_s = preview, settle_s
        self.pool, self.validation, self.out, self.seed = pool, validation, Path(out), seed
        self.scenario, self.noise, self.disturbance = scenario, noise, disturbance
        self.estimator = estimator  # the env's observation goes through it (validation: estimated already)
        # the env's sensor (validation: sensed already) and the drive's delay, in sub-steps, for both
        self.sensor, self.drive_delay = env_sensor_and_drive(sensor, actuator, env_cfg.dt, env_cfg.n_substeps)
        self.actuator, self.plants = actuator, plants  # plants: each episode's drawn winch and delays
        self.validation_plants = tuple(validation_plants)  # (name, its held-out histories as sensed, plant)
        self.base_law = base_law  # the classical law a residual actor corrects (agent.base), on the design winch
        self.evaluate_start = evaluate_start  # validate the actor at frame 0 too (a residual's law, a loaded policy)
        self.state = RunState(episode_acc=[[0.0, 0.0, 0.0, 0] for _ in range(cfg.envs)])
        self.replay_keys = REPLAY_KEYS + (("plant", ("next", "plant")) if agent.config.critic_plant else ())
        self.replay = TensorDictReplayBuffer(
            storage=LazyTensorStorage(agent.config.buffer_size), batch_size=agent.config.batch_size
        )
        self.logger = make_logger(tracking, self.out, run_name or self.out.name, app="ahc-train")  # None: none
        optional = {"alpha_optim": agent.alpha_optim} if agent.alpha_optim is not None else {
            "exploration": agent.exploration[1]}  # the OU / Gaussian noise module
        self.checkpoint = Checkpoint(
            loss=agent.loss, actor_optim=agent.actor_optim, critic_optim=agent.critic_optim,
            target_updater=agent.target_updater, replay_buffer=self.replay, run_state=self.state,
            rng=GlobalRNGState(), config=run_config or {},
            **{CONFIG_ORDER: OmegaConf.to_yaml(run_config or {})}, **optional,  # the config as composed, in order
        )
        self.checkpointer = RunCheckpointer(
            self.checkpoint, directory=self.out / "checkpoints", interval=cfg.checkpoint_every, keep_last=2,
            optional=("replay_buffer", CONFIG_ORDER), resume_path=resume_path,
        )

    def _log(self, name: str, value: float) -> None:
        if self.logger is not None:
            self.logger.log_scalar(name, value, step=self.state.frames)

    def _env(self) -> TransformedEnv:
        env = HeaveCompensationEnv(
            self.pool, self.env_cfg, self.winch, batch_size=self.cfg.envs, noise=self.noise,
            disturbance=self.disturbance, seed=self.seed * 1_000_003 + self.state.frames, sensor=self.sensor,
            actuator=self.actuator, plants=self.plants,
        )
        transforms = [InitTracker(), *observation_transforms(self.env_cfg, self.agent.config.history,
                                                            self.base_law, self.estimator)]
        return TransformedEnv(env, Compose(*transforms) if len(transforms) > 1 else transforms[0])

    def evaluate(self) -> pd.DataFrame:
        """The deterministic policy on the held-out histories: one row per sea state and seed (and, with
        validation plants, per plant: ``design`` and each drawn one, in the ``plant`` column)."""
        cases = [("design", self.validation, self.winch, self.drive_delay),
                 *((name, exo, draw.params, draw.drive_delay) for name, exo, draw in self.validation_plants)]
        tables, policy = [], self.agent.policy()
        for name, exo, plant, delay in cases:
            rollout = run_actor(policy, exo, plant, self.env_cfg.n_substeps, self.env_cfg.u_max,
                                preview=self.preview, drive=self.env_cfg.observe_drive,
                                pressure=self.env_cfg.observe_pressure,
                                history=self.agent.config.history, design=self.winch, actuator_delay=delay,
                                base=self.base_law)
            table = metrics_table(exo, signals(exo, rollout), self.agent.config.kind, self.scenario, plant,
                                  self.env_cfg.u_max, self.settle_s)
            if self.validation_plants:
                table.insert(0, "plant", name)
            tables.append(table)
        table = pd.concat(tables, ignore_index=True)
        table.insert(0, "frames", self.state.frames)
        return table

    def _episodes(self, batch) -> list[dict]:
        """Finished episodes of a batch (envs, T): reward sum and compensation %, per env in order."""
        nxt = batch["next"]
        reward = nxt["reward"][..., 0].double().numpy()
        c = (nxt["winch_state"][..., 3] + nxt["heave"][..., 0] - nxt["reference"][..., 0]).double().numpy()
        z = nxt["heave"][..., 0].double().numpy()
        done = nxt["done"][..., 0].numpy()
        rows, steps = [], done.shape[1]
        for i, acc in enumerate(self.state.episode_acc):
            ends = [int(e) + 1 for e in np.flatnonzero(done[i])]
            bounds = [0, *ends] + ([] if ends and ends[-1] == steps else [steps])
            for start, end in zip(bounds[:-1], bounds[1:]):
                acc[0] += float(reward[i, start:end].sum())
                acc[1] += float((c[i, start:end] ** 2).sum())
                acc[2] += float((z[i, start:end] ** 2).sum())
                acc[3] += end - start
                if done[i, end - 1]:
                    self.state.episodes += 1
                    comp = 100 * (1 - math.sqrt(acc[1] / acc[2])) if acc[2] > 0 else math.nan
                    rows.append({"episode": self.state.episodes, "frames": self.state.frames, "reward": acc[0],
                                 "compensation_pct": comp, "steps": acc[3]})
                    acc[:] = [0.0, 0.0, 0.0, 0]
        return rows

    def _write_results(self) -> None:
        """The tables and, once a policy was selected, its policy.onnx (written once, at the end of the run)."""
        self._write_tables()
        if (self.out / "policy" / PROGRAM).is_file():
            export_onnx(self.out / "policy")

    def _write_tables(self) -> None:
        curve = pd.DataFrame(self.state.curve, columns=["episode", "frames", "reward", "compensation_pct", "steps"])
        curve["reward_mean30"] = curve["reward"].rolling(30, min_periods=1).mean()
        atomic_write_csv(self.out / "learning_curve.csv", curve)
        if self.state.validation:
            atomic_write_csv(self.out / "validation.csv", pd.DataFrame(self.state.validation))

    def _evaluate_and_select(self, meta: dict) -> float:
        table = self.evaluate()
        self.state.validation.extend(table.to_dict("records"))
        rows = table if self.cfg.select_on == "all" else table[table["sea_state"] == self.cfg.select_on]
        # with validation plants, the worst plant's: robust training selects on its worst case
        score = float(rows.groupby("plant")["compensation_pct"].mean().min() if "plant" in rows
                      else rows["compensation_pct"].mean())
        if score > self.state.best:
            self.state.best, self.state.best_frames = score, self.state.frames
            export_policy(self.agent.policy(), self.out / "policy",
                          {**meta, "frames": self.state.frames, f"validation_{self.cfg.select_on}_pct": score},
                          onnx=False)  # policy.onnx once, at the end of the run
        return score

    def run(self, meta: dict, progress: bool = True) -> RunState:
        """Train to cfg.total_frames (or until SIGINT/SIGTERM, then checkpoint and stop); 0: validate and export the
        starting policy only."""
        if self.cfg.select_on != "all" and self.cfg.select_on not in self.validation.sea_states:
            raise ValueError(f"train.select_on = {self.cfg.select_on!r} is not an evaluated sea state "
                             f"{sorted(set(self.validation.sea_states))} or 'all'")
        self.checkpointer.restore()
        self.agent.updates = self.state.updates  # TD3's delayed actor updates keep their phase
        if self.cfg.total_frames == 0:  # the starting policy is the run's policy: validated, exported, no updates
            if not self.evaluate_start:
                raise ValueError("train.total_frames = 0 trains nothing: it needs a starting policy (imitation, "
                                 "polish, agent.base or agent.init_policy)")
            self._evaluate_and_select(meta)
            self._write_results()
            return self.state
        remaining = self.cfg.total_frames - self.state.frames
        if remaining <= 0:
            return self.state
        if self.evaluate_start and self.state.frames == 0 and not self.state.validation:
            self._evaluate_and_select(meta)  # the starting policy is the first candidate
        collector = Collector(
            self._env(), self.agent.exploration, frames_per_batch=self.cfg.frames_per_batch,
            total_frames=remaining, init_random_frames=max(0, self.cfg.init_random_frames - self.state.frames),
        )
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=self.cfg.total_frames, initial=self.state.frames, unit="frame", dynamic_ncols=True)
        owed, last_eval = 0.0, self.state.frames
        stop = StopOnSignal()
        try:
            with stop:
                for batch in collector:
                    self.state.frames += batch.numel()
                    self.replay.extend(batch.reshape(-1).select(*self.replay_keys))
                    episodes = self._episodes(batch)
                    self.state.curve.extend(episodes)
                    losses = {}
                    if self.state.frames >= self.cfg.init_random_frames:
                        owed += self.cfg.utd_ratio * batch.numel()
                        for _ in range(int(owed)):
                            losses = self.agent.update(self.replay.sample())
                            self.state.updates += 1
                        owed -= int(owed)
                    for key, value in losses.items():
                        self._log(key, value)
                    for row in episodes:
                        self._log("episode_reward", row["reward"])
                        self._log("episode_compensation_pct", row["compensation_pct"])
                    due = self.state.frames - last_eval >= self.cfg.eval_every
                    if due or self.state.frames >= self.cfg.total_frames:
                        score = self._evaluate_and_select(meta)
                        self._log(f"validation_{self.cfg.select_on}_pct", score)
                        last_eval = self.state.frames
                    if bar is not None:
                        bar.update(batch.numel())
                        recent = self.state.curve[-1] if self.state.curve else {}
                        bar.set_postfix(reward=f"{recent.get('reward', math.nan):.0f}",
                                        comp=f"{recent.get('compensation_pct', math.nan):.2f}%",
                                        best=f"{self.state.best:.2f}%", upd=self.state.updates)
                    if self.checkpointer.save(self.state.frames) is not None:
                        self._write_tables()
                    if stop.requested:
                        break
            self.checkpointer.save(self.state.frames, force=True)
            self._write_results()
        finally:
            collector.shutdown()
            if bar is not None:
                bar.close()
        return self.state
