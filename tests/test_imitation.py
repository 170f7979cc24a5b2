"""DAgger from a teacher (`ahc.agents.imitation`): following the MPC teacher is the MPC's own closed loop, the
labels are the teacher's commands in the states the actor visits, and an actor that imitates a law compensates
as the law does."""

import math

import numpy as np
import pytest
import torch
from torch import nn

from ahc.agents.imitation import ImitationConfig, imitate, mpc_teacher, rollout_compensation_pct
from ahc.agents.networks import DeterministicPolicy, make_actor
from ahc.config import base_law_spec, build_controller, build_heave_model
from ahc.controllers.mpc import MPCConfig, ModelPredictiveController
from ahc.controllers.policy import LinearLawModule
from ahc.evaluation.harness import exogenous, run_actor, run_law, run_mpc, synthetic_heave
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.winch import WinchParams

U_MAX = 10.0


def _exo(duration, seeds=(4,), seas=("moderate",), heading=135.0):
    models = {s: build_heave_model(PAPER_SEA_STATES[s], {"heading_deg": heading}, {}) for s in seas}
    names, seeds, z, zdot = synthetic_heave(models, list(seeds), duration, 0.1, 0.1)
    return exogenous(names, seeds, z, zdot, 0.1, 0.1)


class Linear(nn.Module):
    """u = obs @ gain: a fixed actor whose commands are easy to recompute."""

    def __init__(self, gain):
        super().__init__()
        self.register_buffer("gain", torch.as_tensor(gain, dtype=torch.float64)[:, None])
        self.n_inputs = len(gain)

    def forward(self, obs):
        return obs.double() @ self.gain


@pytest.mark.parametrize("sea", ["moderate", "very_rough"])
def test_following_the_mpc_teacher_is_the_mpcs_own_closed_loop(sea):
    """run_actor following mpc_teacher (the MPC with its predicted preview) takes run_mpc's states and actions
    bit for bit in beam seas (in the very rough one the rope limit binds), and what it keeps as the actor's
    observation at t_k is the state at t_k (one step late differs by centimetres). One run at a time: the QP's
    answer to a batch moves in its last bits with the state array's memory layout, and the loop amplifies that."""
    exo = _exo(120.0, seas=(sea,), heading=90.0)
    cfg = MPCConfig(preview="predicted", eps=1e-5)
    truth = run_mpc(ModelPredictiveController(cfg), exo, WinchParams(), 10)
    r = run_actor(Linear([0.0] * 4), exo, WinchParams(), 10, U_MAX, dtype=torch.float64,
                  teacher=mpc_teacher(ModelPredictiveController(cfg), exo), follow=np.ones(1, bool))
    np.testing.assert_array_equal(r.actions, truth.actions)
    np.testing.assert_array_equal(r.states, truth.states)
    np.testing.assert_array_equal(r.teacher_actions, r.actions)
    measured = np.stack([r.states[..., 3], r.states[..., 2], exo.z, exo.zdot], axis=-1)
    np.testing.assert_allclose(r.observations, measured, atol=1e-12)
    assert np.abs(r.observations[:, 1:, 0] - r.states[:, :-1, 3]).max() > 0.01
    if sea == "very_rough":  # the limit binds: the labels saturate
        assert np.abs(truth.actions).max() == pytest.approx(U_MAX)


def test_a_privileged_teacher_sees_the_true_future_over_its_first_seconds_only():
    """mpc_teacher with privileged_s: over the first privileged_s the teacher with the predicted preview is the
    MPC with the perfect preview, bit for bit (its own closed loop followed); after them it is not (the
    predicted preview's MPC takes over), and privileged over the whole history it is the perfect MPC throughout."""
    exo = _exo(120.0, seas=("rough",), heading=90.0)
    predicted, perfect = (MPCConfig(preview=kind, eps=1e-5) for kind in ("predicted", "perfect"))
    truth = run_mpc(ModelPredictiveController(perfect), exo, WinchParams(), 10).actions

    def followed(privileged_s):
        teacher = mpc_teacher(ModelPredictiveController(predicted), exo, privileged_s)
        return run_actor(Linear([0.0] * 4), exo, WinchParams(), 10, U_MAX, dtype=torch.float64, teacher=teacher,
                         follow=np.ones(1, bool)).actions

    np.testing.assert_array_equal(followed(1000.0), truth)  # longer than the history: all of it
    part = followed(80.0)
    np.testing.assert_array_equal(part[:, :800], truth[:, :800])
    assert np.abs(part[:, 800:] - truth[:, 800:]).max() > 0.1


def test_dagger_labels_are_the_teachers_commands_in_the_states_the_actor_visits():
    """Not following: the actor's commands drive the winch and the teacher is asked, at every step, for its
    command in the state the actor reached."""
    exo = _exo(60.0)
    gain = np.array([-1.5, -0.8, 0.0, 0.0])

    def teacher(k, x):
        return -3.0 * (x[:, 3] + exo.z[:, k]) - 2.0 * (x[:, 2] + exo.zdot[:, k]) + 0.1 * k

    r = run_actor(Linear(gain), exo, WinchParams(), 10, U_MAX, dtype=torch.float64, teacher=teacher,
                  follow=np.zeros(1, bool))
    asked = np.stack([teacher(k, r.states[:, k]) for k in range(r.states.shape[1])], axis=1)
    np.testing.assert_allclose(r.teacher_actions, np.clip(asked, -U_MAX, U_MAX), atol=1e-12)
    np.testing.assert_allclose(r.actions, np.clip(r.observations @ gain, -U_MAX, U_MAX), atol=1e-12)
    assert np.abs(r.actions - r.teacher_actions).max() > 1.0


