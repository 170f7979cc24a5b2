"""Benchmark: env steps/s of HeaveCompensationEnv under a random policy, against solve_ivp.

    python bench/env_throughput.py [--threads 1] [--steps 200]

For B = 1, 64, 1024, 8192 the batched env runs ``--steps`` control steps of 0.1 s (10 winch
sub-steps each) through the TorchRL ``EnvBase.step`` API with uniform random actions in
[-u_max, u_max]; heave windows come from a pool of synthetic moderate-sea records (the training
setting), so resets are cheap and excluded from the timed loop; the env computes its steps with
its default kernel (numba on CPU), and the B = 8192 figure is repeated with env.kernel=torch.
The training setting (B = 8, one 3000-step episode with the paper's high noise on the heave channels) is
timed raw and behind the Kalman estimator's transform (`ahc-train estimator=kalman`; its fits included),
and (noise-free) with each env on its own drawn plant (`ahc-train train_plant=robust`, the torch path).
The baseline steps the same winch over 0.1 s with scipy.integrate.solve_ivp (RK45, default
tolerances) per step, as the paper's code does. The last line is
speedup_vs_solve_ivp = (B = 8192 steps/s) / (solve_ivp steps/s).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch
from scipy.integrate import solve_ivp

from torchrl.envs import TransformedEnv

from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave
from ahc.envs.heave_estimate import KalmanHeaveObservation
from ahc.estimation import EstimatorConfig, KalmanHeaveEstimator
from ahc.ocean.rao import load_rao
from ahc.ocean.ship_motion import WinchHeaveModel
from ahc.ocean.spectra import PAPER_SEA_STATES
from ahc.plant.distribution import PlantDistribution
from ahc.signals import PAPER_NOISE, BandLimitedSignal
from ahc.winch import WinchParams
from ahc.winch.model import continuous_matrices


def env_steps_per_s(batch: int, steps: int, heave: RecordedHeave, kernel: str = "auto",
                    estimator: EstimatorConfig | None = None, plants: PlantDistribution | None = None) -> float:
    """With ``estimator``: the high noise on the heave channels, through the estimator's transform; with
    ``plants``: each env's winch drawn from them."""
    if estimator is None:
        env = HeaveCompensationEnv(heave, EnvConfig(kernel=kernel), batch_size=batch, seed=0, plants=plants)
    else:
        noise = PAPER_NOISE["high"]
        env = HeaveCompensationEnv(heave, EnvConfig(kernel=kernel, noise_on="heave"), batch_size=batch, seed=0,
                                   noise=BandLimitedSignal(noise, 0.1, 2, "noise"))
        kalman = KalmanHeaveEstimator(estimator, 0.1, noise.density, (noise.omega_min, noise.omega_max))
        env = TransformedEnv(env, KalmanHeaveObservation(kalman, env.config.episode_steps))
    td = env.reset()
    gen = torch.Generator().manual_seed(0)
    u_max = env.config.u_max
    for i in range(steps + 10):
        if i == 10:  # warm-up done
            t0 = time.perf_counter()
        td.set("action", torch.empty(batch, 1).uniform_(-u_max, u_max, generator=gen))
        td = env.step(td).get("next")
    return batch * steps / (time.perf_counter() - t0)


def solve_ivp_steps_per_s(steps: int) -> float:
    p = WinchParams()
    a, b, e = continuous_matrices(p, scaled=False)
    g = (e * p.gravity_accel).ravel()
    rng = np.random.default_rng(0)
    x = np.zeros(4)
    t0 = time.perf_counter()
    for _ in range(steps):
        u = rng.uniform(-10, 10)
        bu = (b * u).ravel() + g
        x = solve_ivp(lambda t, s: a @ s + bu, (0.0, 0.1), x).y[:, -1]
        x[0] = np.clip(x[0], -p.x_p_max, p.x_p_max)
    return steps / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--batches", type=int, nargs="+", default=[1, 64, 1024, 8192])
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    model = WinchHeaveModel(PAPER_SEA_STATES["moderate"], load_rao("kcs"))
    heave = RecordedHeave.from_model(model, 8, 1000.0, 0.1, torch.Generator().manual_seed(0))
    baseline = solve_ivp_steps_per_s(1000)
    print(f"threads={args.threads}")
    print(f"solve_ivp_per_step: {baseline:,.0f} steps/s ({1e6 / baseline:.0f} us/step)")
    rate = 0.0
    for b in args.batches:
        rate = env_steps_per_s(b, args.steps, heave)
        print(f"B={b:5d}: {rate:14,.0f} env steps/s  ({rate / baseline:10,.1f} x solve_ivp)")
    b = args.batches[-1]
    torch_rate = env_steps_per_s(b, args.steps, heave, kernel="torch")
    print(f"B={b:5d}, env.kernel=torch: {torch_rate:,.0f} env steps/s ({torch_rate / baseline:,.1f} x solve_ivp)")
    episode = EnvConfig().episode_steps
    for estimator in (None, EstimatorConfig(kind="kalman")):
        r = env_steps_per_s(8, episode - 10, heave, estimator=estimator)
        print(f"B=    8, {episode} steps, high noise on the heave, {'estimator=kalman' if estimator else 'raw':16s}: "
              f"{r:,.0f} env steps/s")
    robust = PlantDistribution("random", {"m": [250.0, 10000.0], "K_oil": [5e8, 2e9], "T_w": [0.5, 2.0]})
    r = env_steps_per_s(8, episode - 10, heave, plants=robust)
    print(f"B=    8, {episode} steps, each env on its own drawn plant (train_plant=robust): {r:,.0f} env steps/s")
    print(f"speedup_vs_solve_ivp={rate / baseline:.0f}")


if __name__ == "__main__":
    main()
