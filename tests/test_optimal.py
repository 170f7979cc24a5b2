"""The optimal bound (oracle QP) and the MPC with preview: feasibility on the real plant, the bound
property, windowing, the paper-history reference figures, and the MPC's approach to the bound."""

import numpy as np
import pytest
import torch

from conftest import reference_heave

from ahc.config import build_heave_model, build_mpc, build_oracle
from ahc.controllers import FeedforwardConfig, feedforward_law, pd_law
from ahc.controllers.mpc import MPCConfig, ModelPredictiveController
from ahc.evaluation import metrics
from ahc.evaluation.harness import exogenous, oracle_table, run_law, run_mpc, signals, synthetic_heave
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.optimal.oracle import OracleConfig, oracle_rollout
from ahc.signals import PAPER_DISTURBANCE, OffsetProfile
from ahc.winch import WinchParams, WinchStepper

WINCH = WinchParams()


def _heave(sea: str, duration: float, dt: float = 0.1, seed: int = 11):
    model = {sea: build_heave_model(PAPER_SEA_STATES[sea], {}, {})}
    return synthetic_heave(model, [seed], duration, 0.1, dt)


def _pct(z, err, start=0):
    return metrics.heave_compensation_pct(z[..., start:], err[..., start:])


def test_the_oracle_is_a_trajectory_of_the_saturated_plant():
    """Its commands replayed through the product's stepper (10 sub-steps, swash clamped inside the step)
    give its states: the bound is achievable, not only a solution of the linear model."""
    _, _, z, _ = _heave("very_rough", 300.0)
    res = oracle_rollout(z[0], OracleConfig(window=300.0))
    assert np.abs(res.actions[:-1]).max() <= 10 + 1e-6 and np.abs(res.states[:, 0]).max() <= 1 + 1e-6
    assert np.mean(np.abs(res.states[:, 0]) > 1 - 1e-4) > 0.02  # the rope-speed limit is active
    stepper = WinchStepper(WINCH, 0.1, 10, dtype=torch.float64)
    x, replay = torch.zeros(1, 4, dtype=torch.float64), [np.zeros(4)]
    for u in res.actions[:-1]:
        x = stepper.step(x, torch.tensor([u], dtype=torch.float64))
        replay.append(x[0].numpy())
    np.testing.assert_allclose(np.array(replay)[:, 3], res.states[:, 3], atol=1e-5)


def test_within_the_winchs_capability_the_oracle_cancels_the_heave():
    """A 0.1 m heave at 0.5 rad/s needs 0.05 m/s of the 1.125 m/s the winch has: after the start from
    rest (the payload sags under gravity until the pressure builds) the compensation is complete."""
    t = np.arange(3001) * 0.1
    z = 0.1 * np.sin(0.5 * t)
    res = oracle_rollout(z)
    err = z + res.states[:, 3]
    assert _pct(z, err, start=100) > 99.99


def test_windows_with_overlap_equal_the_one_shot_solution():
    _, _, z, _ = _heave("rough", 600.0)
    one = oracle_rollout(z[0], OracleConfig(window=600.0))
    win = oracle_rollout(z[0], OracleConfig(window=150.0, overlap=30.0))
    assert len(win.iterations) == 5 and len(one.iterations) == 1
    # the same motion to 0.5 mm (where the rope-speed limit binds, near-flat directions of the cost let
    # the solvers differ by a fraction of a millimetre) and the same compensation to 0.001 points
    np.testing.assert_allclose(win.states[:, 3], one.states[:, 3], atol=5e-4)
    assert _pct(z[0], z[0] + win.states[:, 3]) == pytest.approx(_pct(z[0], z[0] + one.states[:, 3]), abs=1e-3)


def test_the_oracle_bounds_every_controller_on_the_same_history():
    seas, seeds, z, zdot = _heave("very_rough", 400.0, dt=0.01)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.01)
    bound = oracle_table(exo, OracleConfig(dt=0.1), WINCH)["oracle_pct"].iloc[0]
    for law in (pd_law(), feedforward_law(FeedforwardConfig(), WINCH)):
        sig = signals(exo, run_law(law, exo, WINCH))
        assert _pct(sig["z_winch"], sig["compensated"])[0] < bound
    exo10 = exogenous(seas, seeds, z[:, ::10], zdot[:, ::10], 0.1, 0.1)
    sig = signals(exo10, run_mpc(ModelPredictiveController(MPCConfig(horizon=30)), exo10, WINCH))
    assert _pct(sig["z_winch"], sig["compensated"])[0] < bound + 1e-3