def _law_teacher(law, exo):
    """A static law's command in state x at step k, from the measurements it would get there."""
    module = LinearLawModule(law, torch.float64)

    def teacher(k, x):
        x = torch.as_tensor(x)
        obs = torch.stack([x[:, 3], x[:, 2], torch.as_tensor(exo.z[:, k]), torch.as_tensor(exo.zdot[:, k])], -1)
        return module.command(module.measurements(obs, torch.zeros(len(x), 2, dtype=x.dtype), x)).numpy()

    return teacher


def test_an_actor_imitating_a_law_compensates_as_the_law():
    """DAgger from the sliding-mode law (static, with its saturating switch) on two 300 s moderate seas: on a
    fresh history the actor's compensation is within 1 point of the law's own closed loop (the compiled kernel);
    the first iteration follows the teacher and its rollout is the law's."""
    law = build_controller(base_law_spec("sliding_mode", 0.1, U_MAX), WinchParams())
    train, fresh = _exo(300.0, seeds=(11, 12)), _exo(300.0, seeds=(13,))
    actor = make_actor(U_MAX, (0.01, 0.01, 0.5, 0.5), features="error")

    def run(policy, exo, teacher, follow):
        return run_actor(policy, exo, WinchParams(), 10, U_MAX, teacher=teacher, follow=follow)

    cfg = ImitationConfig(kind="dagger", teacher={"kind": "mpc"}, iterations=3, epochs=15)
    table = imitate(actor, train, lambda exo: _law_teacher(law, exo), run, cfg, U_MAX, 50,
                    torch.Generator().manual_seed(0))
    assert table["followed"].tolist() == ["teacher", "actor", "actor"]
    assert table["pairs"].tolist() == [2 * 3001, 4 * 3001, 6 * 3001]
    own = rollout_compensation_pct(run_law(law, train, WinchParams(), 10), train.z, 50).mean()
    assert table["rollout_compensation_pct"].iloc[0] == pytest.approx(own, abs=1e-3)
    truth = rollout_compensation_pct(run_law(law, fresh, WinchParams(), 10), fresh.z, 50)[0]
    learnt = run_actor(DeterministicPolicy.from_actor(actor, U_MAX), fresh, WinchParams(), 10, U_MAX)
    assert truth > 90 and abs(rollout_compensation_pct(learnt, fresh.z, 50)[0] - truth) < 1.0


@pytest.mark.parametrize("values, message", [
    ({"kind": "bc"}, "imitation.kind must be one of"),
    ({"kind": "dagger", "teacher": {"kind": "pd"}}, "imitation.teacher must be an MPC"),
    ({"kind": "dagger"}, "imitation.teacher must be an MPC"),
    ({"iterations": 0}, "imitation.iterations must be an integer >= 1"),
    ({"records": 2.5}, "imitation.records must be an integer >= 1"),
    ({"workers": 0}, "imitation.workers must be an integer >= 1"),
    ({"duration": math.nan}, "imitation.duration must be a finite number > 0"),
    ({"lr": -1e-3}, "imitation.lr must be a finite number > 0"),
    ({"privileged_s": -1.0}, "imitation.privileged_s must be a finite number >= 0"),
])
def test_imitation_config_refuses_bad_values_by_name(values, message):
    with pytest.raises(ValueError, match=message):
        ImitationConfig(**values)


def test_the_closed_loops_split_among_workers_give_the_imitation_of_one_process():
    """imitation.workers = 2 runs the histories' closed loops in two processes (`ahc.agents.parallel`): with a
    per-run teacher the iterations' rollouts, fits and the fitted actor are one process's, to rounding (a block
    taken in the wrong order or from the wrong rows would fit other pairs in another order). The loops run in
    float64: in float32 a batch's size moves the winch's last bits, and the fits amplify that."""
    law = build_controller(base_law_spec("sliding_mode", 0.1, U_MAX), WinchParams())
    train = _exo(100.0, seeds=(11, 12, 13))

    def run(policy, exo, teacher, follow):
        return run_actor(policy, exo, WinchParams(), 10, U_MAX, dtype=torch.float64, teacher=teacher, follow=follow)

    def imitated(workers):
        torch.manual_seed(3)
        actor = make_actor(U_MAX, (0.01, 0.01, 0.5, 0.5), features="error")
        cfg = ImitationConfig(kind="dagger", teacher={"kind": "mpc"}, iterations=2, epochs=15, workers=workers)
        table = imitate(actor, train, lambda exo: _law_teacher(law, exo), run, cfg, U_MAX, 50,
                        torch.Generator().manual_seed(0))
        return table, actor.state_dict()

    (one, weights), (two, split) = imitated(1), imitated(2)
    assert two["pairs"].tolist() == one["pairs"].tolist() == [3 * 1001, 6 * 1001]
    np.testing.assert_allclose(two["rollout_compensation_pct"], one["rollout_compensation_pct"], atol=1e-4)
    np.testing.assert_allclose(two["loss"], one["loss"], rtol=1e-4)
    for key, value in weights.items():
        np.testing.assert_allclose(split[key], value, atol=1e-5, err_msg=key)
