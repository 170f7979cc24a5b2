"""Polishing an actor through the env (`ahc.agents.polish`): the back-propagated gradient is the finite
difference's, a polish lowers a detuned actor's error and keeps its best validated iterate, and bad settings are
refused by key."""

import copy
import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
import torch

from ahc.agents import AgentConfig, load_policy, make_agent
from ahc.agents.export import resolve_policy_path
from ahc.agents.polish import BLOCK_SEED, PolishConfig, episode_errors, polish_actor
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.envs.observation import ObservationLayout
from ahc.plant.distribution import PlantDistribution
from ahc.winch import WinchParams

from conftest import run_app

DT = 0.1
#: A one-frame policy of 7 channels (the measurements, the drive, the load pressure): session 22's ddpg_robust.
ONE_FRAME = resolve_policy_path("builtin:ddpg_robust") / "init"
CFG = AgentConfig(features="error", obs_scale=(0.01, 0.01, 0.5, 0.5), gamma=0.95, actor_bias=False, actor_skip=True)


def _pool(records=4, seconds=400.0):
    """Sums of three wave components (0.5-1.1 rad/s), one phase set per record [m, m/s]."""
    t = torch.arange(round(seconds / DT) + 1, dtype=torch.float64) * DT
    g = torch.Generator().manual_seed(0)
    w, a = torch.tensor([0.5, 0.8, 1.1], dtype=torch.float64), torch.tensor([0.6, 0.4, 0.2], dtype=torch.float64)
    phase = 2 * math.pi * torch.rand(records, 3, 1, generator=g, dtype=torch.float64)
    arg = w[None, :, None] * t + phase
    z = (a[None, :, None] * torch.cos(arg)).sum(1)
    zdot = (-(a * w)[None, :, None] * torch.sin(arg)).sum(1)
    return RecordedHeave(z, zdot, DT)


def _env_factory(pool, steps, envs, plants=None, dtype=torch.float64):
    cfg = EnvConfig(episode_steps=steps, initial_state="zero", observe_drive=True, observe_pressure=True,
                    kernel="torch")
    return lambda seed, n=envs: HeaveCompensationEnv(pool, cfg, WinchParams(), batch_size=n, dtype=dtype, seed=seed,
                                                     plants=plants)


def _assert_gradient_is_the_central_difference(actor, make_env, weights, h, steps=60, settle=10):
    """Back-propagates the mean episode error of a fresh ``make_env()`` and checks d/d(weight) against the central
    difference of step ``h`` for each (parameter name, index) in ``weights``; each weight must matter."""
    params = dict(actor.named_parameters())
    episode_errors(actor, make_env(), steps, settle).mean().backward()
    for name, index in weights:
        p = params[name]
        with torch.no_grad():
            p[index] += h
            up = episode_errors(actor, make_env(), steps, settle).mean()
            p[index] -= 2 * h
            down = episode_errors(actor, make_env(), steps, settle).mean()
            p[index] += h
        numeric = float((up - down) / (2 * h))
        assert abs(numeric) > 1e-9  # the weight matters (the difference's rounding: ~1e-11)
        assert float(p.grad[index]) == pytest.approx(numeric, rel=1e-3)


def _first_layer(actor) -> str:
    return next(n for n, _ in actor.named_parameters() if n.endswith("mlp.0.weight"))


def test_the_back_propagated_gradient_is_the_finite_differences():
    """d(mean episode error)/d(weight) through 60 steps of two drawn plants with drive delays (the command queue
    on the graph) equals the central difference, for three weights of the MLP and the linear path."""
    policy, _ = load_policy(ONE_FRAME)
    agent = make_agent(CFG, 10.0, 2, layout=ObservationLayout(drive=True, pressure=True), init_policy=policy)
    actor = agent.actor.double()
    plants = PlantDistribution("random", {"m": [500.0, 5000.0], "actuator_latency_s": [0.02, 0.08]})
    make = _env_factory(_pool(), 60, 2, plants)
    first, skip = _first_layer(actor), next(n for n, _ in actor.named_parameters() if "linear" in n)
    # the saturations make the error kinked: a small step stays on one side
    _assert_gradient_is_the_central_difference(actor, lambda: make(3), [(first, (3, 2)), (skip, (0, 1)),
                                                                       (first, (10, 5))], h=1e-8)


