"""Batched TorchRL environment of the heave-compensating winch (paper sections 3-4).

Time alignment: the observation at step k is what sensors measure at t_k = k dt,
[z_w(t_k), zdot_w(t_k), z_winch(t_k), zdot_winch(t_k)] (eq. 24), with measurement noise on the
first two (``env.noise_on: heave``: on the last two, the motion sensor's, which an estimator in front of
the policy reads; `ahc.envs.heave_estimate`). The action u_p,k is held over [t_k, t_{k+1}) and the reward
of the transition (eq. 26) is computed from the true compensated motion z_w(t_{k+1}) + z_winch(t_{k+1}) it produced
(``env.reward``: eq. 26, or the squared error scaled by ``env.reward_scale``).
With a reference (a commanded payload offset r(t), e.g. offset tracking) the observation carries
z_w - r and zdot_w - rdot, so a 4-input policy compensates about the reference, and the reward is
computed from z_w + z_winch - r. A heave source with a preview (`RecordedHeave(..., preview=)`)
appends its P channels, the previewed z_winch(t_k + j stride dt), to the observation: (B, 4 + P).
``env.observe_drive`` appends the drive's own signals after them, sat(x_p) / x_p_max and zdot_w / v_max
(true values: the swash sensor and the drum encoder, no MRU noise), and ``env.observe_pressure`` the load
pressure against the design model's holding pressure, dp / dp_hold - 1 (the drive's pressure transducers,
noise-free), as `ahc.envs.observation` lays out.
``sensor`` / ``actuator`` delay the observed heave and the commands (`ahc.envs.delays`); ``plants`` draws
each env's winch and delays at its reset (`ahc.envs.plant_bank`, robust training) and then reports them
under ``plant`` (B, keys drawn), each on [-1, 1] over its range: for a privileged critic, never the actor.
"""

from __future__ import annotations

import math
import secrets
from dataclasses import dataclass

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from ahc.config_keys import check_count
from ahc.envs.delays import CommandBuffer, env_sensor_and_drive, sensed_record
from ahc.envs.observation import ObservationLayout
from ahc.envs.plant_bank import PlantBank
from ahc.envs.reward import REWARDS, compensation_reward, heave_rms, relative_reward, squared_reward
from ahc.envs.sources import HeaveSource, SignalSource
from ahc.plant import ActuatorConfig
from ahc.plant.distribution import PlantDistribution
from ahc.sensor import SensorConfig
from ahc.winch import PRESSURE_SCALE, WinchParams, WinchStepper

INITIAL_STATES = ("paper", "zero", "equilibrium")
HEAVE_RATES = ("analytic", "forward_difference")
KERNELS = ("auto", "numba", "torch")
NOISE_CHANNELS = ("winch", "heave")


