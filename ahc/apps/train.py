"""ahc-train: train DDPG (or TD3) on one sea state, select on held-out histories, report on fresh ones.

    ahc-train                                        # the paper's DDPG on the moderate sea
    ahc-train agent=td3 train.total_frames=100000 seed=1
    ahc-train agent=ddpg_paper_code                  # the paper's code's tau and critic
    ahc-train resume=runs/train/<date>/checkpoints   # continue a killed run
    ahc-train logger=tensorboard                     # or mlflow | wandb | none (default csv; docs/tracking.md)
    ahc-train noise=high estimator=kalman            # the policy learns behind the heave estimator
    ahc-train sensor.latency_s=0.1 actuator.latency_s=0.05   # with the sensor and the drive late
    ahc-train train_plant=robust                     # each episode on its own drawn payload, oil, swash, delays
    ahc-evaluate controller=policy controller.path=runs/train/<date>/policy
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import hydra
import numpy as np
import pandas as pd
import torch
from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig, OmegaConf
from torchrl.checkpoint import Checkpoint, resolve_checkpoint_path, resume_config
from torchrl.envs import Compose, EnvBase, TransformedEnv

from ahc.agents import AgentConfig, load_policy, make_agent
from ahc.agents.export import BUILTIN
from ahc.agents.imitation import ImitationConfig, imitate, mpc_teacher
from ahc.agents.networks import DeterministicPolicy, load_actor_weights, make_actor, with_older_inputs
from ahc.agents.polish import PolishConfig, polish_actor
from ahc.agents.pool import training_pool
from ahc.agents.training import CONFIG_ORDER, TrainConfig, Trainer, observation_transforms
from ahc.config import (
    base_law_spec, build, build_controller, build_disturbance, build_env_config, build_headings, build_heave_model,
    build_mpc, build_noise, build_oracle, build_preview, build_sea_states, build_seeds, build_winch, to_dict,
)
from ahc.config_keys import check_count, in_order_of
from ahc.envs import HeaveCompensationEnv
from ahc.envs.delays import env_sensor_and_drive
from ahc.envs.observation import ObservationLayout
from ahc.evaluation.harness import (
    Scenario, exogenous, metrics_table, run_actor, scored, signals, synthetic_heave, with_estimate, with_oracle,
)
from ahc.estimation import EstimatorConfig, KalmanHeaveEstimator, noise_model
from ahc.evaluation.traces import write_learning_curve
from ahc.ocean.sea_distribution import build_training_seas
from ahc.optimal.oracle import settle_steps
from ahc.plant import ActuatorConfig
from ahc.plant.distribution import build_plant_distribution
from ahc.sensor import SensorConfig
from ahc.runinfo import atomic_write_csv, write_run_record
from ahc.tracking import build_logger_config, close_logger, final_scalars, log_hparams, log_scalars, run_name


def build_agent_config(node) -> AgentConfig:
    return build(AgentConfig, node, "agent")


def initial_policy(path: str | None, env_cfg, layout: ObservationLayout, base_spec: dict | None):
    """The policy of ``agent.init_policy`` (None: none), refused unless it runs at this run's step, sub-steps
    and bound, on its observation layout and base law; one of fewer history frames (otherwise the same layout;
    a one-frame policy's has no older frames to carry) starts this run's as itself, the older frames at zero
    weight."""
    if path is None:
        return None
    policy, meta = load_policy(path if path.startswith(BUILTIN) else to_absolute_path(path))
    observed = ObservationLayout.from_meta(meta)
    older = layout.history - observed.history
    carried = layout.history_inputs if observed.history == 1 else observed.history_inputs
    if older > 0 and dataclasses.replace(observed, history=layout.history, history_inputs=carried) == layout:
        policy = with_older_inputs(policy, older * layout.frame, meta["u_max"], residual=layout.base)
        observed = layout
    theirs = {"dt": meta["dt"], "n_substeps": meta["n_substeps"], "u_max": meta["u_max"],
              "observation": observed, "base": meta.get("base")}
    ours = {"dt": env_cfg.dt, "n_substeps": env_cfg.n_substeps, "u_max": env_cfg.u_max, "observation": layout,
            "base": base_spec}
    for key, value in ours.items():
        if theirs[key] != value:
            raise ValueError(f"agent.init_policy = {path!r} has {key} {theirs[key]!r} but this run {value!r}")
    return policy


def build_imitation(node) -> ImitationConfig:
    """The ``imitation`` group (absent in a run recorded before it: none)."""
    values = to_dict(node) if node is not None else {}
    if values.get("teacher") is not None:
        values["teacher"] = to_dict(values["teacher"])
    return build(ImitationConfig, values, "imitation")


def agent_actor(agent_cfg: AgentConfig, u_max: float, layout: ObservationLayout):
    """A fresh deterministic actor of ``agent_cfg`` for ``layout`` (what imitation and the polish fit before the
    RL updates start from it)."""
    return make_actor(u_max, agent_cfg.obs_scale, hidden=agent_cfg.actor_hidden, layout=layout,
                      features=agent_cfg.features, bias=agent_cfg.actor_bias, out_init=agent_cfg.actor_out_init,
                      skip=agent_cfg.actor_skip)


def imitated_policy(imitation: ImitationConfig, agent_cfg: AgentConfig, env_cfg, winch, pool, pool_rows, layout,
                    preview, spectra, settle_s: float, seed: int,
                    refusals: dict) -> tuple[DeterministicPolicy, pd.DataFrame]:
    """The actor after DAgger from the ``imitation`` teacher on the first ``imitation.records`` training-pool
    histories (`ahc.agents.imitation`), as the policy the RL updates start from, and the imitation's table.
    ``refusals``: setting name -> true where this run has it (imitation runs on the design model with the ideal
    sensor and drive only)."""
    for key, present in refusals.items():
        if present:
            raise ValueError(f"imitation={imitation.kind} runs on the design model with an ideal sensor and drive, "
                             f"without a base law or an initial policy: this run sets {key}")
    teacher = imitation.teacher
    if agent_cfg.kind == "sac":
        raise ValueError("imitation fits a deterministic actor: agent.kind ddpg or td3, got 'sac'")
    for key, ours in (("dt", env_cfg.dt), ("u_max", env_cfg.u_max)):
        if not math.isclose(float(teacher.get(key, ours)), ours):
            raise ValueError(f"imitation.teacher.{key} = {teacher[key]} but this run's env.{key} = {ours}")
    records = min(imitation.records, pool.record_z.shape[0])
    steps = min(int(round(imitation.duration / env_cfg.dt)) + 1, pool.record_z.shape[1])
    z, zdot = (v[:records, :steps].double().numpy() for v in (pool.record_z, pool.record_zdot))
    noise_seeds = tuple(7_000_000 + 1000 * seed + i for i in range(records))  # never an evaluation's (0, 1000, ...)
    exo = exogenous(tuple(pool_rows["entry"][:records]), noise_seeds, z, zdot, env_cfg.dt, env_cfg.dt, *spectra,
                    headings=pool_rows["heading_deg"][:records].tolist())

    def run(policy, exo, teacher, follow):
        return run_actor(policy, exo, winch, env_cfg.n_substeps, env_cfg.u_max, preview=preview,
                         drive=env_cfg.observe_drive, history=agent_cfg.history, teacher=teacher, follow=follow,
                         pressure=env_cfg.observe_pressure)

    actor = agent_actor(agent_cfg, env_cfg.u_max, layout)
    table = imitate(actor, exo, lambda exo: mpc_teacher(build_mpc(teacher, winch), exo, imitation.privileged_s), run,
                    imitation, env_cfg.u_max, settle_steps(settle_s, env_cfg.dt),
                    torch.Generator().manual_seed(seed + 5_000_011))
    return DeterministicPolicy.from_actor(actor, env_cfg.u_max), table


def polished_policy(polish: PolishConfig, agent_cfg: AgentConfig, env_cfg, winch, pool, layout, init, seed: int,
                    base_law, refusals: dict, **env_kw) -> tuple[DeterministicPolicy, pd.DataFrame]:
    """The actor (``init``, or as initialised) after ``polish`` (`ahc.agents.polish`) on the training pool, the
    run's plants, sensor, drive and noise (``env_kw``), behind the base law (None: none) and the history's frames,
    as the policy the RL updates start from, and the polish's table. ``refusals``: setting name -> true where this
    run has it (the polish steps the env without an estimator's transform)."""
    for key, present in refusals.items():
        if present:
            raise ValueError(f"polish={polish.kind} steps the env without an estimator's transform: this run sets "
                             f"{key}")
    if agent_cfg.kind == "sac":
        raise ValueError("polish steps a deterministic actor: agent.kind ddpg or td3, got 'sac'")
    actor = agent_actor(agent_cfg, env_cfg.u_max, layout)
    if init is not None:
        load_actor_weights(actor, init)
    episode = dataclasses.replace(env_cfg, episode_steps=round(polish.horizon_s / env_cfg.dt), kernel="torch")

    def make_env(i: int, envs: int) -> EnvBase:  # the torch kernel: gradients through the winch, base law, frames
        env = HeaveCompensationEnv(pool, episode, winch, batch_size=envs,
                                   seed=9_000_000 + 1_000_003 * seed + i, **env_kw)
        transforms = observation_transforms(env_cfg, agent_cfg.history, base_law)
        return TransformedEnv(env, Compose(*transforms)) if transforms else env

    def report(row: dict) -> None:
        print(f"polish {row['iteration']}/{polish.iterations}: validation loss {row['validation_loss']:.5g}, "
              f"compensation mean {row['validation_mean_pct']:.2f} %, median {row['validation_median_pct']:.2f} %, "
              f"worst {row['validation_worst_pct']:.2f} %{' (best)' if row['kept'] else ''}", flush=True)

    table = polish_actor(actor, make_env, polish, env_cfg.dt, report=report)
    return DeterministicPolicy.from_actor(actor, env_cfg.u_max), table


#: The estimators a policy can train behind (the env's transform, `ahc.envs.heave_estimate`).
TRAINABLE_ESTIMATORS = ("none", "kalman")


def build_training_estimator(node, env_node) -> tuple[EstimatorConfig, str]:
    """(the ``estimator`` group, the env's noise_on it implies): behind an estimator the noise is the motion
    sensor's, on the heave it reads (noise_on: heave); without one, the paper's placement (winch)."""
    estimator = build(EstimatorConfig, node if node is not None else {}, "estimator")
    if estimator.kind not in TRAINABLE_ESTIMATORS:
        raise ValueError(f"estimator={estimator.kind}: ahc-train trains behind {TRAINABLE_ESTIMATORS} (the env "
                         "runs the Kalman filter online); wiener and lowpass run in ahc-evaluate only")
    implied = "heave" if estimator.kind != "none" else "winch"
    asked = env_node.get("noise_on") if env_node is not None else None
    if asked is not None and asked != implied:
        raise ValueError(f"env.noise_on = {asked!r} contradicts estimator={estimator.kind}, which puts the "
                         f"noise on the {implied!r} channels; leave env.noise_on out")
    return estimator, implied


def train(cfg: DictConfig, out: Path, resume_path: Path | None = None, choices: dict | None = None) -> dict:
    """Train, select and evaluate; returns {state, metrics}. choices: Hydra's group choices (noise,
    disturbance) for the metrics table. The ``logger`` group's tracker gets the training scalars, the
    config (logger.log_hparams) and the final metrics (logger.log_final). ``timing.csv``: the wall seconds of each
    phase from this call's start: pool (the config and the training pool), imitation, polish, trainer (the agent, the
    validation histories, the RL loop with its validations and the policy's export), learning_curve, final_report
    (the held-out evaluation into metrics.csv, not training); a resumed run's are its own."""
    clock, timing = time.perf_counter(), []

    def lap(phase: str) -> None:
        nonlocal clock
        timing.append({"phase": phase, "seconds": time.perf_counter() - clock})
        clock = time.perf_counter()

    tracking = build_logger_config(cfg.get("logger"))  # absent (a run saved before the group): csv
    torch.set_num_threads(int(cfg.threads))
    torch.manual_seed(int(cfg.seed))
    np.random.seed(int(cfg.seed))
    winch, env_cfg = build_winch(cfg.winch), build_env_config(cfg.env)
    estimator, noise_on = build_training_estimator(cfg.get("estimator"), cfg.env)
    env_cfg = dataclasses.replace(env_cfg, noise_on=noise_on)
    sensor = build(SensorConfig, cfg.get("sensor", {}), "sensor")
    actuator = build(ActuatorConfig, cfg.get("actuator", {}), "actuator")
    _, drive_delay = env_sensor_and_drive(sensor, actuator, env_cfg.dt, env_cfg.n_substeps)
    plants = build_plant_distribution(cfg.get("train_plant"))
    agent_cfg, train_cfg = build_agent_config(cfg.agent), build(TrainConfig, cfg.train, "train")
    waves = to_dict(cfg.waves)
    seas = build_sea_states(cfg.sea_state)
    train_sea = train_cfg.sea_state
    if train_sea not in seas:
        raise ValueError(f"train.sea_state = {train_sea!r} must be one of the sea_state entries {list(seas)}")
    models = {name: build_heave_model(sea, cfg.ship, waves) for name, sea in seas.items()}
    ship_heading = models[train_sea].heading_deg
    train_seas = build_training_seas(cfg.get("train_seas"), seas, ship_heading)
    noise, dist = build_noise(cfg.noise, env_cfg.dt), build_disturbance(cfg.disturbance, env_cfg.dt)
    spectra = (None if noise is None else noise.spectrum, None if dist is None else dist.spectrum)

    def held_out(node, key, seen_by: SensorConfig = sensor):
        """Every sea state at every heading of node.headings (null: the ship's), headings outer, as the
        sensor ``seen_by`` reports it."""
        seeds = build_seeds(node.seeds, f"{key}.seeds")
        headings = build_headings(node.get("headings"), f"{key}.headings", ship_heading)
        def seas(seen_by):  # the heave as it is, or as the sensor reports it (exact, as ahc-evaluate has it)
            parts = [synthetic_heave({name: dataclasses.replace(m, heading_deg=h) for name, m in models.items()},
                                     seeds, float(node.duration), env_cfg.dt, env_cfg.dt,
                                     response=None if seen_by is None else seen_by.transfer) for h in headings]
            return (sum((p[0] for p in parts), ()), sum((p[1] for p in parts), ()),
                    np.concatenate([p[2] for p in parts]), np.concatenate([p[3] for p in parts]))

        runs = [h for h in headings for _ in range(len(models) * len(seeds))]
        exo = exogenous(*seas(None), env_cfg.dt, env_cfg.dt, *spectra, headings=runs)
        if not seen_by.is_ideal:
            _, _, sensed_z, sensed_zdot = seas(seen_by)
            exo = dataclasses.replace(exo, sensed_z=sensed_z, sensed_zdot=sensed_zdot)
        return with_estimate(exo, estimator, spectra[0])

    preview = build_preview(cfg.get("preview"))
    if preview.steps and (not sensor.is_ideal or {"sensor_latency_s", "sensor_scale"} & set(plants.ranges)):
        raise ValueError("preview with a sensor latency or scale: the training pool's preview is predicted from "
                         "the heave itself; train with sensor.latency_s=0 and sensor.scale=1, or preview=none")
    settle_s = cfg.get("settle_s", 0.0)  # a run recorded before the key scored whole histories
    for key in ("validation", "final"):  # refuse a settle time as long as a held-out history before training
        scored(settle_s, env_cfg.dt, int(float(cfg[key].duration) / env_cfg.dt) + 1)
    pool, pool_rows = training_pool(train_seas, seas, models[train_sea], train_cfg, env_cfg.dt, int(cfg.seed), preview,
                                    winch.max_rope_speed)
    atomic_write_csv(out / "pool.csv", pool_rows)
    lap("pool")
    print(f"training pool: {train_cfg.pool_records} histories of {train_cfg.pool_duration:g} s "
          f"({train_seas.kind}) synthesised in {pool_rows.attrs['synthesis_s']:.1f} s; {out / 'pool.csv'}")
    base_spec = None if agent_cfg.base is None else base_law_spec(agent_cfg.base, env_cfg.dt, env_cfg.u_max)
    base_law = None if base_spec is None else build_controller(base_spec, winch)  # on the design winch
    layout = ObservationLayout(preview=preview.steps, drive=env_cfg.observe_drive, history=agent_cfg.history,
                               base=base_law is not None, pressure=env_cfg.observe_pressure,
                               history_inputs=agent_cfg.history_inputs)
    init = initial_policy(agent_cfg.init_policy, env_cfg, layout, base_spec)
    imitation = build_imitation(cfg.get("imitation"))
    if imitation.kind != "none" and resume_path is None:  # a resumed run's checkpoint holds the actor
        refusals = {"agent.init_policy": init is not None, "agent.base": base_law is not None,
                    f"estimator={estimator.kind}": estimator.kind != "none", "sensor (latency or scale)": not
                    sensor.is_ideal, "actuator.latency_s": drive_delay > 0, "train_plant": plants.kind != "fixed"}
        init, imitation_table = imitated_policy(imitation, agent_cfg, env_cfg, winch, pool, pool_rows, layout,
                                                preview, spectra, settle_s, int(cfg.seed), refusals)
        atomic_write_csv(out / "imitation.csv", imitation_table)
    lap("imitation")
    polish = build(PolishConfig, cfg.get("polish") or {}, "polish")
    if polish.kind != "none" and resume_path is None:  # a resumed run's checkpoint holds the actor
        refusals = {f"estimator={estimator.kind}": estimator.kind != "none"}
        init, polish_table = polished_policy(polish, agent_cfg, env_cfg, winch, pool, layout, init, int(cfg.seed),
                                             base_law, refusals, noise=noise, disturbance=dist, sensor=sensor,
                                             actuator=actuator, plants=plants)
        atomic_write_csv(out / "polish.csv", polish_table)
    lap("polish")
    agent = make_agent(agent_cfg, env_cfg.u_max, train_cfg.envs, layout=layout, init_policy=init,
                       plant_keys=len(plants.ranges))
    meta = {"dt": env_cfg.dt, "n_substeps": env_cfg.n_substeps, "u_max": env_cfg.u_max, "agent": agent_cfg.kind,
            "trained_on": train_sea if train_seas.kind == "fixed" else to_dict(cfg.train_seas),
            "pool_scale": list(train_cfg.pool_scale), "seed": int(cfg.seed), "heave_rate": env_cfg.heave_rate,
            "preview": preview.to_dict(), "observation": layout.to_dict(), "estimator": dataclasses.asdict(estimator),
            "sensor": {"latency_s": sensor.latency_s, "scale": sensor.scale}, "actuator": dataclasses.asdict(actuator),
            "train_plant": {"kind": plants.kind, **{k: list(v) for k, v in plants.ranges.items()},
                            **({"design_share": plants.design_share} if plants.design_share else {})},
            "base": base_spec,
            "init_policy": agent_cfg.init_policy, "imitation": dataclasses.asdict(imitation),
            "polish": dataclasses.asdict(polish)}
    online = None if estimator.kind == "none" else KalmanHeaveEstimator(
        estimator, env_cfg.dt, *noise_model(estimator, spectra[0]))
    n_plants, ends = cfg.validation.get("plants", 0), cfg.validation.get("plant_ends", False)
    check_count(n_plants, "validation.plants", 0)
    if not isinstance(ends, bool):
        raise ValueError(f"validation.plant_ends must be true or false, got {ends!r}")
    for key, asked in (("plants", n_plants), ("plant_ends", ends)):
        if asked and plants.kind == "fixed":
            raise ValueError(f"validation.{key} draws its plants from train_plant, which is 'fixed': use "
                             f"train_plant=robust (or kind: random), or drop validation.{key}")
    substep_s = env_cfg.dt / env_cfg.n_substeps
    draws = [(f"plant_{i}", d) for i, d in enumerate(plants.draw(
        n_plants, winch, sensor, actuator, substep_s, torch.Generator().manual_seed(int(cfg.seed) + 7_000_001),
        stratified=True))] if n_plants else []
    draws += plants.range_ends(winch, sensor, actuator, substep_s) if ends else []
    validation_plants = [(name, held_out(cfg.validation, "validation", d.sensor), d) for name, d in draws]
    if draws:
        atomic_write_csv(out / "validation_plants.csv", pd.DataFrame([
            {"plant": name, "payload_kg": d.params.m, "K_oil_pa": d.params.K_oil, "T_w_s": d.params.T_w,
             "leakage_m3_s_pa": d.params.k_1p + d.params.k_1m, "sensor_latency_s": d.sensor.latency_s,
             "sensor_scale": d.sensor.scale,
             "actuator_latency_s": round(d.drive_delay * substep_s, 9)}
            for name, _, d in validation_plants]))
    trainer = Trainer(
        agent, train_cfg, env_cfg, winch, pool, held_out(cfg.validation, "validation"), out, int(cfg.seed),
        noise=noise, disturbance=dist, resume_path=resume_path,
        run_config=OmegaConf.to_container(cfg, resolve=False), preview=preview, settle_s=settle_s,
        tracking=tracking, run_name=run_name(out), estimator=online, sensor=sensor, actuator=actuator,
        plants=plants, validation_plants=validation_plants, base_law=base_law,
        evaluate_start=base_law is not None or agent_cfg.init_policy is not None or imitation.kind != "none"
        or polish.kind != "none",
    )
    failed = True
    try:
        if tracking.log_hparams:
            log_hparams(trainer.logger, cfg)
        log_scalars(trainer.logger, {"pool_synthesis_s": pool_rows.attrs["synthesis_s"]}, step=0)
        state = trainer.run(meta, progress=bool(cfg.progress))
        lap("trainer")
        validation = pd.read_csv(out / "validation.csv") if (out / "validation.csv").is_file() else None
        write_learning_curve(out / "learning_curve.rrd", pd.read_csv(out / "learning_curve.csv"), validation=validation)
        lap("learning_curve")
        policy, _ = load_policy(out / "policy")
        exo = held_out(cfg.final, "final")
        rollout = run_actor(policy, exo, winch, env_cfg.n_substeps, env_cfg.u_max, preview=preview,
                            drive=env_cfg.observe_drive, history=agent_cfg.history, actuator_delay=drive_delay,
                            base=base_law, pressure=env_cfg.observe_pressure)
        name = agent_cfg.kind if estimator.kind == "none" else f"{agent_cfg.kind}+{estimator.kind}"  # as ahc-evaluate
        table = metrics_table(exo, signals(exo, rollout), name, Scenario(), winch, env_cfg.u_max, settle_s)
        table = with_oracle(table, exo, build_oracle(cfg.get("oracle"), env_cfg.dt, env_cfg.u_max, settle_s), winch)
        choices = choices or {}
        table.insert(4, "noise", choices.get("noise", str(cfg.noise.kind)))
        table.insert(5, "disturbance", choices.get("disturbance", str(cfg.disturbance.kind)))
        table.insert(6, "frames", state.best_frames)
        table["estimator"] = estimator.kind
        for column, value in (("sensor_latency_s", sensor.latency_s), ("sensor_scale", sensor.scale),
                              ("actuator_latency_s", actuator.latency_s)):
            table[column] = value  # as ahc-evaluate's columns
        atomic_write_csv(out / "metrics.csv", table)
        lap("final_report")
        atomic_write_csv(out / "timing.csv", pd.DataFrame(timing))
        if tracking.log_final:
            log_scalars(trainer.logger, final_scalars(table), step=state.frames)
        failed = False
    finally:
        close_logger(trainer.logger, failed)
    return {"state": state, "metrics": table}


@hydra.main(version_base="1.3", config_path="pkg://ahc.conf", config_name="train")
def main(cfg: DictConfig) -> None:
    out = Path(HydraConfig.get().runtime.output_dir)
    resume_path = None
    if cfg.resume:
        resume_path = resolve_checkpoint_path(to_absolute_path(str(cfg.resume)))
        composed = Checkpoint.read_component(resume_path, CONFIG_ORDER, default=None)  # None: an older checkpoint
        cfg = in_order_of(resume_config(cfg, resume_path), cfg if composed is None else OmegaConf.create(composed))
        out = resume_path.parent.parent  # the resumed run's directory: checkpoints/<checkpoint>
    write_run_record(out, cfg, int(cfg.seed))
    result = train(cfg, out, resume_path, dict(HydraConfig.get().runtime.choices))
    state = result["state"]
    print(f"frames {state.frames}, updates {state.updates}, episodes {state.episodes}; best validation "
          f"{cfg.train.select_on} {state.best:.2f} % at {state.best_frames} frames")
    with pd.option_context("display.width", 200):
        columns = ["sea_state", "seed", "compensation_pct", "u_saturated_pct"]
        print(result["metrics"][columns].round(3).to_string(index=False))
    print(f"policy: {out / 'policy'}; results: {out / 'metrics.csv'}")


if __name__ == "__main__":
    main()