def test_the_gradient_through_the_stacked_frames_is_the_finite_differences():
    """With 4 frames (TorchRL's CatFrames on the graph), d(mean episode error)/d(weight) of the oldest frame's
    inputs, which reach the command only through the stack, equals the central difference; the actor starts as the
    one-frame robust policy (its older frames at zero weight, `with_older_inputs`)."""
    from torchrl.envs import TransformedEnv

    from ahc.agents.networks import with_older_inputs
    from ahc.envs.observation import history_transform

    layout = ObservationLayout(drive=True, pressure=True, history=4)
    policy, meta = load_policy(ONE_FRAME)
    start = with_older_inputs(policy, 3 * layout.frame, meta["u_max"])
    cfg = dataclasses.replace(CFG, history=4)
    actor = make_agent(cfg, 10.0, 2, layout=layout, init_policy=start).actor.double()
    make = _env_factory(_pool(), 60, 2)
    make_env = lambda: TransformedEnv(make(3), history_transform(4))  # noqa: E731
    name = _first_layer(actor)  # the oldest frame's e and z_winch; the newest frame's last channel
    _assert_gradient_is_the_central_difference(actor, make_env, [(name, (3, 0)), (name, (7, 2)),
                                                                 (name, (12, layout.width - 1))], h=1e-8)


def test_the_gradient_through_a_base_law_is_the_finite_differences():
    """A residual actor on the LQI (agent.base: the law's state and command on the graph, `BaseLawObservation`):
    d(mean episode error)/d(weight) equals the central difference, for weights on the law's command channel and on
    the measurements. The residual's clip is straight-through by design (its gradient is the residual's), so the
    episode is one whose command stays inside the bound."""
    from torchrl.envs import Compose, TransformedEnv

    from ahc.agents.training import observation_transforms
    from ahc.config import base_law_spec, build_controller

    layout = ObservationLayout(drive=True, pressure=True, base=True)
    law = build_controller(base_law_spec("lqi", DT, 10.0), WinchParams())
    torch.manual_seed(0)
    actor = make_agent(dataclasses.replace(CFG, actor_out_init=0.1), 10.0, 2, layout=layout).actor.double()
    make = _env_factory(_pool(), 60, 2)
    make_env = lambda: TransformedEnv(make(3), Compose(*observation_transforms(EnvConfig(), 1, law)))  # noqa: E731
    env, peak = make_env(), 0.0
    with torch.no_grad():
        td = env.reset()
        for _ in range(60):
            td = actor(td)
            peak = max(peak, float(td["action"].abs().max()))  # the applied command [same unit as u_max]
            td = env.step(td)["next"]
    assert 0.5 < peak < 9.0
    name = _first_layer(actor)  # u_base / u_max twice; e
    _assert_gradient_is_the_central_difference(actor, make_env, [(name, (3, layout.frame - 1)),
                                                                 (name, (7, layout.frame - 1)), (name, (12, 0))],
                                               h=1e-7)