def test_the_oracle_tracks_a_reference_and_knows_the_disturbance():
    seas, seeds, z, zdot = _heave("moderate", 400.0)
    profile = OffsetProfile(start=50.0, ramp=10.0, hold=100.0)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1, disturbance=PAPER_DISTURBANCE, reference=profile)
    ref, d = exo.reference[0, :, 0], exo.disturbance[0]
    res = oracle_rollout(z[0], reference=ref, disturbance=d)
    err = z[0] + res.states[:, 3] - ref
    assert _pct(z[0], err, start=100) > 99.9
    # the disturbance ignored, the same commands leave a larger error on the disturbed plant
    blind = oracle_rollout(z[0], reference=ref)
    stepper = WinchStepper(WINCH, 0.1, 1, dtype=torch.float64)
    x, zw = torch.zeros(1, 4, dtype=torch.float64), [0.0]
    for k, u in enumerate(blind.actions[:-1]):
        x = stepper.step(x, torch.tensor([u], dtype=torch.float64), torch.tensor([d[k]], dtype=torch.float64))
        zw.append(float(x[0, 3]))
    assert metrics.rms(z[0] + np.array(zw) - ref) > metrics.rms(err)


@pytest.mark.parametrize("sea, expected", [("slight", 100.0), ("moderate", 100.0), ("rough", 99.3),
                                           ("very_rough", 88.9)])
def test_the_bound_on_the_papers_histories_matches_the_reference_figures(sea, expected):
    """The issue's figures, measured independently on the paper's histories (first 1000 s after a 5 s
    start-up transient): 100.0 / 100.0 / 99.3 / 88.9 %, with the start-up in the objective or not."""
    z = reference_heave(sea)[:10001]
    exo = exogenous((sea,), (0,), z[None], np.gradient(z, 0.1)[None], 0.1, 0.1)
    for settle in (0.0, 5.0):
        res = oracle_rollout(z, OracleConfig(settle=settle))
        assert _pct(z, z + res.states[:, 3], start=50) == pytest.approx(expected, abs=0.06)
    assert oracle_table(exo, OracleConfig(settle=5.0), WINCH)["oracle_pct"].iloc[0] == pytest.approx(expected, abs=0.06)


def test_a_settle_time_takes_the_start_up_out_of_the_bound():
    """A 0.1 m heave about a 0.5 m offset, from rest: the winch needs about a second to take up the
    offset, so over the whole history even the bound is far from 100 %; from 5 s on the bound, whose
    objective then leaves the start-up out, is complete, and no lower than the whole-history optimum
    scored from 5 s on (it optimises exactly that score; to the solver's 1e-5 points)."""
    t = np.arange(3001) * 0.1
    z = 0.5 + 0.1 * np.sin(0.5 * t)
    whole = oracle_rollout(z)
    settled = oracle_rollout(z, OracleConfig(settle=5.0))
    assert _pct(z, z + whole.states[:, 3]) < 99.0
    assert _pct(z, z + settled.states[:, 3], start=50) > 99.99
    assert _pct(z, z + settled.states[:, 3], start=50) >= _pct(z, z + whole.states[:, 3], start=50) - 1e-5
    with pytest.raises(ValueError, match="oracle.settle must be a finite number >= 0"):
        OracleConfig(settle=-1.0)


def test_mpc_with_a_long_perfect_preview_reaches_the_bound_and_without_preview_it_does_not():
    seas, seeds, z, zdot = _heave("rough", 300.0)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1)
    bound = oracle_table(exo, OracleConfig(), WINCH)["oracle_pct"].iloc[0]
    out = {}
    for preview in ("perfect", "none"):
        mpc = ModelPredictiveController(MPCConfig(horizon=40, preview=preview))
        sig = signals(exo, run_mpc(mpc, exo, WINCH))
        out[preview] = _pct(sig["z_winch"], sig["compensated"])[0]
        assert np.abs(sig["x_p"]).max() <= 1 + 1e-9 and np.abs(sig["u_p"]).max() <= 10
    assert bound - 0.1 < out["perfect"] <= bound + 1e-3
    assert out["none"] < bound - 2.0


