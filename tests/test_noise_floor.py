"""The noise-aware floor (`ahc.estimation.floor`): the least causal error of the heave from its noisy
measurement, against the Kalman filter's exact posterior on a model whose noise samples are white; its block
Toeplitz solve and its chirp-z covariances against the dense solve and the direct sums."""

import math

import numpy as np
import pytest

from ahc.estimation import EstimatorConfig, WaveModel, steady_gain, van_loan
from ahc.estimation.floor import HeaveSpectrum, causal_error_variance, noise_floor
from ahc.estimation.toeplitz import solve_block_toeplitz
from ahc.signals import FlatSpectrum

DT = 0.1


def _two_mode_sea():
    """A heave of two damped modes (the estimator's own state space) and its density on a grid."""
    model = WaveModel.build(EstimatorConfig(kind="kalman", modes=2, omega_min=0.5, omega_max=1.0, damping=0.2))
    q = np.array([0.02, 0.01])
    omega = np.linspace(0.0, 6.0, 12001)
    return model, q, HeaveSpectrum(omega, model.mode_psd(omega) @ q)


@pytest.mark.parametrize("latency_steps,scale", [(0, 1.0), (3, 1.0), (0, 0.9)])
def test_the_floor_is_the_kalman_filters_error_when_the_noise_samples_are_white(latency_steps, scale):
    # noise flat up to the Nyquist frequency samples as white noise of variance S0 pi / dt, so the exact
    # answer is the steady Kalman filter of the sampled model (scipy's DARE), predicted latency_steps ahead
    model, q, heave = _two_mode_sea()
    a, qd = van_loan(model.ac, sum(qi * np.outer(g, g) for qi, g in zip(q, model.mode_input)), DT)
    s0 = 1e-4
    c = scale * model.c
    gain, prior = steady_gain(a, c, qd, s0 * math.pi / DT * np.eye(2))
    p = (np.eye(len(a)) - gain @ c) @ prior
    for _ in range(latency_steps):
        p = a @ p @ a.T + qd
    kalman = model.signal[0] @ p @ model.signal[0]
    floor = causal_error_variance(heave, FlatSpectrum(s0, 0.0, math.pi / DT), DT, 30.0, latency_steps * DT, scale)
    assert floor == pytest.approx(kalman, rel=1e-6)


def test_a_white_floor_raises_it_and_a_longer_memory_never_does():
    _, _, heave = _two_mode_sea()
    band = FlatSpectrum(1e-3, 3.14, 30.0)
    short, long = (causal_error_variance(heave, band, DT, m, white=1e-6) for m in (5.0, 20.0))
    assert long <= short
    assert causal_error_variance(heave, band, DT, 20.0, white=1e-5) > long
    floor = noise_floor(heave, band, 1e-6)
    assert floor.error_m == pytest.approx(math.sqrt(causal_error_variance(heave, band, floor.dt, floor.memory_s,
                                                                          white=1e-6)), rel=1e-9)
    assert floor.floor_pct == pytest.approx(100 * (1 - floor.error_m / floor.sigma_m))


def test_a_floor_that_does_not_converge_is_refused():
    _, _, heave = _two_mode_sea()
    with pytest.raises(ValueError, match="the noise floor did not converge to 0.1 points within 100 samples"):
        noise_floor(heave, FlatSpectrum(1e-3, 3.14, 30.0), 1e-9, max_size=100)


def test_the_block_levinson_solution_is_the_dense_solve():
    """A 2-channel covariance (two modes seen through two channels) at 300 lags: the recursion's solution
    equals numpy's dense solve of the 600 x 600 matrix, and a wrong shape is refused."""
    model, q, heave = _two_mode_sea()
    lags = np.arange(300) * DT
    rzz, rzd, rdd = heave.covariances(lags)
    g = np.empty((300, 2, 2))
    g[:, 0, 0], g[:, 0, 1], g[:, 1, 0], g[:, 1, 1] = rzz + 1e-4 * (lags == 0), rzd, -rzd, rdd + 2e-4 * (lags == 0)
    diff = np.arange(300)[:, None] - np.arange(300)[None, :]
    block = lambda a, b: np.where(diff >= 0, g[np.abs(diff), a, b], g[np.abs(diff), b, a])  # noqa: E731
    dense = np.block([[block(0, 0), block(0, 1)], [block(1, 0), block(1, 1)]])
    rhs = np.random.default_rng(0).normal(size=(300, 2, 3))
    expected = np.linalg.solve(dense, np.concatenate([rhs[:, 0], rhs[:, 1]]))
    x = solve_block_toeplitz(g, rhs)
    np.testing.assert_allclose(np.concatenate([x[:, 0], x[:, 1]]), expected, rtol=1e-8,
                               atol=1e-8 * np.abs(expected).max())
    with pytest.raises(ValueError, match=r"g \(L, 2, 2\) and r \(L, 2, m\)"):
        solve_block_toeplitz(g, rhs[:-1])


def test_the_chirp_covariances_are_the_direct_sums():
    """On a uniform grid at evenly spaced lags (from an offset) the covariances come from a chirp
    z-transform: equal to the trapezoid's sums written out."""
    _, _, heave = _two_mode_sea()
    tau = 0.3 + np.arange(400) * 0.05
    w, s = heave.omega, heave.density
    weight = np.r_[0.0, 0.5 * np.diff(w)] + np.r_[0.5 * np.diff(w), 0.0]
    phase = np.outer(tau, w)
    direct = (np.cos(phase) @ (weight * s), -(np.sin(phase) @ (weight * s * w)), np.cos(phase) @ (weight * s * w * w))
    for fast, slow in zip(heave.covariances(tau), direct):
        np.testing.assert_allclose(fast, slow, atol=1e-10 * np.abs(slow).max())