@pytest.mark.parametrize("loss", ["log", "compensation", "power"])
def test_polishing_lowers_a_detuned_actors_error_and_keeps_its_best_validation(loss):
    """Session 22's robust actor with its output halved (it compensates about half the heave) on the design model:
    20 steps of the polish (any loss) bring its validation RMS error down by more than half, and the actor it
    ends with is the best validated one's by that loss (its errors re-run give the table's kept row: the mean log
    relative squared error, the mean relative RMS error, or the mean of its square root, power 0.5)."""
    policy, _ = load_policy(ONE_FRAME)
    agent = make_agent(CFG, 10.0, 2, layout=ObservationLayout(drive=True, pressure=True), init_policy=policy)
    actor = agent.actor
    with torch.no_grad():
        for name, p in actor.named_parameters():
            if p.shape[0] == 1:  # the MLP's output layer and the linear path
                p.mul_(0.5)
    make_env = _env_factory(_pool(), 200, 4, dtype=torch.float32)
    cfg = PolishConfig(kind="gradient", loss=loss, iterations=20, lr=1e-3, envs=4, horizon_s=20.0, settle_s=5.0,
                       validate_every=5)
    table = polish_actor(actor, make_env, cfg, DT)
    val = table[table["stage"] == "validation"].set_index("iteration")
    assert list(val.index) == [0, 5, 10, 15, 20]
    assert val["validation_log_error"].iloc[-1] < val["validation_log_error"].iloc[0] - math.log(4)  # RMS error / 2
    best = val["validation_loss"].idxmin()
    assert val[val["kept"]].index[-1] == best  # each new best is kept; the last kept is the best
    with torch.no_grad():
        rel = torch.cat([episode_errors(actor, make_env(1_000_000 + i), 200, 50) for i in range(4)])
    score = {"log": rel.log(), "compensation": rel.sqrt(), "power": rel.sqrt() ** 0.5}[loss].mean()
    assert float(score) == pytest.approx(val.loc[best, "validation_loss"], rel=1e-5)
    assert float(100 * (1 - rel.sqrt()).mean()) == pytest.approx(val.loc[best, "validation_mean_pct"], rel=1e-5)
    steps = table[table["stage"] == "step"]
    assert len(steps) == 20 and (steps["kept_episodes"] == 4).all()


def test_a_step_split_between_two_processes_is_the_mean_gradient_of_all_its_episodes():
    """With workers = 2 a step of 5 episodes runs as blocks of 2 and 3 in two processes (the second block drawn from
    its own seed). Its loss and its gradient's norm are those of one process's backward pass through the mean loss
    of all five episodes (not the mean of the two blocks' means); the validation after it, half of it run in the
    child, is that of the actor after the same Adam step (the child is sent the new weights); and the validation
    before any step is the one-worker validation."""
    policy, _ = load_policy(ONE_FRAME)
    agent = make_agent(CFG, 10.0, 2, layout=ObservationLayout(drive=True, pressure=True), init_policy=policy)
    actor = agent.actor.double()
    make_env = _env_factory(_pool(), 100, 5)
    cfg = PolishConfig(kind="gradient", loss="log", iterations=1, lr=1e-3, envs=5, horizon_s=10.0, settle_s=2.0,
                       clip=1e9, validate_every=1)
    start = copy.deepcopy(actor.state_dict())
    one = polish_actor(actor, make_env, cfg, DT).set_index("stage")
    actor.load_state_dict(start)
    two = polish_actor(actor, make_env, dataclasses.replace(cfg, workers=2), DT).set_index("stage")
    actor.load_state_dict(start)
    actor.zero_grad(set_to_none=True)
    rel = torch.cat([episode_errors(actor, make_env(1, 2), 100, 20),
                     episode_errors(actor, make_env(1 + BLOCK_SEED, 3), 100, 20)])
    loss = rel.log().mean()
    loss.backward()
    norm = torch.linalg.vector_norm(torch.stack([p.grad.norm() for p in actor.parameters()]))
    torch.optim.Adam(actor.parameters(), lr=cfg.lr).step()
    with torch.no_grad():
        after = torch.cat([episode_errors(actor, make_env(1_000_000 + i), 100, 20) for i in range(4)]).log().mean()
    step, validation = two.loc["step"], two.loc[["validation"]].set_index("iteration")
    assert step["kept_episodes"] == 5
    assert step["loss"] == pytest.approx(float(loss), rel=1e-12)
    assert step["grad_norm"] == pytest.approx(float(norm), rel=1e-9)
    assert step["loss"] != pytest.approx(one.loc["step"]["loss"], rel=1e-6)  # other episodes than one worker's
    assert validation.loc[1, "validation_loss"] == pytest.approx(float(after), rel=1e-9)
    assert validation.loc[1, "validation_loss"] != pytest.approx(validation.loc[0, "validation_loss"], rel=1e-6)
    pd.testing.assert_frame_equal(one.loc[["validation"]].iloc[:1], two.loc[["validation"]].iloc[:1])


