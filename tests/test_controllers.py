"""Classical controllers: each law against a hand calculation, and the two executors against each other."""

import math

import numpy as np
import pytest
import scipy.linalg
import torch

from ahc.controllers import (
    CONTROLLERS, FeedforwardConfig, LinearLaw, LQIConfig, PDConfig, SlidingModeConfig, controller_policy,
    controller_primer, feedforward_law, lqi_law, pd_law, sliding_mode_law,
)
from ahc.controllers.law import MEASUREMENTS, row
from ahc.controllers.lqi import lqi_gain
from ahc.evaluation.fast_loop import run_linear_law
from ahc.evaluation.harness import exogenous, run_law, run_policy
from ahc.signals import PAPER_DISTURBANCE, PAPER_NOISE, OffsetProfile
from ahc.winch import PRESSURE_SCALE, WinchParams, continuous_matrices

WINCH = WinchParams()
LAWS = [pd_law(), feedforward_law(), lqi_law(), sliding_mode_law()]


def test_pd_step_response_is_the_continuous_law_at_the_samples():
    # U(s) = (Kp + Kd s/(1 + Tf s)) E(s): a step e0 gives u(t) = (Kp + Kd/Tf exp(-t/Tf)) e0, exactly at t_k
    law, e0 = pd_law(), 0.01
    y = row(z_w_rel=-e0)  # e = -(z_w + z_winch) = e0
    s = np.zeros(1)
    for k in range(10):
        u, s = law.step(s, y)
        assert u == pytest.approx((5.86 + 5.46 / 0.03 * math.exp(-k * 0.01 / 0.03)) * e0, rel=1e-12)


def test_pd_refuses_a_step_too_coarse_for_its_filter():
    with pytest.raises(ValueError, match=r"controller.dt = 0.1 s is too coarse.*tf/3"):
        PDConfig(dt=0.1)
    with pytest.raises(ValueError, match="controller.kp must be a finite number >= 0"):
        PDConfig(kp=float("nan"))


@pytest.mark.parametrize("make", [feedforward_law, lqi_law, sliding_mode_law])
def test_a_steady_heave_rate_is_cancelled_exactly(make):
    # z_winch = w t: the winch must pay out at zdot_w = -w, which takes x_p = -w / v_max (hand calculation:
    # D_p omega_p r / (D_m k) = 1.125 m/s) and, through the rope damping, dp = dp_hold + b w / (r D_m k eta_m).
    law, w = make(), 0.5
    t = np.arange(4001) * law.dt
    r = run_linear_law(law, (w * t)[None], np.full((1, len(t)), w), WINCH)
    x_p, dp, zdot_w, z_w = r.states[0, -1]
    assert zdot_w == pytest.approx(-w, abs=1e-4)
    assert x_p == pytest.approx(-w / 1.125, abs=1e-4)
    dp_hand = WINCH.holding_pressure + WINCH.b * w / (0.5 * 4e-6 * 200 * 0.65)
    assert dp * PRESSURE_SCALE == pytest.approx(dp_hand, rel=1e-3)
    compensated = z_w + w * t[-1]
    if law.name == "lqi":  # integral action: no steady error at all
        assert abs(compensated) < 1e-4
    else:
        assert abs(compensated) < 0.01


def test_lqi_gain_stabilises_the_augmented_model():
    cfg = LQIConfig()
    K = lqi_gain(cfg, WINCH)
    A, B, _ = continuous_matrices(WINCH)
    Aa = np.zeros((5, 5))
    Aa[:4, :4], Aa[4, 3] = A, 1.0
    Ba = np.vstack([B, [[0.0]]])
    Phi = scipy.linalg.expm(np.block([[Aa, Ba], [np.zeros((1, 6))]]) * cfg.dt)
    Ad, Bd = Phi[:5, :5], Phi[:5, 5:]
    closed = np.abs(np.linalg.eigvals(Ad - Bd @ K[None, :]))
    assert closed.max() < 1.0
    assert closed.max() > 0.9  # a real design at 100 Hz, not a dead-beat artefact


def test_sliding_mode_settles_in_its_boundary_layer():
    # Reduced model: constant heave acceleration a gives sigma = phi a / k and eps = phi a / (k lambda)
    # (after the start-up sag has died out; the rope speed stays below 1.125 m/s)
    cfg = SlidingModeConfig()
    law, a = sliding_mode_law(cfg), 0.02
    t = np.arange(4001) * law.dt
    r = run_linear_law(law, (0.5 * a * t**2)[None], (a * t)[None], WINCH)
    eps = r.states[0, -1, 3] + 0.5 * a * t[-1] ** 2
    assert eps == pytest.approx(cfg.phi * a / (cfg.k * cfg.lam), rel=0.05)


@pytest.mark.parametrize("law", LAWS, ids=lambda law: law.name)
def test_torchrl_policy_and_compiled_kernel_agree(law):
    rng = np.random.default_rng(0)
    t = np.arange(601) * law.dt
    z = np.stack([0.5 * np.sin(0.7 * t + p) for p in rng.uniform(0, 6, 2)])
    zdot = np.gradient(z, law.dt, axis=1)
    exo = exogenous(
        ("a", "b"), (0, 1), z, zdot, 0.1, law.dt, PAPER_NOISE["low"], PAPER_DISTURBANCE,
        OffsetProfile(start=1.0, ramp=1.0, hold=2.0),
    )
    fast = run_law(law, exo, WINCH)
    policy, primer = controller_policy(law, torch.float64), controller_primer(law, torch.float64)
    slow = run_policy(policy, exo, WINCH, transform=primer)
    np.testing.assert_allclose(slow.states, fast.states, atol=1e-9)
    np.testing.assert_allclose(slow.actions[:, :-1], fast.actions[:, :-1], atol=1e-9)
    assert np.abs(fast.actions).max() <= law.u_max


def test_law_refuses_bad_matrices_by_name():
    with pytest.raises(ValueError, match="D must have 8 entries"):
        LinearLaw("x", 0.01, 10.0, A=[], B=[], C=[], D=[1.0])
    with pytest.raises(ValueError, match="A contains NaN"):
        LinearLaw("x", 0.01, 10.0, A=[[float("nan")]], B=np.zeros((1, 8)), C=[0.0], D=np.zeros(8))
    with pytest.raises(ValueError, match="dt must be a finite number > 0"):
        LinearLaw("x", 0.0, 10.0, A=[], B=[], C=[], D=np.zeros(8))


def test_every_controller_kind_builds_from_its_defaults():
    assert set(CONTROLLERS) == {"pd", "feedforward", "lqi", "sliding_mode"}
    for config_cls, make in CONTROLLERS.values():
        law = make(config_cls(), WINCH)
        assert law.B.shape == (law.n_states, len(MEASUREMENTS))
    with pytest.raises(ValueError, match="controller.k_v must be a finite number >= 0"):
        FeedforwardConfig(k_v=-1.0)