@dataclass(frozen=True)
class EnvConfig:
    """Environment settings. Defaults follow the paper; ``u_max`` follows the paper's code.

    dt: control step [s]; n_substeps: winch sub-steps per control step (swash saturation is
    enforced at each); u_max: action bound |u_p| <= u_max; episode_steps: steps per episode;
    initial_state: 'paper' (x_p ~ U(-1,1), dp ~ U(-1e6,1e6) Pa, zdot_w ~ U(-0.1,0.1) m/s,
    z_w ~ U(0,1) m), 'zero' (the paper's code; the payload first sags a few mm under gravity) or
    'equilibrium' (at rest, dp = the payload's holding pressure); heave_rate: 'analytic' (the true rate at t_k) or
    'forward_difference' ((z[k+1]-z[k])/dt as the paper's code observed: half a step of future);
    kernel: how a step is computed, 'numba' (one compiled loop, CPU only; ahc.envs.fused_step),
    'torch' (batched tensor operations, any device) or 'auto' (numba on CPU, else torch); the two
    agree to rounding (tested); reward: 'paper' (eq. 26), 'squared' (-(e / reward_scale)^2, e the
    compensated motion: its episode mean is the compensated mean square, what the heave compensation %
    measures) or 'relative' (-(e / sigma_z)^2 within sigma_z, linear beyond; sigma_z the RMS heave of
    the env's episode history: the episode mean is -(1 - compensation)^2 in every sea); reward_scale
    [m]: the squared reward's scale; observe_drive: append the drive's swash angle and rope speed
    against their limits to the observation (`ahc.envs.observation`); observe_pressure: append the load
    pressure, dp / dp_hold - 1 with dp_hold the design model's holding pressure [-]; noise_on: which measurements the
    ``noise`` source's two channels are added to, 'winch' (z_w and zdot_w, the paper's placement) or 'heave'
    (z_winch and zdot_winch: the motion sensor's noise, as ahc-evaluate reads it behind an estimator).
    """

    dt: float = 0.1
    n_substeps: int = 10
    u_max: float = 10.0
    episode_steps: int = 3000
    initial_state: str = "paper"
    heave_rate: str = "analytic"
    kernel: str = "auto"
    reward: str = "paper"
    reward_scale: float = 0.05
    observe_drive: bool = False
    observe_pressure: bool = False
    noise_on: str = "winch"

    def __post_init__(self) -> None:
        for key in ("dt", "u_max", "reward_scale"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"env.{key} must be a finite number > 0, got {value!r}")
        for key in ("n_substeps", "episode_steps"):
            check_count(getattr(self, key), f"env.{key}")
        if self.initial_state not in INITIAL_STATES:
            raise ValueError(
                f"env.initial_state must be one of {INITIAL_STATES}, got {self.initial_state!r}"
            )
        if self.heave_rate not in HEAVE_RATES:
            raise ValueError(f"env.heave_rate must be one of {HEAVE_RATES}, got {self.heave_rate!r}")
        if self.kernel not in KERNELS:
            raise ValueError(f"env.kernel must be one of {KERNELS}, got {self.kernel!r}")
        if self.reward not in REWARDS:
            raise ValueError(f"env.reward must be one of {REWARDS}, got {self.reward!r}")
        if self.noise_on not in NOISE_CHANNELS:
            raise ValueError(f"env.noise_on must be one of {NOISE_CHANNELS}, got {self.noise_on!r}")
        for key in ("observe_drive", "observe_pressure"):
            if not isinstance(getattr(self, key), bool):
                raise ValueError(f"env.{key} must be true or false, got {getattr(self, key)!r}")


@dataclass
class _Progress:
    """The envs' mutable state, kept off the nn.Module (whose __setattr__ is slow per step).

    x: (B, 4) winch states; k: (B,) step indices; common_k: while all envs share one step index
    (the usual case: they reset together) it is this int, and a step reads plain slices.
    """

    x: torch.Tensor
    k: torch.Tensor
    common_k: int | None = 0