@pytest.mark.parametrize("key, value, message", [
    ("kind", "adam", r"polish.kind must be one of \['none', 'gradient'\], got 'adam'"),
    ("loss", "mse", r"polish.loss must be one of \['log', 'compensation', 'power'\], got 'mse'"),
    ("iterations", 0, "polish.iterations must be an integer >= 1"),
    ("workers", 0, "polish.workers must be an integer >= 1, got 0"),
    ("lr", -1e-4, "polish.lr must be a finite number > 0"),
    ("max_error", float("nan"), "polish.max_error must be a finite number > 0"),
    ("power", 0.0, r"polish.power must be a number in \(0, 1\], got 0.0"),
    ("power", float("nan"), r"polish.power must be a number in \(0, 1\], got nan"),
    ("settle_s", 30.0, r"polish.settle_s must be a number in \[0, polish.horizon_s = 30.0\) s"),
])
def test_bad_polish_settings_are_refused_by_key(key, value, message):
    with pytest.raises(ValueError, match=message):
        PolishConfig(**{"kind": "gradient", key: value})


TINY = ["train.total_frames=800", "train.envs=2", "train.frames_per_batch=200", "train.init_random_frames=200",
        "train.eval_every=800", "train.checkpoint_every=400", "validation.duration=60", "final.duration=100",
        "progress=false", "threads=1", "env.episode_steps=300"]
POLISH = ["polish=gradient", "polish.iterations=2", "polish.envs=2", "polish.horizon_s=6", "polish.settle_s=1",
          "polish.validate_every=1"]


def test_ahc_train_polishes_before_the_updates_and_validates_the_polished_actor(tmp_path):
    out = tmp_path / "run"
    proc = run_app("train", f"hydra.run.dir={out}", *TINY, *POLISH, "train_plant=robust", "agent=ddpg_error",
                   "agent.init_policy=builtin:ddpg", "agent.actor_warmup=100000")
    assert proc.returncode == 0, proc.stderr
    table = pd.read_csv(out / "polish.csv")
    assert list(table["stage"]) == ["validation", "step", "validation", "step", "validation"]
    validation = pd.read_csv(out / "validation.csv")
    assert sorted(set(validation["frames"])) == [0, 800]  # the polished actor first, then after 800 frames
    first = validation[validation["frames"] == 0]["compensation_pct"].to_numpy()
    last = validation[validation["frames"] == 800]["compensation_pct"].to_numpy()
    np.testing.assert_allclose(first, last)  # the actor did not move in the critic's warm-up: the polished one
    import json
    assert json.loads((out / "policy" / "policy.json").read_text())["polish"]["iterations"] == 2
    alone = tmp_path / "alone"  # the same polish without the RL frames: its policy is the polished actor
    proc = run_app("train", f"hydra.run.dir={alone}", *TINY, *POLISH, "train_plant=robust", "agent=ddpg_error",
                   "agent.init_policy=builtin:ddpg", "train.total_frames=0")
    assert proc.returncode == 0, proc.stderr
    pd.testing.assert_frame_equal(pd.read_csv(alone / "polish.csv"), table)
    only = pd.read_csv(alone / "validation.csv")
    assert set(only["frames"]) == {0} and len(pd.read_csv(alone / "learning_curve.csv")) == 0
    np.testing.assert_array_equal(only["compensation_pct"].to_numpy(), first)
    assert (alone / "policy" / "policy.onnx").is_file() and (alone / "metrics.csv").is_file()
    framed = tmp_path / "framed"  # 3 frames of which the older carry the heave only, started from the one-frame
    proc = run_app("train", f"hydra.run.dir={framed}", *TINY, *POLISH, "train_plant=robust", "agent=ddpg_error",
                   "agent.init_policy=builtin:ddpg", "agent.actor_warmup=100000", "agent.history=3",
                   "agent.history_inputs=heave")  # policy: its first validation is the same
    assert proc.returncode == 0, proc.stderr
    start = [pd.read_csv(run / "polish.csv").iloc[0]["validation_loss"] for run in (out, framed)]
    assert start[1] == pytest.approx(start[0], rel=1e-6)
    observed = json.loads((framed / "policy" / "policy.json").read_text())["observation"]
    assert observed["history"] == 3 and observed["history_inputs"] == "heave"
    bad = run_app("train", f"hydra.run.dir={tmp_path / 'bad'}", *TINY, *POLISH, "noise=high", "estimator=kalman")
    assert bad.returncode != 0 and "this run sets estimator=kalman" in bad.stderr
