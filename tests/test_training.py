"""CI smoke training: DDPG and TD3 for a tiny budget, checkpoints, kill and resume, export, evaluation."""

import json
import signal
import subprocess
import sys
import time
from dataclasses import replace

import numpy as np
import onnxruntime
import pandas as pd
import pytest
import torch
from tensordict import TensorDict
from torchrl.checkpoint import Checkpoint

from ahc.agents import AgentConfig, DeterministicPolicy, load_policy, make_agent
from ahc.agents.export import export_policy, resolve_policy_path
from ahc.envs.observation import ObservationLayout

from conftest import run_app

TINY = [
    "train.total_frames=1600", "train.envs=2", "train.frames_per_batch=200", "train.init_random_frames=200",
    "train.eval_every=800", "train.checkpoint_every=400", "validation.duration=60", "final.duration=100",
    "progress=false", "threads=1", "env.episode_steps=300",
]


def _train(out, *overrides, wait=True):
    """ahc-train in this process (wait) or, to be killed, in a child process (wait=False)."""
    argv = [f"hydra.run.dir={out}", *TINY, *overrides]
    if not wait:
        return subprocess.Popen([sys.executable, "-m", "ahc.apps.train", *argv], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
    return run_app("train", *argv)


@pytest.mark.parametrize("agent", ["ddpg", "td3", "sac"])
def test_smoke_training_writes_a_policy_the_evaluation_loads(tmp_path, agent):
    out = tmp_path / agent
    proc = _train(out, f"agent={agent}")
    assert proc.returncode == 0, proc.stderr
    curve = pd.read_csv(out / "learning_curve.csv")
    assert len(curve) == 2 * (800 // 300)  # 2 envs x 800 steps, episodes of 300 steps
    assert np.isfinite(curve["reward"]).all() and (curve["steps"] == 300).all()
    assert curve["reward_mean30"].iloc[-1] == pytest.approx(curve["reward"].mean())
    losses = pd.read_csv(next((out / "logs").rglob("loss_actor.csv")), header=None)
    assert np.isfinite(losses[1]).all()
    validation = pd.read_csv(out / "validation.csv")
    assert sorted(validation["frames"].unique()) == [800, 1600]
    metrics = pd.read_csv(out / "metrics.csv")
    assert list(metrics["sea_state"]) == ["slight", "moderate", "rough", "very_rough"]
    assert (metrics["controller"] == agent).all()
    meta = json.loads((out / "policy" / "policy.json").read_text())
    assert (meta["dt"], meta["n_substeps"], meta["u_max"], meta["agent"]) == (0.1, 10, 10.0, agent)
    # policy.onnx, written once at the end, is the selected policy: onnxruntime gives the .pt2's actions
    obs = np.random.default_rng(0).normal(0, 0.5, (64, 4)).astype(np.float32)
    session = onnxruntime.InferenceSession(str(out / "policy" / "policy.onnx"), providers=["CPUExecutionProvider"])
    pt2 = torch.export.load(out / "policy" / "policy.pt2").module()
    with torch.no_grad():
        np.testing.assert_allclose(session.run(["action"], {"observation": obs})[0], pt2(torch.from_numpy(obs)).numpy(),
                                   atol=1e-5)
    assert meta["onnx"]["n_obs"] == 4 and meta["frames"] == validation.loc[
        validation["sea_state"] == "moderate"].sort_values("compensation_pct").iloc[-1]["frames"]
    # the evaluation app runs the exported policy and reproduces the training app's final numbers
    ev = run_app("evaluate", f"hydra.run.dir={tmp_path / 'eval'}", "controller=policy",
                 f"controller.path={out / 'policy'}", "waves.duration=100", "seeds=[2000]", "traces=false", "threads=1")
    assert ev.returncode == 0, ev.stderr
    evaluated = pd.read_csv(tmp_path / "eval" / "metrics.csv")
    np.testing.assert_allclose(evaluated["compensation_pct"], metrics["compensation_pct"], rtol=1e-6)
    np.testing.assert_allclose(evaluated["oracle_pct"], metrics["oracle_pct"], rtol=1e-6)  # same histories


def test_training_on_every_sea_and_heading_with_history_and_drive(tmp_path):
    """train_seas=all_seas, 3 frames of history with the drive's signals, validation at two headings:
    pool.csv, the validation per sea and heading (validation.csv and learning_curve.rrd), the layout in
    policy.json, and ahc-evaluate rebuilding the same input (the final numbers reproduced)."""
    import rerun as rr

    out = tmp_path / "allsea"
    proc = _train(out, "agent=ddpg_error", "agent.history=3", "env.observe_drive=true", "train_seas=all_seas",
                  "train_seas.seas=[moderate,very_rough]", "train.pool_records=6", "train.pool_duration=400",
                  "train.select_on=all",
                  "validation.headings=[135,90]", "final.headings=[90]", "~sea_state.slight", "~sea_state.rough")
    assert proc.returncode == 0, proc.stderr
    pool = pd.read_csv(out / "pool.csv")
    assert len(pool) == 6 and pool["heading_deg"].between(90, 180).all() and pool["z_rms_m"].gt(0).all()
    validation = pd.read_csv(out / "validation.csv")
    assert len(validation) == 2 * 2 * 2 and set(validation["heading_deg"]) == {135.0, 90.0}
    best = validation.groupby("frames")["compensation_pct"].mean().idxmax()  # select_on=all: the mean of every run
    meta = json.loads((out / "policy" / "policy.json").read_text())
    assert meta["frames"] == best and meta["observation"] == {"preview": 0, "drive": True, "history": 3, "base": False,
                                                           "pressure": False, "history_inputs": "all", "width": 18}
    assert meta["onnx"]["n_obs"] == 18 and meta["trained_on"]["kind"] == "random"
    entities = {c.entity_path for c in rr.chunk.RrdReader(out / "learning_curve.rrd").stream()}
    assert {"/validation/moderate/90deg", "/validation/very_rough/135deg", "/learning/reward"} <= entities
    metrics = pd.read_csv(out / "metrics.csv")
    assert list(metrics["heading_deg"]) == [90.0, 90.0]
    ev = run_app("evaluate", f"hydra.run.dir={tmp_path / 'eval'}", "controller=policy",
                 f"controller.path={out / 'policy'}", "waves.duration=100", "seeds=[2000]", "traces=false", "threads=1",
                 "ship.heading_deg=90", "~sea_state.slight", "~sea_state.rough")
    assert ev.returncode == 0, ev.stderr
    evaluated = pd.read_csv(tmp_path / "eval" / "metrics.csv")
    np.testing.assert_allclose(evaluated["compensation_pct"], metrics["compensation_pct"], rtol=1e-6)


def test_a_residual_policy_on_the_lqi_trains_and_is_evaluated_with_its_law(tmp_path):
    """agent.base=lqi: policy.json records the law (its tuning at the policy's step) and the base channel,
    the ONNX program takes it, and ahc-evaluate, rebuilding the law from policy.json, reproduces the final
    numbers; a policy.json whose law is missing is refused."""
    out = tmp_path / "residual"
    proc = _train(out, "agent=ddpg_error", "agent.base=lqi", "env.observe_drive=true", "ship.heading_deg=90",
                  "~sea_state.slight", "~sea_state.rough", "train.sea_state=very_rough", "train.select_on=very_rough")
    assert proc.returncode == 0, proc.stderr
    validation = pd.read_csv(out / "validation.csv")
    assert sorted(validation["frames"].unique()) == [0, 800, 1600]  # the start (the law) is a candidate
    meta = json.loads((out / "policy" / "policy.json").read_text())
    assert meta["base"]["kind"] == "lqi" and meta["base"]["dt"] == 0.1 and meta["base"]["q_i"] == 1.0e4
    assert meta["observation"]["base"] and meta["onnx"]["n_obs"] == 7
    metrics = pd.read_csv(out / "metrics.csv")
    args = [f"controller.path={out / 'policy'}", "waves.duration=100", "seeds=[2000]", "traces=false", "threads=1",
            "ship.heading_deg=90", "~sea_state.slight", "~sea_state.rough"]
    ev = run_app("evaluate", f"hydra.run.dir={tmp_path / 'eval'}", "controller=policy", *args)
    assert ev.returncode == 0, ev.stderr
    evaluated = pd.read_csv(tmp_path / "eval" / "metrics.csv")
    np.testing.assert_allclose(evaluated["compensation_pct"], metrics["compensation_pct"], rtol=1e-6)
    (out / "policy" / "policy.json").write_text(json.dumps({**meta, "base": None}))
    ev = run_app("evaluate", f"hydra.run.dir={tmp_path / 'eval2'}", "controller=policy", *args)
    assert ev.returncode != 0 and "base" in ev.stderr


def test_training_after_imitating_the_mpc_starts_from_the_imitated_actor(tmp_path):
    """imitation=mpc: DAgger's table (the teacher's rollout first, then the actor's), the imitated actor validated
    at frame 0 as the first candidate, policy.json records the imitation, ahc-evaluate reproduces the final
    numbers. The closed loops run in two processes (imitation.workers, one history each)."""
    out = tmp_path / "imitated"
    start = time.perf_counter()
    proc = _train(out, "agent=td3_error", "env.observe_drive=true", "imitation=mpc", "imitation.records=2",
                  "imitation.duration=60", "imitation.iterations=2", "imitation.epochs=2", "imitation.workers=2",
                  "train.total_frames=800",
                  "train.eval_every=800", "agent.actor_warmup=1000")
    wall = time.perf_counter() - start
    assert proc.returncode == 0, proc.stderr
    table = pd.read_csv(out / "imitation.csv")
    assert table["followed"].tolist() == ["teacher", "actor"] and table["pairs"].tolist() == [1202, 2404]
    # timing.csv: every phase in order, the imitation's own iterations inside its phase, the whole inside the call
    timing = pd.read_csv(out / "timing.csv").set_index("phase")["seconds"]
    assert timing.index.tolist() == ["pool", "imitation", "polish", "trainer", "learning_curve", "final_report"]
    assert (timing >= 0).all() and timing["imitation"] >= table["seconds"].sum() and timing.sum() <= wall
    validation = pd.read_csv(out / "validation.csv")
    assert sorted(validation["frames"].unique()) == [0, 800]
    first = validation[validation["frames"] == 0]["compensation_pct"].to_numpy()
    after = validation[validation["frames"] == 800]["compensation_pct"].to_numpy()
    np.testing.assert_allclose(after, first, rtol=1e-6)  # the actor's warm-up: only the critic learnt
    meta = json.loads((out / "policy" / "policy.json").read_text())
    assert meta["imitation"]["kind"] == "dagger" and meta["imitation"]["teacher"]["preview"] == "predicted"
    assert meta["frames"] == 0
    metrics = pd.read_csv(out / "metrics.csv")
    ev = run_app("evaluate", f"hydra.run.dir={tmp_path / 'eval'}", "controller=policy",
                 f"controller.path={out / 'policy'}", "waves.duration=100", "seeds=[2000]", "traces=false", "threads=1")
    assert ev.returncode == 0, ev.stderr
    evaluated = pd.read_csv(tmp_path / "eval" / "metrics.csv")
    np.testing.assert_allclose(evaluated["compensation_pct"], metrics["compensation_pct"], rtol=1e-6)


def test_training_behind_the_kalman_estimator_is_evaluated_behind_it(tmp_path):
    """noise=high estimator=kalman: the env filters the heave online (its episodes of 30 s pass the first fit
    at 20 s), the validation and the final histories go through the same estimator, policy.json records it,
    and ahc-evaluate behind the same estimator reproduces the final numbers."""
    out = tmp_path / "kalman"
    proc = _train(out, "noise=high", "estimator=kalman", "train.total_frames=800", "train.eval_every=800")
    assert proc.returncode == 0, proc.stderr
    meta = json.loads((out / "policy" / "policy.json").read_text())
    assert meta["estimator"]["kind"] == "kalman" and meta["estimator"]["first_fit_s"] == 20.0
    metrics = pd.read_csv(out / "metrics.csv")
    assert (metrics["controller"] == "ddpg+kalman").all() and (metrics["estimator"] == "kalman").all()
    ev = run_app("evaluate", f"hydra.run.dir={tmp_path / 'eval'}", "controller=policy",
                 f"controller.path={out / 'policy'}", "waves.duration=100", "seeds=[2000]", "traces=false", "threads=1",
                 "noise=high", "estimator=kalman")
    assert ev.returncode == 0, ev.stderr
    evaluated = pd.read_csv(tmp_path / "eval" / "metrics.csv")
    assert (evaluated["controller"] == "ddpg+kalman").all()
    np.testing.assert_allclose(evaluated["compensation_pct"], metrics["compensation_pct"], rtol=1e-6)
    assert "note: the policy was trained behind" not in ev.stdout
    raw = run_app("evaluate", f"hydra.run.dir={tmp_path / 'raw'}", "controller=policy",
                  f"controller.path={out / 'policy'}", "waves.duration=100", "seeds=[2000]", "traces=false",
                  "threads=1", "noise=high", "sea_state=slight")
    assert raw.returncode == 0, raw.stderr
    assert "the policy was trained behind estimator=kalman; this evaluation runs it behind estimator=none" in raw.stdout


@pytest.mark.parametrize("overrides, message", [
    (["estimator=wiener"], "wiener and lowpass run in ahc-evaluate only"),
    (["estimator=kalman", "+env.noise_on=winch"], "env.noise_on = 'winch' contradicts estimator=kalman"),
    (["+env.noise_on=rope"], "env.noise_on must be one of"),
    (["agent=ddpg_error", "agent.init_policy=builtin:ddpg", "env.observe_drive=true"],
     "agent.init_policy = 'builtin:ddpg' has observation"),
    (["agent=ddpg_error", "agent.init_policy=builtin:ddpg", "env.dt=0.05"],
     "agent.init_policy = 'builtin:ddpg' has dt"),
    (["agent.init_policy=builtin:nothing"], "unknown builtin policy 'nothing'"),
    (["imitation=mpc", "agent.base=lqi"], "this run sets agent.base"),
    (["imitation=mpc", "actuator.latency_s=0.05"], "this run sets actuator.latency_s"),
    (["imitation=mpc", "imitation.privileged_s=nan"], "imitation.privileged_s must be a finite number >= 0"),
    (["imitation=mpc", "imitation.teacher.dt=0.05"], "imitation.teacher.dt = 0.05 but this run's env.dt = 0.1"),
    (["imitation=mpc", "imitation.iterations=0"], "imitation.iterations must be an integer >= 1"),
    (["imitation=mpc", "agent=sac"], "imitation fits a deterministic actor"),
    (["train.total_frames=0"], "train.total_frames = 0 trains nothing: it needs a starting policy"),
    (["train.total_frames=-1"], "train.total_frames must be an integer >= 0, got -1"),
    (["agent.critic_plant=true"], "agent.critic_plant tells the critic each episode's drawn plant: it needs"),
    (["agent=td3", "agent.critic_plant=true", "train_plant=robust"], "is for agent.kind ddpg (TorchRL's TD3 loss"),
])
def test_training_refuses_what_it_cannot_train(tmp_path, overrides, message):
    proc = _train(tmp_path / "bad", *overrides)
    assert proc.returncode != 0 and message in proc.stderr, proc.stderr


def test_a_killed_run_resumes_to_the_same_counters_histories_and_plants(tmp_path):
    """Killed and resumed, a robust run ends at the full run's counters, on its validation plants and its final
    histories (the checkpoint's config comes back with sorted keys: in that order the sea states would seed other
    histories and the ranges draw other plants)."""
    robust = ("train_plant=robust", "validation.plants=2")
    full = _train(tmp_path / "full", *robust)
    assert full.returncode == 0, full.stderr
    proc = _train(tmp_path / "killed", *robust, wait=False)
    deadline = time.time() + 300
    while not list((tmp_path / "killed" / "checkpoints").glob("checkpoint-*0800*")):
        assert proc.poll() is None and time.time() < deadline, proc.communicate()
        time.sleep(0.2)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    resumed = _train(tmp_path / "unused", f"resume={tmp_path / 'killed' / 'checkpoints'}")
    assert resumed.returncode == 0, resumed.stderr
    for name in ("full", "killed"):
        assert (tmp_path / name / "metrics.csv").is_file() and (tmp_path / name / "policy" / "policy.pt2").is_file()
    ends = [sorted((tmp_path / n / "checkpoints").glob("checkpoint-*"))[-1].name for n in ("full", "killed")]
    assert ends == ["checkpoint-000000001600"] * 2
    lines = [resumed.stdout.splitlines(), full.stdout.splitlines()]
    counters = [next(line for line in out if line.startswith("frames")).split(";")[0] for out in lines]
    assert counters[0] == counters[1] == "frames 1600, updates 1600, episodes 4"
    pd.testing.assert_frame_equal(*(pd.read_csv(tmp_path / n / "validation_plants.csv") for n in ("full", "killed")))
    final = [pd.read_csv(tmp_path / n / "metrics.csv").set_index("sea_state")["uncompensated_rms_m"]
             for n in ("full", "killed")]
    pd.testing.assert_series_equal(*final)


def test_exported_policy_gives_the_actors_actions(tmp_path):
    agent = make_agent(AgentConfig(obs_scale=(0.3, 0.3, 0.5, 0.5)), 10.0, 2)
    obs = torch.randn(64, 4)
    expected = agent.actor(TensorDict({"observation": obs}, [64]))["action"]
    snapshot = agent.policy()
    assert isinstance(snapshot, DeterministicPolicy)
    torch.testing.assert_close(snapshot(obs), expected, rtol=1e-5, atol=1e-5)
    export_policy(snapshot, tmp_path / "policy", {"dt": 0.1, "n_substeps": 10, "u_max": 10.0})
    loaded, meta = load_policy(tmp_path / "policy")
    torch.testing.assert_close(loaded(obs), expected, rtol=1e-5, atol=1e-5)
    assert loaded(obs[:1]).shape == (1, 1)  # any batch size
    exported = torch.export.load(tmp_path / "policy" / "policy.pt2").module()  # without ahc's loader
    torch.testing.assert_close(exported(obs), expected, rtol=1e-5, atol=1e-5)
    with pytest.raises(FileNotFoundError, match="controller.path: no policy.pt2"):
        load_policy(tmp_path)


def test_init_policy_starts_the_actor_and_its_target_as_the_exported_policy():
    """agent.init_policy: the shipped ddpg's function (its exported program) in the TorchRL actor, the
    target actor and the snapshot, on observations of every sea's size; another layout or biases refused."""
    policy, _ = load_policy("builtin:ddpg")
    cfg = AgentConfig(features="error", obs_scale=(0.01, 0.01, 0.5, 0.5), gamma=0.95, actor_bias=False)
    agent = make_agent(cfg, 10.0, 2, init_policy=policy)
    obs = torch.randn(256, 4, generator=torch.Generator().manual_seed(0)) * torch.tensor([0.3, 0.3, 1.0, 1.0])
    with torch.no_grad():
        expected = policy(obs)
        actor = agent.actor(TensorDict({"observation": obs}, [256]))["action"]
        with agent.loss.target_actor_network_params.to_module(agent.loss.actor_network):
            target = agent.loss.actor_network(TensorDict({"observation": obs}, [256]))["action"]
    assert expected.abs().max() > 1.0  # the policy acts: not a zero function matched by a zero actor
    for got in (actor, target, agent.policy()(obs)):
        torch.testing.assert_close(got, expected, rtol=1e-4, atol=1e-5)
    with pytest.raises(ValueError, match="agent.init_policy: layer 0"):
        make_agent(cfg, 10.0, 2, layout=ObservationLayout(drive=True), init_policy=policy)
    with pytest.raises(ValueError, match="agent.init_policy: the policy's actor has biases"):
        biased = make_agent(AgentConfig(obs_scale=(0.3, 0.3, 0.5, 0.5)), 10.0, 2).policy()
        make_agent(cfg, 10.0, 2, init_policy=biased)


def test_a_one_frame_policy_starts_an_actor_of_more_frames_as_itself():
    """with_older_inputs: session 22's robust policy (one frame of 7 channels, with its linear path) widened to 4
    frames gives its own command whatever the 3 older frames hold, in the widened snapshot and in a 4-frame actor
    started from it; the older frames' weights are zero (they are what the widened actor then learns)."""
    from ahc.agents.networks import with_older_inputs

    policy, meta = load_policy(resolve_policy_path("builtin:ddpg_robust") / "init")
    layout = ObservationLayout(drive=True, pressure=True, history=4)
    widened = with_older_inputs(policy, 3 * layout.frame, meta["u_max"])
    g = torch.Generator().manual_seed(3)
    newest = torch.randn(128, layout.frame, generator=g) * 0.3
    older = torch.randn(128, 3 * layout.frame, generator=g) * 3.0
    obs = torch.cat([older, newest], 1)
    cfg = AgentConfig(features="error", obs_scale=(0.01, 0.01, 0.5, 0.5), actor_bias=False, actor_skip=True,
                      history=4)
    agent = make_agent(cfg, 10.0, 2, layout=layout, init_policy=widened)
    with torch.no_grad():
        expected = policy(newest)
        actor = agent.actor(TensorDict({"observation": obs}, [128]))["action"]
    assert expected.abs().max() > 1.0
    torch.testing.assert_close(widened(obs), expected, rtol=0, atol=1e-6)
    torch.testing.assert_close(actor, expected, rtol=1e-4, atol=1e-5)
    assert float(widened.w0[: 3 * layout.frame].abs().max()) == 0.0 and widened.w0.shape[0] == layout.width


@pytest.mark.parametrize("inputs, kept", [("heave", (2, 3)), ("rope", (0, 1))])
def test_a_heave_or_rope_history_reads_only_those_two_channels_of_the_older_frames(inputs, kept):
    """agent.history_inputs=heave (rope): with random weights, changing every channel of the 3 older frames but
    the MRU's heave and rate, channels 2 and 3 of a frame (the rope's z_w - r and its rate, channels 0 and 1),
    leaves the actor's command before its tanh (and its exported snapshot's command) unchanged, and changing
    either kept channel of the oldest frame changes it; the snapshot's first layer and linear path are zero on the
    unread inputs, the snapshot started again as an actor gives its command, and a policy that reads them is
    refused."""
    from ahc.agents.networks import load_actor_weights, make_actor

    layout = ObservationLayout(drive=True, pressure=True, history=4, history_inputs=inputs)
    assert layout.unread == [h * 7 + c for h in range(3) for c in range(7) if c not in kept]
    actor = make_actor(10.0, (0.01, 0.01, 0.5, 0.5), hidden=(32, 32), layout=layout, features="error", skip=True)
    g = torch.Generator().manual_seed(4)
    with torch.no_grad():
        for p in actor.parameters():
            p.copy_(torch.randn(p.shape, generator=g) * 0.3)
    obs = torch.randn(64, layout.width, generator=g) * torch.tensor([0.02, 0.02, 0.5, 0.5, 0.3, 0.3, 0.1] * 4)
    other = obs.clone()
    other[:, layout.unread] += torch.randn(64, len(layout.unread), generator=g)
    moved = [obs.clone() for _ in kept]
    for o, c in zip(moved, kept):
        o[:, c] += 0.01  # the oldest frame's kept channel [m or m/s]
    run = lambda o: actor(TensorDict({"observation": o}, [64]))  # noqa: E731
    snapshot = DeterministicPolicy.from_actor(actor, 10.0)
    with torch.no_grad():
        out = run(obs)
        u, param = out["action"], out["param"]
        torch.testing.assert_close(run(other)["param"], param, rtol=0, atol=0)
        assert all(float((run(o)["param"] - param).abs().min()) > 1e-4 for o in moved)
        torch.testing.assert_close(snapshot(obs), u, rtol=1e-4, atol=1e-5)
        torch.testing.assert_close(snapshot(other), snapshot(obs), rtol=0, atol=0)
    assert float(snapshot.w0[layout.unread].abs().max()) == 0.0 and float(snapshot.skip[layout.unread].abs().max()) == 0
    again = make_actor(10.0, (0.01, 0.01, 0.5, 0.5), hidden=(32, 32), layout=layout, features="error", skip=True)
    load_actor_weights(again, snapshot)
    with torch.no_grad():
        torch.testing.assert_close(again(TensorDict({"observation": obs}, [64]))["action"], u, rtol=1e-4, atol=1e-5)
    every = make_actor(10.0, (0.01, 0.01, 0.5, 0.5), hidden=(32, 32), layout=replace(layout, history_inputs="all"),
                       features="error", skip=True)
    with torch.no_grad():
        for p in every.parameters():
            p.copy_(torch.randn(p.shape, generator=g) * 0.3)
    refused = r"reads channels of older history frames .* \(agent.history_inputs; before session 29 heave kept"
    with pytest.raises(ValueError, match=refused):
        load_actor_weights(again, DeterministicPolicy.from_actor(every, 10.0))


def test_every_shipped_policy_reads_only_the_channels_its_record_names():
    """For every shipped policy the first layer and linear path of its program are zero on the inputs its
    policy.json's layout leaves unread, and ddpg_robust (history_inputs rope) reads the rope's channels of its
    older frames: recorded as heave (channels 2 and 3) it would read inputs its record leaves out."""
    from ahc.agents.export import builtin_policies

    for name in builtin_policies():
        policy, meta = load_policy(resolve_policy_path(f"builtin:{name}"))
        layout, buffers = ObservationLayout.from_meta(meta), dict(policy.named_buffers())
        for key in ("w0", "skip"):
            w = buffers.get(key)
            if w is not None:
                assert w.shape[0] == layout.width, (name, key)
                assert float(w[layout.unread].abs().sum()) == 0.0, (name, key)
    policy, meta = load_policy(resolve_policy_path("builtin:ddpg_robust"))
    layout = ObservationLayout.from_meta(meta)
    assert layout.history_inputs == "rope" and layout.history == 16
    older_rope = [h * layout.frame + c for h in range(layout.history - 1) for c in (0, 1)]
    assert float(dict(policy.named_buffers())["w0"][older_rope].abs().max()) > 0.0


@pytest.mark.parametrize("kind", ["ddpg", "sac"])
def test_a_bias_free_actor_is_positively_homogeneous(kind):
    """agent.actor_bias=false: before the tanh, u(s obs) = s u(obs) for s > 0, in the TorchRL actor
    and in its exported snapshot (whose biases are zeros); with biases it is not."""
    cfg = AgentConfig(kind=kind, features="error", obs_scale=(0.01, 0.01, 0.5, 0.5), actor_bias=False)
    agent = make_agent(cfg, 10.0, 2)
    obs = 1e-3 * torch.randn(64, 4)
    snapshot = agent.policy()

    def pre_tanh(o):
        return torch.atanh(snapshot(o) / 10.0)

    torch.testing.assert_close(pre_tanh(3 * obs), 3 * pre_tanh(obs), rtol=1e-4, atol=1e-7)
    if kind == "ddpg":  # the snapshot folds the feature scales into its first layer: equal in float64
        agent.actor.double()
        obs64 = obs.double()
        actions = agent.actor(TensorDict({"observation": obs64}, [64]))["action"]
        torch.testing.assert_close(agent.policy()(obs64), actions, rtol=1e-12, atol=1e-15)
    biased = make_agent(AgentConfig(kind=kind, features="error", obs_scale=(0.01, 0.01, 0.5, 0.5)), 10.0, 2).policy()
    assert not torch.allclose(biased(3 * obs), 3 * biased(obs), rtol=1e-2)


def test_agent_config_refuses_bad_values_by_name():
    with pytest.raises(ValueError, match=r"agent.kind must be one of \[.ddpg., .td3., .sac.\]"):
        AgentConfig(kind="ppo")
    with pytest.raises(ValueError, match="agent.gamma"):
        AgentConfig(gamma=1.5)
    with pytest.raises(ValueError, match="agent.actor_bias must be true or false"):
        AgentConfig(actor_bias="no")
    with pytest.raises(ValueError, match="agent.actor_out_init must be null or a finite number > 0"):
        AgentConfig(actor_out_init=0.0)
    for bad in ([], [256, 0], [64.5], 128):
        with pytest.raises(ValueError, match="agent.actor_hidden must be a non-empty list of integers >= 1"):
            AgentConfig(actor_hidden=bad)
    with pytest.raises(ValueError, match="agent.actor_skip must be true or false"):
        AgentConfig(actor_skip=1)
    with pytest.raises(ValueError, match="agent.actor_skip .* ddpg or td3, got 'sac'"):
        AgentConfig(kind="sac", actor_skip=True)


def test_actor_hidden_sets_the_actors_widths_and_the_export_keeps_them():
    agent = make_agent(AgentConfig(actor_hidden=(64, 32, 16)), 10.0, 1)
    widths = [m.out_features for m in agent.actor[0].module.modules() if isinstance(m, torch.nn.Linear)]
    assert widths == [64, 32, 16, 1]
    obs = torch.randn(5, 4)
    action = agent.actor(TensorDict({"observation": obs}, batch_size=[5]))["action"]
    torch.testing.assert_close(agent.policy()(obs), action, rtol=1e-5, atol=1e-5)


def test_the_actor_skip_path_starts_at_zero_and_every_copy_of_the_actor_computes_it(tmp_path):
    """agent.actor_skip: at the start the actor is the plain MLP's function (the same seed, the linear path at
    zero); with the path set, the snapshot, the exported program, the ONNX file and an actor started from the
    export (agent.init_policy) compute one function, the feature map folded into the path as into the first
    layer. An actor without the path is refused the policy's weights, naming the key."""
    from ahc.agents.networks import LinearSkip, load_actor_weights

    layout = ObservationLayout(preview=3, drive=True)
    cfg = dict(kind="td3", features="error", obs_scale=(0.01, 0.01, 0.5, 0.5), actor_hidden=(32, 16))
    obs = 0.3 * torch.randn(64, layout.width, generator=torch.Generator().manual_seed(1))
    act = lambda actor: actor(TensorDict({"observation": obs}, [64]))["action"].detach()  # noqa: E731
    torch.manual_seed(0)
    plain = make_agent(AgentConfig(**cfg), 10.0, 1, layout=layout)
    torch.manual_seed(0)
    skip = make_agent(AgentConfig(**cfg, actor_skip=True), 10.0, 1, layout=layout)
    torch.testing.assert_close(act(skip.actor), act(plain.actor), atol=0, rtol=0)
    core = skip.actor[0].module[1]
    assert isinstance(core, LinearSkip)
    with torch.no_grad():
        core.linear.weight.normal_(generator=torch.Generator().manual_seed(2))
    u = act(skip.actor)
    assert float((u - act(plain.actor)).abs().max()) > 0.1  # the path changes the command
    snap = skip.policy()
    torch.testing.assert_close(snap(obs), u, atol=1e-5, rtol=0)
    meta = {"dt": 0.1, "n_substeps": 10, "u_max": 10.0, "observation": {"preview": 3, "drive": True, "history": 1}}
    export_policy(snap, tmp_path, meta)
    program, _ = load_policy(tmp_path)
    torch.testing.assert_close(program(obs), u, atol=1e-5, rtol=0)
    onnx = onnxruntime.InferenceSession(str(tmp_path / "policy.onnx"))
    onnx_u = onnx.run(["action"], {"observation": obs.numpy()})[0]
    np.testing.assert_allclose(onnx_u, u.detach().numpy(), atol=1e-5)
    started = make_agent(AgentConfig(**cfg, actor_skip=True), 10.0, 1, layout=layout, init_policy=program)
    torch.testing.assert_close(act(started.actor), u, atol=1e-5, rtol=0)
    with pytest.raises(ValueError, match=r"agent.init_policy: the policy's actor has a linear skip path, this one "
                                         r"none \(agent.actor_skip\)"):
        load_actor_weights(make_agent(AgentConfig(**cfg), 10.0, 1, layout=layout).actor, program)


def test_actor_out_init_sets_the_output_layers_range():
    layer = make_agent(AgentConfig(actor_out_init=3e-3), 10.0, 1).actor[0].module[1][-1]
    assert layer.weight.abs().max() <= 3e-3 and layer.bias.abs().max() <= 3e-3
    assert make_agent(AgentConfig(), 10.0, 1).actor[0].module[1][-1].weight.abs().max() > 3e-3  # PyTorch's default
    with pytest.raises(ValueError, match="agent.obs_scale must be 4 finite numbers > 0"):
        make_agent(AgentConfig(obs_scale=(1.0, 0.0, 1.0, 1.0)), 10.0, 1)


def test_pool_scale_multiplies_each_training_history_by_its_own_gain():
    """[1, 1] leaves the sea as it is; [lo, hi] scales each record (heave, rate and preview together)
    by one gain in [lo, hi], log-uniform: the records are proportional to the unscaled ones."""
    from ahc.agents.pool import training_pool
    from ahc.agents.training import TrainConfig
    from ahc.config import build_heave_model
    from ahc.ocean.sea_distribution import TrainingSeas
    from ahc.ocean.spectra import PAPER_SEA_STATES
    from ahc.prediction.preview import PreviewConfig

    model = build_heave_model(PAPER_SEA_STATES["moderate"], {}, {})
    preview = PreviewConfig(steps=3, stride=2)

    def pool(**train):
        cfg = TrainConfig(pool_records=64, pool_duration=50.0, **train)
        return training_pool(TrainingSeas(), PAPER_SEA_STATES, model, cfg, 0.1, 0, preview, 1.125)[0]._zz

    base, scaled = pool(), pool(pool_scale=[0.5, 3.0])
    gain = scaled[..., 0].abs().amax(1) / base[..., 0].abs().amax(1)
    torch.testing.assert_close(scaled, base * gain[:, None, None], rtol=1e-5, atol=1e-7)
    assert gain.min() >= 0.5 and gain.max() <= 3.0 and gain.max() / gain.min() > 3  # spread over the range
    log_gain = gain.log()  # log-uniform on [log 0.5, log 3]: its mean is the midpoint
    assert abs(log_gain.mean().item() - 0.5 * (np.log(0.5) + np.log(3.0))) < 3 * 0.52 / np.sqrt(64)
    for bad in ([2.0, 1.0], [0.0, 1.0], [1.0], [1.0, float("inf")]):
        with pytest.raises(ValueError, match=r"train.pool_scale must be \[lo, hi\] with 0 < lo <= hi"):
            TrainConfig(pool_scale=bad)


def test_training_with_the_sensor_and_the_drive_late_is_evaluated_with_them(tmp_path):
    """sensor.latency_s=0.1 (a step), sensor.scale=0.95 and actuator.latency_s=0.05 (five sub-steps): the env
    trains with them, policy.json and metrics.csv record them, and ahc-evaluate with the same keys reproduces
    the final numbers (its own exact sensed seas, the same as ahc-train's held-out ones)."""
    out = tmp_path / "late"
    keys = ["sensor.latency_s=0.1", "sensor.scale=0.95", "actuator.latency_s=0.05"]
    proc = _train(out, *keys, "train.total_frames=800", "train.eval_every=800")
    assert proc.returncode == 0, proc.stderr
    meta = json.loads((out / "policy" / "policy.json").read_text())
    assert meta["sensor"] == {"latency_s": 0.1, "scale": 0.95} and meta["actuator"] == {"latency_s": 0.05}
    metrics = pd.read_csv(out / "metrics.csv")
    assert (metrics[["sensor_latency_s", "sensor_scale", "actuator_latency_s"]] == [0.1, 0.95, 0.05]).all().all()
    ev = run_app("evaluate", f"hydra.run.dir={tmp_path / 'eval'}", "controller=policy",
                 f"controller.path={out / 'policy'}", "waves.duration=100", "seeds=[2000]", "traces=false", "threads=1",
                 *keys)
    assert ev.returncode == 0, ev.stderr
    evaluated = pd.read_csv(tmp_path / "eval" / "metrics.csv")
    np.testing.assert_allclose(evaluated["compensation_pct"], metrics["compensation_pct"], rtol=1e-6)
    bad = _train(tmp_path / "bad", "actuator.latency_s=0.015")
    assert bad.returncode != 0 and "actuator.latency_s = 0.015 s is not a multiple" in bad.stderr
    mru = _train(tmp_path / "mru", "sensor=mru")
    assert mru.returncode != 0 and "the env's sensor is sensor=ideal" in mru.stderr


def test_a_critic_told_the_plant_learns_from_each_transitions_own_plant(tmp_path):
    """agent.critic_plant=true: the critic's state branch takes the observation and the drawn keys, its value
    depends on the plant and it refuses to run without one, so ahc-train's updates ran on the replayed transitions'
    plants; the actor and its export see only the observation."""
    agent = make_agent(AgentConfig(critic_plant=True), 10.0, 2, plant_keys=3)
    critic = agent.loss.value_network
    assert critic.in_keys == ["observation", "action", "plant"] and critic.module.state[0].in_features == 4 + 3
    n = 64
    td = TensorDict({"observation": torch.randn(n, 4), "action": torch.randn(n, 1), "plant": torch.zeros(n, 3)}, [n])
    q0 = critic(td.clone())["state_action_value"]
    q1 = critic(td.clone().set("plant", torch.ones(n, 3)))["state_action_value"]
    assert (q0 - q1).abs().max() > 1e-4
    with pytest.raises(ValueError, match="the critic takes 3 plant values and was given none"):
        critic.module(td["observation"], td["action"])
    out = tmp_path / "cp"
    proc = _train(out, "train_plant=robust", "agent.critic_plant=true", "train.total_frames=800",
                  "train.eval_every=800")
    assert proc.returncode == 0, proc.stderr
    loss = Checkpoint.read_component(sorted((out / "checkpoints").glob("checkpoint-*"))[-1], "loss")
    weight = next(v for k, v in loss.items() if "value_network" in k and k.endswith("state.0.weight"))
    assert weight.shape[1] == 4 + 6  # the observation and train_plant=robust's six ranges
    assert json.loads((out / "policy" / "policy.json").read_text())["onnx"]["n_obs"] == 4


def test_robust_training_draws_each_episodes_plant_and_selects_on_the_worst(tmp_path):
    """train_plant=robust with validation.plants=2: the training runs on drawn plants (policy.json records the
    ranges and the design model's share), the validation runs on the design model and two drawn plants
    (validation_plants.csv), the selection score is the worst plant's, the policy observes the load pressure
    (its layout recorded), and bad input is refused by its key before any training."""
    out = tmp_path / "robust"
    proc = _train(out, "train_plant=robust", "validation.plants=2", "train.total_frames=1600", "train.eval_every=800",
                  "train_plant.design_share=0.25", "env.observe_pressure=true", "validation.plant_ends=true",
                  *(f"~train_plant.{key}" for key in ("K_oil", "T_w", "sensor_latency_s", "sensor_scale")))
    assert proc.returncode == 0, proc.stderr
    meta = json.loads((out / "policy" / "policy.json").read_text())
    assert meta["train_plant"]["kind"] == "random" and meta["train_plant"]["m"] == [250.0, 10000.0]
    assert meta["train_plant"]["design_share"] == 0.25
    assert meta["observation"]["pressure"] and meta["observation"]["width"] == 5
    assert np.isfinite(pd.read_csv(out / "learning_curve.csv")["reward"]).all()
    drawn = pd.read_csv(out / "validation_plants.csv")
    # the Latin hypercube's two, then the ends of the two ranges drawn (no 0 s end: that is the actuator group's)
    assert list(drawn["plant"]) == ["plant_0", "plant_1", "m_lo", "m_hi", "actuator_latency_s_hi"]
    assert drawn["payload_kg"].between(250, 10000).all() and list(drawn["payload_kg"][2:]) == [250, 10000, 1000]
    assert list(drawn["actuator_latency_s"][2:]) == [0, 0, 0.1]
    validation = pd.read_csv(out / "validation.csv")
    moderate = validation[validation["sea_state"] == "moderate"]
    worst = moderate.groupby(["frames", "plant"])["compensation_pct"].mean().groupby("frames").min()
    assert set(validation["plant"]) == {"design", *drawn["plant"]}
    assert meta["frames"] == worst.idxmax() and meta["validation_moderate_pct"] == pytest.approx(worst.max())
    for override, message in ((["train_plant.m=[2000,1000]"], "train_plant.m must be [lo, hi] with lo <= hi"),
                              (["train_plant.design_share=1.5"], "train_plant.design_share must be a number in [0, 1)"),
                              (["train_plant=fixed"], "validation.plants draws its plants from train_plant"),
                              (["validation.plant_ends=2"], "validation.plant_ends must be true or false, got 2"),
                              (["train_plant=fixed", "validation.plants=0", "validation.plant_ends=true"],
                               "validation.plant_ends draws its plants from train_plant")):
        bad = _train(tmp_path / "bad", "train_plant=robust", "validation.plants=2", *override)
        assert bad.returncode != 0 and message in bad.stderr, bad.stderr
