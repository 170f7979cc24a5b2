"""A residual policy on a classical law (``agent.base``): the base command in the observation is the law's
own, in the env and in the evaluation, and a zero residual is the law itself (the compiled `run_law`)."""

import numpy as np
import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.envs import Compose, TransformedEnv

from ahc.agents import AgentConfig, make_agent
from ahc.agents.networks import DeterministicPolicy
from ahc.config import base_law_spec, build_controller, build_heave_model
from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.envs.base_law import BaseLawObservation
from ahc.envs.observation import ObservationLayout, history_transform
from ahc.evaluation.harness import exogenous, run_actor, run_law, synthetic_heave
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.signals import PAPER_NOISE
from ahc.winch import WinchParams

U_MAX = 10.0


def _exo(duration=120.0, noise=None):
    models = {s: build_heave_model(PAPER_SEA_STATES[s], {"heading_deg": 90.0}, {}) for s in ("moderate", "very_rough")}
    seas, seeds, z, zdot = synthetic_heave(models, [4], duration, 0.1, 0.1)
    return exogenous(seas, seeds, z, zdot, 0.1, 0.1, noise)


def _lqi(dt=0.1):
    return build_controller(base_law_spec("lqi", dt, U_MAX), WinchParams())


class BaseOnly(nn.Module):
    """A residual policy whose residual is zero: u = u_max c_base (the observation's last channel)."""

    n_inputs = None

    def __init__(self, width: int, lag: int = 0):
        super().__init__()
        self.n_inputs, self.lag = width, lag
        self.previous = None

    def forward(self, obs):
        now = U_MAX * obs[:, -1:]
        if self.lag:  # a policy fed the base command one step late: what an off-by-one would do
            now, self.previous = (now if self.previous is None else self.previous), now
        return now


@pytest.mark.parametrize("kind", ["lqi", "sliding_mode"])
def test_a_zero_residual_is_the_law_itself_in_the_evaluation(kind):
    """run_actor with the LQI (one state) or the sliding-mode law (static) as base and a zero residual takes the
    compiled kernel's actions of that law, in seas where the command saturates (beam seas, very rough) and with
    measurement noise; one step late fails."""
    exo, law = _exo(noise=PAPER_NOISE["high"]), build_controller(base_law_spec(kind, 0.1, U_MAX), WinchParams())
    assert law.n_states == (1 if kind == "lqi" else 0)
    truth = run_law(law, exo, WinchParams(), 10)
    width = ObservationLayout(base=True).width
    got = run_actor(BaseOnly(width), exo, WinchParams(), 10, U_MAX, base=law, dtype=torch.float64)
    if kind == "lqi":
        assert np.abs(truth.actions).max() == pytest.approx(U_MAX)  # the law saturates: its anti-windup acts
    np.testing.assert_allclose(got.actions, truth.actions, atol=1e-8)
    np.testing.assert_allclose(got.states, truth.states, atol=1e-8)
    late = run_actor(BaseOnly(width, lag=1), exo, WinchParams(), 10, U_MAX, base=law, dtype=torch.float64)
    assert np.abs(late.actions - truth.actions).max() > 0.1


def test_the_anti_windup_sees_the_applied_command():
    """With a residual, the law's state advances with the command applied, clip(u_base + residual): a hand
    recursion of the LQI's one state over the run_actor rollout gives the observation's base channel."""
    exo, law = _exo(60.0), _lqi()

    class Recorder(nn.Module):
        def __init__(self):
            super().__init__()
            self.n_inputs, self.seen = ObservationLayout(base=True).width, []

        def forward(self, obs):
            self.seen.append(obs.clone())
            return (U_MAX * obs[:, -1:] + 3.0).clamp(-U_MAX, U_MAX)  # a constant residual of +3

    rec = Recorder()
    out = run_actor(rec, exo, WinchParams(), 10, U_MAX, base=law, dtype=torch.float64)
    s = np.zeros((exo.z.shape[0], 1))
    for i, obs in enumerate(rec.seen):
        st = out.states[:, i]
        y = np.column_stack([obs[:, :4].numpy(), np.zeros((len(st), 2)), st[:, :2]])
        base = np.array([law.step(s[j], y[j])[0] for j in range(len(st))])
        np.testing.assert_allclose(obs[:, -1].numpy() * U_MAX, base, atol=1e-9)
        u = out.actions[:, i]
        assert np.allclose(u, np.clip(base + 3.0, -U_MAX, U_MAX))
        s = np.array([law.A @ s[j] + law.B @ y[j] + law.F * u[j] + law.b0 for j in range(len(st))])