def test_a_batch_is_solved_as_its_runs_alone():
    """One block-diagonal QP (`qp: batch`) stops on the whole batch's residuals, so a run moves by up to 0.2 mm
    with its batch-mates; one QP per run (`per_run`) gives each run the states it takes alone, to rounding (the
    batch's free response is a batched product)."""
    _, _, z, zdot = synthetic_heave({s: build_heave_model(PAPER_SEA_STATES[s], {}, {}) for s in ("moderate", "rough")},
                                    [2], 150.0, 0.1, 0.1)
    both = exogenous(("moderate", "rough"), (2, 2), z, zdot, 0.1, 0.1)
    moved = {}
    for qp in ("batch", "per_run", "dense"):
        mpc = ModelPredictiveController(MPCConfig(horizon=20, qp=qp))
        batch = run_mpc(mpc, both, WINCH).states[..., 3]
        for b, sea in enumerate(("moderate", "rough")):
            one = exogenous((sea,), (2,), z[b:b + 1], zdot[b:b + 1], 0.1, 0.1)
            alone = run_mpc(mpc, one, WINCH).states[0, :, 3]
            moved[qp, sea] = np.abs(batch[b] - alone).max()
    assert max(moved["batch", s] for s in ("moderate", "rough")) < 2e-4
    assert max(moved["batch", s] for s in ("moderate", "rough")) > 1e-7
    assert max(moved["per_run", s] for s in ("moderate", "rough")) < 1e-9
    assert max(moved["dense", s] for s in ("moderate", "rough")) < 1e-9


def test_the_dense_qp_is_the_exact_solution_that_osqp_converges_to():
    """DAQP's active-set solution (`qp: dense`) against OSQP run to a tight tolerance on the same closed loop (the
    rough sea, where the swash bound is active): the same winch states to well below the 0.2 mm that OSQP's
    default eps leaves, the bounds held."""
    seas, seeds, z, zdot = _heave("rough", 150.0)
    exo = exogenous(seas, seeds, z, zdot, 0.1, 0.1)
    states = {}
    for qp, eps in (("dense", 1e-9), ("per_run", 1e-10)):
        mpc = ModelPredictiveController(MPCConfig(horizon=30, preview="perfect", qp=qp, eps=eps, max_iter=100000))
        states[qp] = run_mpc(mpc, exo, WINCH).states[0]
    assert np.abs(states["dense"][:, 0]).max() > 0.99 * WINCH.x_p_max  # the swash bound binds
    assert np.abs(states["dense"][:, 0]).max() <= WINCH.x_p_max + 1e-9
    assert np.abs(states["dense"][:, 3] - states["per_run"][:, 3]).max() < 1e-8  # OSQP at eps 1e-6: 1.5e-6


def test_bad_mpc_and_oracle_settings_are_refused_by_name():
    with pytest.raises(ValueError, match="controller.horizon"):
        build_mpc({"kind": "mpc", "horizon": 0}, WINCH)
    with pytest.raises(ValueError, match="controller.preview must be one of"):
        build_mpc({"kind": "mpc", "preview": "crystal_ball"}, WINCH)
    with pytest.raises(ValueError, match=r"controller.qp must be one of \('dense', 'batch', 'per_run'\), got 'split'"):
        build_mpc({"kind": "mpc", "qp": "split"}, WINCH)
    with pytest.raises(ValueError, match="controller.predictor"):
        build_mpc({"kind": "mpc", "predictor": {"lags": 3}}, WINCH)
    with pytest.raises(ValueError, match="oracle.overlap"):
        build_oracle({"window": 100.0, "overlap": 100.0}, 0.1, 10.0)
    with pytest.raises(ValueError, match="unknown key"):
        build_oracle({"horizon": 3}, 0.1, 10.0)
    with pytest.raises(ValueError, match="oracle: z must be a finite"):
        oracle_rollout(np.array([0.0, np.nan, 1.0]))
    assert build_oracle({"enabled": False}, 0.1, 10.0) is None


def test_noise_does_not_change_the_bound_and_a_repeated_history_is_solved_once():
    from ahc.evaluation import harness
    from ahc.signals import PAPER_NOISE

    seas, seeds, z, zdot = _heave("moderate", 200.0, seed=21)
    clean = exogenous(seas, seeds, z, zdot, 0.1, 0.1)
    noisy = exogenous(seas, seeds, z, zdot, 0.1, 0.1, noise=PAPER_NOISE["high"])
    first = oracle_table(clean, OracleConfig(), WINCH)
    solved = len(harness._ORACLE_CACHE)
    again = oracle_table(noisy, OracleConfig(), WINCH)
    assert len(harness._ORACLE_CACHE) == solved and again.equals(first)
    oracle_table(clean, OracleConfig(window=100.0), WINCH)  # other settings: another bound
    assert len(harness._ORACLE_CACHE) == solved + 1
