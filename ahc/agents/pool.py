"""The training pool: the synthetic heave histories ahc-train's envs replay windows of.

Each history's sea and heading come from the ``train_seas`` distribution (`TrainingSeas`), its
amplitude is multiplied by a gain log-uniform in ``train.pool_scale``, and a heave preview is cut
from its noise-free record when the policy observes one. `pool_table` describes every history
(pool.csv): its draw, gain, RMS heave and how often its heave rate exceeds the rope-speed limit.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pandas as pd
import torch

from ahc.agents.training import TrainConfig
from ahc.envs import RecordedHeave
from ahc.ocean.sea_distribution import SeaDraw, TrainingSeas, draws_table
from ahc.ocean.ship_motion import WinchHeaveModel, sample_mixed
from ahc.ocean.spectra import SeaState
from ahc.prediction.preview import PreviewConfig


def training_pool(
    seas: TrainingSeas, named: dict[str, SeaState], template: WinchHeaveModel, cfg: TrainConfig, dt: float,
    seed: int, preview: PreviewConfig, rope_limit: float,
) -> tuple[RecordedHeave, pd.DataFrame]:
    """cfg.pool_records histories of cfg.pool_duration s at dt [s] and their table (`pool_table`).

    ``fixed``: all of cfg.sea_state at the template's heading (the same records as before the
    ``train_seas`` group); ``random``: one draw each, synthesised together (`sample_mixed`).
    template: the ship, crane and waves settings; rope_limit [m/s]: the winch's rope speed limit."""
    start = time.perf_counter()
    generator = torch.Generator().manual_seed(seed)
    if seas.kind == "fixed":
        draws = [SeaDraw(cfg.sea_state, named[cfg.sea_state], template.heading_deg, None)] * cfg.pool_records
        records = dataclasses.replace(template, sea_state=named[cfg.sea_state]).sample(
            cfg.pool_records, cfg.pool_duration, dt, generator)
    else:
        draws = seas.draw(cfg.pool_records, named, seed)
        models = [dataclasses.replace(
            template, sea_state=d.sea, heading_deg=d.heading_deg,
            crane=template.crane if d.slew_deg is None else dataclasses.replace(template.crane, slew_deg=d.slew_deg),
        ) for d in draws]
        records = sample_mixed(models, cfg.pool_duration, dt, generator)
    lo, hi = cfg.pool_scale
    gain = torch.empty(cfg.pool_records, 1, dtype=records.z.dtype).uniform_(
        math.log(lo), math.log(hi), generator=torch.Generator().manual_seed(seed + 1)).exp()
    z, zdot = records.z * gain, records.zdot * gain
    ahead = None  # the pool's preview, from its noise-free records
    if preview.steps:
        z64 = z.double().numpy()
        ahead = torch.as_tensor(preview.channels(z64, z64, dt), dtype=z.dtype)
    pool = RecordedHeave(z, zdot, dt, random_window=True, preview=ahead)
    table = pool_table(draws, gain[:, 0].double().numpy(), z.double().numpy(), zdot.double().numpy(), rope_limit)
    table.attrs["synthesis_s"] = time.perf_counter() - start
    return pool, table


def pool_table(draws: list[SeaDraw], gain: np.ndarray, z: np.ndarray, zdot: np.ndarray,
               rope_limit: float) -> pd.DataFrame:
    """One row per history: its draw, ``gain``, ``z_rms_m``, ``zdot_max_m_s`` and ``rate_over_limit_pct``
    (the share of samples with |zdot_winch| above the rope-speed limit, where no winch can follow)."""
    table = pd.DataFrame({"history": np.arange(len(draws)), **draws_table(draws), "gain": gain})
    table["z_rms_m"] = np.sqrt((z**2).mean(axis=1))
    table["zdot_max_m_s"] = np.abs(zdot).max(axis=1)
    table["rate_over_limit_pct"] = 100 * (np.abs(zdot) > rope_limit).mean(axis=1)
    return table