@pytest.mark.parametrize("kind", ["lqi", "sliding_mode"])
def test_the_env_transform_gives_the_same_base_command_as_the_evaluation(kind):
    """The env with `BaseLawObservation` (and history) under the zero-residual policy takes run_actor's
    actions, through a partial reset of one env (the LQI's state restarts there)."""
    exo, law = _exo(60.0), build_controller(base_law_spec(kind, 0.1, U_MAX), WinchParams())
    b, k = exo.z.shape
    heave = RecordedHeave(torch.as_tensor(exo.z), torch.as_tensor(exo.zdot), 0.1, random_window=False)
    env = HeaveCompensationEnv(heave, EnvConfig(episode_steps=k - 1, initial_state="zero", observe_drive=True),
                               WinchParams(), batch_size=b, dtype=torch.float64, seed=0)
    env = TransformedEnv(env, Compose(BaseLawObservation(law, U_MAX), history_transform(2)))
    width = ObservationLayout(drive=True, base=True, history=2).width
    assert env.observation_spec["observation"].shape[-1] == width
    policy = BaseOnly(width)
    td = env.rollout(k - 1, TensorDictModule(policy, ["observation"], ["action"]), break_when_any_done=False)
    truth = run_actor(BaseOnly(width), exo, WinchParams(), 10, U_MAX, drive=True, history=2, base=law,
                      dtype=torch.float64)
    np.testing.assert_allclose(td["action"][..., 0].numpy(), truth.actions[:, :-1], atol=1e-8)
    # a partial reset restarts that env's law from zero and leaves the other's as it was
    transform = env.transform[0]
    kept = transform.state[1].clone()
    reset = env.reset(td[:, -1]["next"].clone().set("_reset", torch.tensor([[True], [False]])))
    assert transform.state.shape == (b, law.n_states)
    assert bool((transform.state[0] == 0.0).all()) and torch.equal(transform.state[1], kept)
    assert reset["observation"].shape == (b, width)


def test_the_residual_actor_and_its_snapshot_are_one_function():
    """The TorchRL residual actor, its `DeterministicPolicy` snapshot (used for validation and export) agree,
    and at the start (output layer ~ 0) both are the base command."""
    layout = ObservationLayout(drive=True, base=True, history=3)
    agent = make_agent(AgentConfig(base="lqi", actor_out_init=1e-6, actor_bias=False), U_MAX, 2, layout=layout)
    obs = torch.randn(64, layout.width, generator=torch.Generator().manual_seed(0))
    obs[:, -1] = torch.linspace(-1.0, 1.0, 64)
    td = agent.actor(TensorDict({"observation": obs}, [64]))
    snap = DeterministicPolicy.from_actor(agent.actor, U_MAX)
    assert snap.residual
    torch.testing.assert_close(snap(obs), td["action"], atol=1e-5, rtol=0)
    torch.testing.assert_close(td["action"][:, 0], U_MAX * obs[:, -1], atol=1e-3, rtol=0)
    # the straight-through clip: a saturated sum keeps a gradient for the residual
    obs[:, -1] = 1.0
    td = agent.actor(TensorDict({"observation": obs}, [64]))
    td["action"].sum().backward()
    grads = [p.grad for p in agent.actor.parameters() if p.grad is not None]
    assert grads and any(float(g.abs().sum()) > 0 for g in grads)


def test_bad_base_laws_are_refused():
    with pytest.raises(ValueError, match="agent.base"):
        AgentConfig(base="mpc")
    with pytest.raises(ValueError, match="agent.base.*ddpg or td3"):
        AgentConfig(kind="sac", base="lqi")
    with pytest.raises(ValueError, match="base law lqi runs at dt = 0.01"):
        run_actor(BaseOnly(5), _exo(10.0), WinchParams(), 10, U_MAX, base=_lqi(0.01))
