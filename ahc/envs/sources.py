"""Time-history sources the environment draws from at reset: winch heave, noise, disturbance.

Every source answers ``sample(env_ids, n_samples, generator)`` with histories on the control grid
t_k = k dt for the environments being reset: heave as (z, zdot) each (n, n_samples), signals as
(n, n_samples, channels). A heave source with ``preview_channels`` P > 0 (a `RecordedHeave` with a
preview) returns (z, zdot, preview (n, n_samples, P)): the preview cut from the same windows.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import torch

if TYPE_CHECKING:
    from ahc.ocean.ship_motion import WinchHeaveModel


class HeaveSource(Protocol):
    dt: float
    preview_channels: int

    def sample(
        self, env_ids: torch.Tensor, n_samples: int, generator: torch.Generator
    ) -> tuple[torch.Tensor, torch.Tensor]: ...


class SignalSource(Protocol):
    dt: float
    channels: int

    def sample(
        self, env_ids: torch.Tensor, n_samples: int, generator: torch.Generator
    ) -> torch.Tensor: ...


class SyntheticHeave:
    """A fresh, independent realisation of the sea for every reset environment."""

    preview_channels = 0

    def __init__(self, model: "WinchHeaveModel", dt: float):
        self.model, self.dt = model, dt

    def sample(self, env_ids, n_samples, generator):
        h = self.model.sample(len(env_ids), (n_samples - 1) * self.dt, self.dt, generator)
        return h.z, h.zdot


def _windows(
    values: torch.Tensor, env_ids: torch.Tensor, n_samples: int, random_window: bool,
    generator: torch.Generator, key: str,
) -> torch.Tensor:
    """Rows of ``values`` (R, K, ...) cut to n_samples: random row and start, or row env_id % R from 0."""
    r, k = values.shape[:2]
    if n_samples > k:
        raise ValueError(
            f"{key}: an episode needs {n_samples} samples but the record holds only {k}"
        )
    n = len(env_ids)
    if random_window:
        rows = torch.randint(r, (n,), generator=generator)
        starts = torch.randint(k - n_samples + 1, (n,), generator=generator)
    else:
        rows = env_ids.cpu() % r
        starts = torch.zeros(n, dtype=torch.int64)
    idx = starts[:, None] + torch.arange(n_samples)
    return values[rows[:, None], idx]


class RecordedHeave:
    """Windows of given heave records z, zdot (R, K) [m, m/s] at dt [s].

    random_window=True: each reset takes a random record and a random start (training on a pool of
    long histories). False: environment i replays record i % R from its start (evaluation).
    preview: (R, K, P) the heave preview at each sample (`ahc.prediction.PreviewConfig.channels`), or None.
    """

    def __init__(self, z: torch.Tensor, zdot: torch.Tensor, dt: float, random_window: bool = True,
                 preview: torch.Tensor | None = None):
        z, zdot = torch.atleast_2d(torch.as_tensor(z)), torch.atleast_2d(torch.as_tensor(zdot))
        if z.shape != zdot.shape:
            raise ValueError(f"heave z {tuple(z.shape)} and zdot {tuple(zdot.shape)} differ in shape")
        channels = [z[..., None], zdot[..., None]]
        if preview is not None:
            preview = torch.as_tensor(preview, dtype=z.dtype)
            if preview.ndim != 3 or preview.shape[:2] != z.shape:
                raise ValueError(
                    f"heave preview {tuple(preview.shape)} must be (R, K, P) with (R, K) = {tuple(z.shape)}")
            channels.append(preview)
        self._zz = torch.cat(channels, dim=-1)
        if not torch.isfinite(self._zz).all():
            raise ValueError("heave record contains NaN or inf")
        self.dt, self.random_window = dt, random_window
        self.preview_channels = self._zz.shape[-1] - 2

    @property
    def record_z(self) -> torch.Tensor:
        """(R, K) the records' heave [m]."""
        return self._zz[..., 0]

    @property
    def record_zdot(self) -> torch.Tensor:
        """(R, K) the records' heave rate [m/s]."""
        return self._zz[..., 1]

    @classmethod
    def from_model(
        cls, model: "WinchHeaveModel", records: int, duration: float, dt: float,
        generator: torch.Generator, random_window: bool = True,
    ) -> "RecordedHeave":
        """A pool of ``records`` synthetic histories of ``duration`` s each."""
        h = model.sample(records, duration, dt, generator)
        return cls(h.z, h.zdot, dt, random_window)

    def sample(self, env_ids, n_samples, generator):
        w = _windows(self._zz, env_ids, n_samples, self.random_window, generator, "heave")
        return (w[..., 0], w[..., 1], w[..., 2:]) if self.preview_channels else (w[..., 0], w[..., 1])


class RecordedSignal:
    """Windows of a recorded signal (R, K, C) at dt, e.g. measurement noise or a disturbance."""

    def __init__(self, values: torch.Tensor, dt: float, random_window: bool = True, name: str = "signal"):
        values = torch.as_tensor(values)
        if values.ndim == 2:
            values = values[..., None]
        if values.ndim != 3:
            raise ValueError(f"{name}: expected values (R, K) or (R, K, C), got {tuple(values.shape)}")
        if not torch.isfinite(values).all():
            raise ValueError(f"{name}: record contains NaN or inf")
        self.values, self.dt, self.random_window, self.name = values, dt, random_window, name
        self.channels = values.shape[-1]

    def sample(self, env_ids, n_samples, generator):
        return _windows(self.values, env_ids, n_samples, self.random_window, generator, self.name)
