"""Evaluation metrics: values by hand, Welch PSD in rad/s (Parseval, a sine, the PM spectrum)."""

import math

import numpy as np
import pytest
import torch

from ahc.evaluation import (
    gain_and_timing_error,
    heave_compensation_pct,
    max_abs,
    psd,
    rms,
    rms_control_effort,
    saturation_fraction,
    snr_db,
    tracking_rms_error,
)
from ahc.ocean import PAPER_SEA_STATES, sample_components

DT = 0.1


def test_rms_and_max_abs_by_hand():
    assert rms([3.0, -4.0]) == pytest.approx(math.sqrt(12.5))
    assert max_abs(np.array([1.0, -4.0, 2.0])) == 4.0
    x = torch.tensor([[1.0, -1.0], [2.0, 2.0]])
    assert np.allclose(rms(x), [1.0, 2.0]) and np.allclose(max_abs(x), [1.0, 2.0])
    assert isinstance(rms(x[0]), float)


def test_heave_compensation_by_hand():
    z = np.sin(np.linspace(0, 20, 2001))
    assert heave_compensation_pct(z, 0.1 * z) == pytest.approx(90.0)
    assert heave_compensation_pct(z, z) == pytest.approx(0.0)
    assert heave_compensation_pct(z, -2 * z) == pytest.approx(-100.0)
    batch = np.stack([z, 2 * z])
    assert np.allclose(heave_compensation_pct(batch, np.stack([0.5 * z, 0.02 * z])), [50.0, 99.0])
    with pytest.raises(ValueError, match="zero RMS"):
        heave_compensation_pct(np.zeros(5), z[:5])


def test_snr_by_hand():
    signal, noise = np.array([1.0, -1.0] * 50), np.array([0.1, -0.1] * 50)
    assert snr_db(signal, noise) == pytest.approx(20.0)
    assert snr_db(torch.tensor(signal), torch.tensor(noise) * 10) == pytest.approx(0.0)


def test_saturation_effort_and_tracking_by_hand():
    x_p = np.array([1.0, -1.0, 1 - 5e-7, 0.99, 0.0])
    assert saturation_fraction(x_p) == pytest.approx(0.6)
    assert saturation_fraction(x_p, limit=0.5) == pytest.approx(0.8)
    assert rms_control_effort(torch.tensor([2.0, -2.0])) == pytest.approx(2.0)
    assert tracking_rms_error([1.0, 2.0], [1.0, 0.0]) == pytest.approx(math.sqrt(2.0))


@pytest.fixture(scope="module")
def pm_record():
    sea = PAPER_SEA_STATES["moderate"]
    comps = sample_components(sea, 4, 10000.0, 100001, torch.Generator().manual_seed(0), omega_max=math.pi / DT)
    return sea, comps.synthesize(comps.complex_amplitude(), DT, 100001).numpy()


@pytest.mark.parametrize("sea_state", ["slight", "rough"])
def test_gain_and_timing_error_of_a_delayed_scaled_motion(sea_state):
    """A compensating motion g z(t - tau), delayed exactly in each component (c_n exp(-i omega_n tau)), gives
    timing error tau, late or early, and gain error g (1 - tau^2 w2 / 2) - 1 (the second-order term of the delay,
    w2 = mean zdot^2 / mean z^2: 0.3 % at 0.1 s in the rough sea), in a calm and a rough sea; a perfect one zero."""
    comps = sample_components(PAPER_SEA_STATES[sea_state], 2, 2000.0, 20001, torch.Generator().manual_seed(1),
                              omega_max=math.pi / DT)
    c, omega, n = comps.complex_amplitude(), comps.omega, 20001
    z, zdot = comps.synthesize(c, DT, n).numpy(), comps.synthesize(1j * omega * c, DT, n).numpy()
    for g, tau in ((1.0, 0.0), (1.02, 0.01), (0.97, -0.03), (1.0, 0.1)):
        motion = g * comps.synthesize(c * torch.exp(-1j * omega * tau), DT, n).numpy()
        gain, timing = gain_and_timing_error(z, zdot, z - motion)
        w2 = (zdot**2).mean(-1) / (z**2).mean(-1)
        assert gain == pytest.approx(g * (1 - tau**2 * w2 / 2) - 1, abs=2e-4)
        assert timing == pytest.approx([tau] * 2, abs=1e-4 + 0.01 * abs(tau))
    still = gain_and_timing_error(np.sin(np.arange(50.0)), np.zeros(50), np.zeros(50))  # no rate: undefined
    assert all(math.isnan(v) for v in still)


def test_psd_parseval_on_a_pm_record(pm_record):
    _, x = pm_record
    omega, s = psd(x, DT)
    d_omega = omega[1] - omega[0]
    assert d_omega == pytest.approx(2 * math.pi / (4096 * DT))
    assert np.sum(s, axis=-1) * d_omega == pytest.approx(np.var(x, axis=-1), rel=0.02)


def test_psd_matches_the_pm_spectrum(pm_record):
    """Unit convention: the estimate is S(omega) [m^2 s/rad] itself, not a per-Hz density."""
    sea, x = pm_record
    omega, s = psd(x, DT)
    band = (omega > 0.5) & (omega < 1.5)
    assert np.allclose(s.mean(axis=0)[band], sea.density(omega[band]), rtol=0.15)


def test_psd_of_a_sine():
    a, w0 = 2.0, 1.3
    t = np.arange(100001) * DT
    omega, s = psd(a * np.sin(w0 * t), DT)
    assert np.sum(s) * (omega[1] - omega[0]) == pytest.approx(a**2 / 2, rel=0.01)
    assert abs(omega[np.argmax(s)] - w0) <= omega[1] - omega[0]


def test_psd_short_record_and_bad_dt():
    omega, s = psd(np.random.default_rng(0).standard_normal(1000), DT)
    assert len(omega) == len(s) == 501
    with pytest.raises(ValueError, match="dt"):
        psd(np.zeros(10), 0.0)