class HeaveCompensationEnv(EnvBase):
    """B independent winches, each with its own heave history, noise, disturbance and clock.

    Keys: ``observation`` (B, 4 [+ P]) measured [z_w, zdot_w, z_winch, zdot_winch] [+ heave preview];
    ``winch_state``
    (B, 4) true [x_p, dp (MPa), zdot_w (m/s), z_w (m)]; ``heave`` (B, 2) true [z_winch, zdot_winch];
    ``time`` (B, 1) [s]; ``reference`` (B, 2) [r (m), rdot (m/s)] (zero without a reference
    source); ``action`` (B, 1) u_p; ``reward`` (B, 1).
    """

    batch_locked = True

    def __init__(
        self,
        heave: HeaveSource,
        config: EnvConfig = EnvConfig(),
        winch: WinchParams = WinchParams(),
        batch_size: int = 1,
        noise: SignalSource | None = None,
        disturbance: SignalSource | None = None,
        reference: SignalSource | None = None,
        device: torch.device | str | None = None,
        dtype: torch.dtype = torch.float32,
        seed: int | None = None,
        sensor: SensorConfig | None = None,
        actuator: ActuatorConfig | None = None,
        plants: PlantDistribution | None = None,
    ):
        check_count(batch_size, "env.batch_size")
        sources = (("heave", heave), ("noise", noise), ("disturbance", disturbance), ("reference", reference))
        for name, src in sources:
            if src is not None and not math.isclose(src.dt, config.dt):
                raise ValueError(f"{name} source has dt={src.dt} but env.dt={config.dt}")
        if noise is not None and noise.channels != 2:
            raise ValueError(f"noise must have 2 channels (z_w, zdot_w), got {noise.channels}")
        if disturbance is not None and disturbance.channels != 1:
            raise ValueError(f"disturbance must have 1 channel (on zdot_w), got {disturbance.channels}")
        if reference is not None and reference.channels != 2:
            raise ValueError(f"reference must have 2 channels (r, rdot), got {reference.channels}")
        self.sensor, drive_delay = env_sensor_and_drive(sensor, actuator, config.dt, config.n_substeps)
        super().__init__(batch_size=torch.Size([batch_size]), device=device)
        self.config, self.winch_params, self.dtype = config, winch, dtype
        self.heave_source, self.noise_source, self.disturbance_source = heave, noise, disturbance
        self.reference_source = reference
        # Actions are checked here and recorded histories when loaded: no second check per step.
        self.stepper = WinchStepper(
            winch, config.dt, config.n_substeps, dtype=dtype, device=self.device, check_finite=False
        )
        on_cpu = self.device is None or self.device.type == "cpu"
        if config.kernel == "numba" and not on_cpu:
            raise ValueError(f"env.kernel = 'numba' runs on CPU only, the env's device is {self.device}")
        self._bank = None if plants is None or plants.kind == "fixed" else PlantBank(
            plants, winch, self.sensor, actuator or ActuatorConfig(), config.dt, config.n_substeps, batch_size, dtype,
            self.device)
        if self._bank is not None and config.kernel == "numba":
            raise ValueError("env.kernel = 'numba' steps one winch for the batch: train_plant.kind = 'random' "
                             "needs env.kernel = 'torch' or 'auto'")
        self._drive_delay = drive_delay
        longest = drive_delay if self._bank is None else max(drive_delay, self._bank.max_drive_delay)
        self._sent = None if longest == 0 else CommandBuffer(
            torch.full((batch_size,), drive_delay), config.n_substeps, longest, dtype, self.device)
        if config.kernel == "numba" and self._sent is not None and not self._sent.held:
            raise ValueError("env.kernel = 'numba' holds one command a step: an actuator.latency_s that is not a "
                             "whole number of steps needs env.kernel = 'torch' or 'auto'")
        self._numba = None
        if config.kernel != "torch" and on_cpu and self._bank is None and (self._sent is None or self._sent.held):
            from ahc.envs import fused_step
            from ahc.envs.reward import REWARD_THRESHOLD, reward_coefficients

            real = torch.empty((), dtype=dtype).numpy().dtype.type  # the kernel's scalars in the env's dtype
            maps = [t.numpy() for t in self.stepper.held_maps()]
            self._numba = (fused_step.env_step, maps, *map(real, (winch.x_p_max, config.u_max, config.dt)),
                           real(REWARD_THRESHOLD), [t.numpy() for t in reward_coefficients(dtype)],
                           real({"squared": config.reward_scale, "relative": 1.0}.get(config.reward, 0.0)))
        self.rng = torch.Generator()
        self.n_preview = int(getattr(heave, "preview_channels", 0))
        self.layout = ObservationLayout(preview=self.n_preview, drive=config.observe_drive,
                                        pressure=config.observe_pressure)
        self._drive_scale = torch.tensor([[1.0 / winch.x_p_max], [1.0 / winch.max_rope_speed]], dtype=dtype,
                                         device=self.device)
        self._dp_hold = winch.holding_pressure / PRESSURE_SCALE  # [MPa], the design model's
        self._make_specs(batch_size)
        b, dev = batch_size, self.device
        # Heave records one sample longer than the episode when the rate is a forward difference.
        self._n_heave = config.episode_steps + (2 if config.heave_rate == "forward_difference" else 1)
        self._now = _Progress(
            x=torch.zeros(b, 4, dtype=dtype, device=dev), k=torch.zeros(b, dtype=torch.int64, device=dev)
        )
        self._rows = torch.arange(b, device=dev)
        # Histories are stored (time, channel, env): at one step the envs' samples of a channel
        # are contiguous, which is what the batched arithmetic wants.
        self._heave = torch.zeros(self._n_heave, 2, b, dtype=dtype, device=dev)  # z, zdot
        sensed = not self.sensor.is_ideal or (self._bank is not None and self._bank.draws_sensor)
        if sensed and config.heave_rate == "forward_difference":
            raise ValueError("env.heave_rate = 'forward_difference' reads the true heave a step ahead: use "
                             "'analytic' with a sensor latency or scale")
        self._sensed = torch.zeros(self._n_heave, 2, b, dtype=dtype, device=dev) if sensed else None
        self._noise = None if noise is None else torch.zeros(self._n_heave, 2, b, dtype=dtype, device=dev)
        self._dist = None if disturbance is None else torch.zeros(config.episode_steps, 1, b, dtype=dtype, device=dev)
        self._ref = None if reference is None else torch.zeros(self._n_heave, 2, b, dtype=dtype, device=dev)
        self._preview = None if not self.n_preview else torch.zeros(
            self._n_heave, self.n_preview, b, dtype=dtype, device=dev)
        self._no_ref = torch.zeros(2, b, dtype=dtype, device=dev)
        self._sigma = torch.ones(b, dtype=dtype, device=dev)  # the relative reward's heave RMS per env [m]
        self._none = torch.zeros(0, b, dtype=dtype, device=dev).numpy() if self._numba else None  # absent source
        self.set_seed(secrets.randbits(32) if seed is None else seed)  # leaves torch's global RNG alone

    # -- specs ---------------------------------------------------------------------------------
    def _make_specs(self, b: int) -> None:
        f, dev = self.dtype, self.device
        self.observation_spec = Composite(
            observation=Unbounded(shape=(b, self.layout.frame), dtype=f, device=dev),
            winch_state=Unbounded(shape=(b, 4), dtype=f, device=dev),
            heave=Unbounded(shape=(b, 2), dtype=f, device=dev),
            time=Unbounded(shape=(b, 1), dtype=f, device=dev),
            reference=Unbounded(shape=(b, 2), dtype=f, device=dev),
            shape=(b,),
            device=dev,
        )
        if self._bank is not None:  # each env's drawn plant (`PlantBank.context`): a privileged critic's input
            self.observation_spec["plant"] = Unbounded(shape=(b, self._bank.context.shape[1]), dtype=f, device=dev)
        u = self.config.u_max
        self.action_spec = Bounded(-u, u, shape=(b, 1), dtype=f, device=dev)
        self.reward_spec = Unbounded(shape=(b, 1), dtype=f, device=dev)
        flag = Categorical(2, shape=(b, 1), dtype=torch.bool, device=dev)
        self.done_spec = Composite(
            done=flag.clone(), terminated=flag.clone(), truncated=flag.clone(), shape=(b,), device=dev
        )

    # -- TorchRL hooks -------------------------------------------------------------------------
    def _set_seed(self, seed: int | None) -> None:
        self.rng.manual_seed(int(seed))

    def _reset(self, tensordict: TensorDictBase | None, **kwargs) -> TensorDictBase:
        mask = None if tensordict is None else tensordict.get("_reset", None)
        ids = self._rows if mask is None else self._rows[mask.reshape(-1).to(self.device)]
        if len(ids):
            self._reset_envs(ids)
        truncated = torch.zeros(self.batch_size[0], 1, dtype=torch.bool, device=self.device)
        return self._observe(truncated, self._history(self._heave))

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        u = tensordict.get("action").reshape(-1).to(self.dtype)
        if not math.isfinite(u.sum().item()):  # one reduction: NaN or inf anywhere
            raise ValueError("action contains NaN or inf")
        k_max = self._now.common_k if self._now.common_k is not None else int(self._now.k.max())
        if k_max >= self.config.episode_steps:
            raise RuntimeError(
                f"an episode ended after env.episode_steps = {self.config.episode_steps} steps: "
                "reset the env (or the finished envs through '_reset') before stepping on"
            )
        if self._sent is not None:  # what the swash follows over this step
            u = self._sent(u)
        d, x = None if self._dist is None else self._history(self._dist), self._now.x
        if self._now.common_k is None:
            self._now.k += 1
            truncated = (self._now.k >= self.config.episode_steps)[:, None]
        else:
            self._now.common_k += 1
            truncated = torch.full(
                (self.batch_size[0], 1), self._now.common_k >= self.config.episode_steps, device=self.device
            )
        heave = self._history(self._heave)
        if self._numba is not None:
            return self._step_numba(x, u, d, heave, truncated)
        u = u.clamp(-self.config.u_max, self.config.u_max)
        held_d = None if d is None else d[0]
        self._now.x = self.stepper.step(x, u, held_d) if self._bank is None else self._bank.step(x, u, held_d)
        out = self._observe(truncated, heave)
        x, ref = self._now.x, out.get("reference").T
        e = x[:, 3] + heave[0] - ref[0]
        if self.config.reward == "paper":
            r = compensation_reward(e, x[:, 2] + heave[1] - ref[1])
        elif self.config.reward == "relative":
            r = relative_reward(squared_reward(e, self._sigma))
        else:
            r = squared_reward(e, self.config.reward_scale)
        out.set("reward", r[:, None])
        return out

    def _step_proc_data(self, next_tensordict_out: TensorDictBase) -> TensorDictBase:
        """EnvBase's version reshapes the reward and fills missing done keys: ``_step`` already returns
        the reward and all three done flags in their specs' shapes, so only its type checks remain,
        when ``run_type_checks`` asks for them (about a fifth of a small batch's step time)."""
        return super()._step_proc_data(next_tensordict_out) if self.run_type_checks else next_tensordict_out

    # -- internals -----------------------------------------------------------------------------
    def _step_numba(self, x: torch.Tensor, u: torch.Tensor, d: torch.Tensor | None, heave: torch.Tensor,
                    truncated: torch.Tensor) -> TensorDict:
        """The step from states x (B, 4) under u (B,) by the compiled kernel; the envs' clocks have
        already advanced, so the sources' current samples are those at the step's end."""
        kernel, (pg, w_x, w_p, w_d, c), lim, u_max, dt, threshold, (offsets, slopes), reward_scale = self._numba
        b, f, none = self.batch_size[0], self.dtype, self._none

        def now(buffer: torch.Tensor | None):  # (channels, B) numpy view of the current samples, or the stand-in
            return none if buffer is None else self._history(buffer).numpy()

        forward = self.config.heave_rate == "forward_difference"
        ahead = self._history(self._heave, ahead=1)[:1].numpy() if forward else none
        ref = self._no_ref if self._ref is None else self._history(self._ref)
        x_out, obs = torch.empty(4, b, dtype=f), torch.empty(4 + self.n_preview, b, dtype=f)
        reward = torch.empty(b, 1, dtype=f)
        held_d = none if d is None else d.numpy()  # read before the clocks advanced: held over the step
        on_heave = self._noise is not None and self.config.noise_on == "heave"
        kernel(x.T.contiguous().numpy(), u.contiguous().numpy(), pg, w_x, w_p, w_d, c, lim, u_max, held_d,
               heave.numpy(), ahead, none if on_heave else now(self._noise),
               none if self._ref is None else ref.numpy(), now(self._preview), dt, threshold, slopes, offsets,
               reward_scale, x_out.numpy(), obs.numpy(), reward.view(-1).numpy())
        if self._sensed is not None:  # the kernel wrote the true heave: the sensor's, late and scaled
            obs[2:4] = self._history(self._sensed)
        if on_heave:  # the kernel put none on z_w, zdot_w: the motion sensor's noise on the heave channels
            obs[2:4] += self._history(self._noise)
        self._now.x = x_out.T
        if self.config.reward == "relative":  # the kernel's squared reward at scale 1, divided per env
            reward = relative_reward(reward / self._sigma[:, None].square())
        obs = self._drive_signals(obs, x_out)
        return TensorDict(
            {"observation": obs.T, "winch_state": self._now.x, "heave": heave.T, "time": self._time(),
             "reference": ref.T, "done": truncated, "terminated": torch.zeros_like(truncated),
             "truncated": truncated, "reward": reward},
            batch_size=self.batch_size, device=self.device,
        )

    def _drive_signals(self, obs: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
        """obs (n, B) with the drive's signals from states x (4, B) appended as the config asks:
        sat(x_p) / x_p_max and zdot_w / v_max, then dp / dp_hold - 1."""
        parts = [obs]
        if self.config.observe_drive:
            lim = self.winch_params.x_p_max
            parts.append(torch.stack([x[0].clamp(-lim, lim), x[2]]) * self._drive_scale)
        if self.config.observe_pressure:
            parts.append(x[1:2] / self._dp_hold - 1.0)
        return torch.cat(parts) if len(parts) > 1 else obs

    def _time(self) -> torch.Tensor:
        """(B, 1) each env's current time [s]."""
        if self._now.common_k is not None:
            return torch.full((self.batch_size[0], 1), self._now.common_k * self.config.dt, dtype=self.dtype,
                              device=self.device)
        return (self._now.k[:, None] * self.config.dt).to(self.dtype)

    def _reset_envs(self, ids: torch.Tensor) -> None:
        n, gen, dev = len(ids), self.rng, self.device
        z, zdot, *preview = self.heave_source.sample(ids.cpu(), self._n_heave, gen)
        self._store(self._heave, ids, torch.stack([z, zdot], dim=-1))
        draws = None if self._bank is None else self._bank.restart(ids, gen)
        if self._sensed is not None:
            records, dt = torch.stack([z, zdot], dim=-1), self.config.dt
            self._store(self._sensed, ids, sensed_record(records, self.sensor, dt) if draws is None else
                        torch.stack([sensed_record(r, draw.sensor, dt) for r, draw in zip(records, draws)]))
        if self._sent is not None:
            delays = [self._drive_delay] * len(ids) if draws is None else [draw.drive_delay for draw in draws]
            self._sent.set_delays(ids.to(self.device), torch.tensor(delays, device=self.device))
        if self.config.reward == "relative":
            self._sigma = self._sigma.index_put((ids.to(self.device),), heave_rms(z).to(self.device, self.dtype))
        if self._preview is not None:
            self._store(self._preview, ids, preview[0])
        if self._noise is not None:
            self._store(self._noise, ids, self.noise_source.sample(ids.cpu(), self._n_heave, gen))
        if self._dist is not None:
            self._store(self._dist, ids, self.disturbance_source.sample(ids.cpu(), self.config.episode_steps, gen))
        if self._ref is not None:
            self._store(self._ref, ids, self.reference_source.sample(ids.cpu(), self._n_heave, gen))
        if self.config.initial_state == "paper":
            lo = torch.tensor([-1.0, -1.0, -0.1, 0.0], dtype=torch.float64)
            hi = torch.tensor([1.0, 1.0, 0.1, 1.0], dtype=torch.float64)
            x0 = lo + (hi - lo) * torch.rand(n, 4, generator=gen, dtype=torch.float64)
        else:
            x0 = torch.zeros(n, 4, dtype=torch.float64)
            if self.config.initial_state == "equilibrium":
                x0[:, 1] = self.winch_params.holding_pressure / PRESSURE_SCALE
        # Out of place: earlier outputs hold references to self._now.x.
        self._now.x = self._now.x.index_put((ids,), x0.to(dev, self.dtype))
        if len(ids) == self.batch_size[0]:
            self._now.k.zero_()
            self._now.common_k = 0
        else:
            if self._now.common_k is not None:
                self._now.k.fill_(self._now.common_k)
                self._now.common_k = None if self._now.common_k else 0
            self._now.k[ids] = 0

    def _history(self, buffer: torch.Tensor, ahead: int = 0) -> torch.Tensor:
        """(channels, B): each env's sample ``ahead`` steps after its current one."""
        if self._now.common_k is not None:
            return buffer[self._now.common_k + ahead]
        return buffer[self._now.k + ahead, :, self._rows].T

    def _store(self, buffer: torch.Tensor, ids: torch.Tensor, values: torch.Tensor) -> None:
        """Write histories (n, K) or (n, K, channels) of envs ``ids`` into a (K, channels, B) buffer."""
        values = values.to(self.device, self.dtype)
        buffer[:, :, ids.to(self.device)] = values.reshape(*values.shape[:2], -1).permute(1, 2, 0)

    def _observe(self, truncated: torch.Tensor, heave: torch.Tensor) -> TensorDict:
        """Measured observation and true signals at each env's current step, given its true
        heave (2, B); episodes only truncate (no terminal state)."""
        if self.config.heave_rate == "forward_difference":
            rate_obs = (self._history(self._heave, ahead=1)[0] - heave[0]) / self.config.dt
        else:
            rate_obs = heave[1]
        z_w, zdot_w = self._now.x[:, 3], self._now.x[:, 2]
        z_heave = heave[0]
        if self._sensed is not None:
            z_heave, rate_obs = self._history(self._sensed)
        if self._noise is not None:
            noise = self._history(self._noise)
            if self.config.noise_on == "heave":
                z_heave, rate_obs = z_heave + noise[0], rate_obs + noise[1]
            else:
                z_w, zdot_w = z_w + noise[0], zdot_w + noise[1]
        ref = self._no_ref if self._ref is None else self._history(self._ref)
        if self._ref is not None:
            z_w, zdot_w = z_w - ref[0], zdot_w - ref[1]
        measured = torch.stack([z_w, zdot_w, z_heave, rate_obs])
        if self._preview is not None:
            measured = torch.cat([measured, self._history(self._preview)])
        measured = self._drive_signals(measured, self._now.x.T)
        out = {
            # (B, n) views of feature-major tensors: 10x cheaper than stacking on dim -1
            "observation": measured.T,
            "winch_state": self._now.x,
            "heave": heave.T,
            "time": self._time(),
            "reference": ref.T,
            "done": truncated,
            "terminated": torch.zeros_like(truncated),
            "truncated": truncated,
        }
        if self._bank is not None:
            out["plant"] = self._bank.context
        return TensorDict(out, batch_size=self.batch_size, device=self.device)
