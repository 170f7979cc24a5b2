"""Evaluate a controller in a case: batched closed-loop runs over sea states x seeds, metrics, PSDs, traces.

The exogenous signals of one evaluation (`Exogenous`) are drawn once, on the controller's step dt,
from the same components as the paper-grid records (waves.dt, 0.1 s): a controller at 100 Hz and a
policy at 10 Hz face the same sea, noise and disturbance. Metrics, PSDs and traces are computed on
the record grid (every `stride`-th sample), as the paper's Table 3 on its 0.1 s samples, from the
settle time on (``settle_s``: the start-up from rest while the ship is mid-wave is left out; 0 scores
the whole history).
Time alignment: the compensated motion at t_k is z_w(t_k) + z_winch(t_k) with z_w the true winch
state at t_k; the control u_k applied over [t_k, t_k+1) is computed from measurements at t_k.
Executors, equal to each other on the same signals (tested): `run_law` (a `LinearLaw`, compiled),
`run_actor` (a plain module obs -> u_p, e.g. a trained actor), `run_policy` (any TorchRL policy,
through the env itself) and `run_mpc` (the receding-horizon QP with its heave preview).
"""

from __future__ import annotations

import hashlib
import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields, replace

import numpy as np
import pandas as pd
import torch

from ahc.controllers.law import LinearLaw
from ahc.controllers.mpc import ModelPredictiveController
from ahc.envs.observation import ObservationLayout
from ahc.estimation import EstimatorConfig, estimate_heave
from ahc.envs.reward import compensation_reward
from ahc.evaluation import metrics
from ahc.evaluation.fast_loop import run_linear_law
from ahc.ocean.ship_motion import WinchHeaveModel
from ahc.optimal.oracle import OracleConfig, oracle_rollout, settle_steps
from ahc.prediction.preview import PreviewConfig
from ahc.sensor.mru import MruModel
from ahc.signals import FlatSpectrum, OffsetProfile, band_limited
from ahc.winch import PRESSURE_SCALE, WinchParams


@dataclass(frozen=True)
class Scenario:
    """A test case of the paper (section 5): its name, and the commanded offset (offset tracking) or None.
    Noise and disturbance are chosen beside it (config groups ``noise``, ``disturbance``)."""

    name: str = "compensation"
    reference: OffsetProfile | None = None


@dataclass(frozen=True)
class Exogenous:
    """What the controller faces, (B, K) on t_k = k dt: run b is (sea_states[b], seeds[b]).

    z, zdot: true winch heave [m], rate [m/s]; noise (B, K, 2) on measured z_w [m], zdot_w [m/s];
    disturbance (B, K) [m/s^2]; reference (B, K, 2) [r (m), rdot (m/s)]; None where absent.
    stride: samples per record step (metrics grid dt * stride); headings: each run's wave heading [deg]
    (None: not known, e.g. a recorded history). sensed_z, sensed_zdot (B, K): the heave [m] and rate
    [m/s] the motion sensor tells the controller at t_k (`ahc.sensor`: late, scaled); None: z, zdot.
    estimated: sensed_z, sensed_zdot are an estimate from the noisy measurement (`ahc.estimation`), so the
    noise is already in them and the controller is not given it again.
    """

    sea_states: tuple[str, ...]
    seeds: tuple[int, ...]
    dt: float
    stride: int
    z: np.ndarray
    zdot: np.ndarray
    noise: np.ndarray | None = None
    disturbance: np.ndarray | None = None
    reference: np.ndarray | None = None
    headings: tuple[float, ...] | None = None
    sensed_z: np.ndarray | None = None
    sensed_zdot: np.ndarray | None = None
    estimated: bool = False

    @property
    def input_noise(self) -> np.ndarray | None:
        """The noise (B, K, 2) added to what the controller is told: None once an estimator has seen it."""
        return None if self.estimated else self.noise

    @property
    def seen_z(self) -> np.ndarray:
        """The heave [m] (B, K) the sensor reports at t_k, before noise."""
        return self.z if self.sensed_z is None else self.sensed_z

    @property
    def seen_zdot(self) -> np.ndarray:
        """The heave rate [m/s] (B, K) the sensor reports at t_k, before noise."""
        return self.zdot if self.sensed_zdot is None else self.sensed_zdot

    @property
    def measured_z(self) -> np.ndarray:
        """The heave the controller is told at t_k [m] (B, K): what the sensor sees + its noise, or the estimate."""
        return self.seen_z if self.input_noise is None else self.seen_z + self.input_noise[..., 0]

    @property
    def measured_zdot(self) -> np.ndarray:
        """The heave rate the controller is told at t_k [m/s] (B, K), as `measured_z`."""
        return self.seen_zdot if self.input_noise is None else self.seen_zdot + self.input_noise[..., 1]

    def rows(self, runs: slice) -> Exogenous:
        """The runs ``runs`` of this batch, every (B, ...) array and per-run tuple cut alike."""
        cut = {f: getattr(self, f)[runs] for f in ("sea_states", "seeds", "z", "zdot", "noise", "disturbance",
                                                   "reference", "headings", "sensed_z", "sensed_zdot")
               if getattr(self, f) is not None}
        return replace(self, **cut)

    @property
    def labels(self) -> list[str]:
        """``sea/seed_N`` per run; ``sea@H deg/seed_N`` when the runs span several headings."""
        if self.headings is None or len(set(self.headings)) < 2:
            return [f"{sea}/seed_{seed}" for sea, seed in zip(self.sea_states, self.seeds)]
        return [f"{sea}@{h:g}deg/seed_{seed}" for sea, h, seed in zip(self.sea_states, self.headings, self.seeds)]


def _seed(seed: int, sea_index: int, stream: int) -> int:
    """An independent 32-bit seed per (seed, sea state, stream: 0 heave, 1 noise, 2 disturbance, 3 the
    MRU's drift)."""
    return int(np.random.SeedSequence([seed, sea_index, stream]).generate_state(1)[0])


def stream_seeds(sea_states: Sequence[str], seeds: Sequence[int], stream: int) -> list[int]:
    """One 32-bit seed per run (sea_states[b], seeds[b]) for ``stream`` (`_seed`), the sea states indexed
    in their order of first appearance."""
    index = {name: i for i, name in enumerate(dict.fromkeys(sea_states))}
    return [_seed(seed, index[sea], stream) for sea, seed in zip(sea_states, seeds)]


def check_stride(record_dt: float, dt: float) -> int:
    """record_dt / dt as an integer, or a ValueError naming both steps."""
    stride = round(record_dt / dt)
    if stride < 1 or not math.isclose(stride * dt, record_dt, rel_tol=1e-9):
        raise ValueError(f"the control step {dt} s must divide the record step {record_dt} s")
    return stride


def synthetic_heave(
    models: Mapping[str, WinchHeaveModel], seeds: Sequence[int], duration: float, record_dt: float, dt: float,
    delay: float = 0.0, response: Callable[[np.ndarray], np.ndarray] | None = None,
) -> tuple[tuple[str, ...], tuple[int, ...], np.ndarray, np.ndarray]:
    """(sea_states, seeds, z, zdot) for every (sea state, seed), sea states outer, (B, K) at dt [s]:
    the components of records at record_dt sampled at dt. Each realisation has its own seed, from the seed
    and the sea state's position in ``models``: adding a seed, or a sea state after the others, does not
    change them; removing or reordering sea states does (``~sea_state.slight`` gives the moderate sea
    another history). delay [s]: the same seas seen that late,
    z(t_k - delay) (exact); response(omega): through that complex gain (`WinchHeaveModel.sample`)."""
    check_stride(record_dt, dt)
    if not seeds:
        raise ValueError("seeds is empty: give at least one seed")
    seas, runs, z, zdot = [], [], [], []
    for i, (name, model) in enumerate(models.items()):
        for seed in seeds:
            h = model.sample(1, duration, dt, [_seed(seed, i, 0)], dtype=torch.float64, component_dt=record_dt,
                             delay=delay, response=response)
            seas.append(name)
            runs.append(int(seed))
            z.append(h.z[0].numpy())
            zdot.append(h.zdot[0].numpy())
    return tuple(seas), tuple(runs), np.stack(z), np.stack(zdot)


def resample_record(z: np.ndarray, zdot: np.ndarray, record_dt: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Recorded heave z [m], rate [m/s] (B, K) at record_dt -> (B, K') at dt by linear interpolation."""
    check_stride(record_dt, dt)
    t = np.arange(z.shape[1]) * record_dt
    fine = np.arange(round(t[-1] / dt) + 1) * dt
    return tuple(np.stack([np.interp(fine, t, row) for row in x]) for x in (z, zdot))


def exogenous(
    sea_states: Sequence[str],
    seeds: Sequence[int],
    z: np.ndarray,
    zdot: np.ndarray,
    record_dt: float,
    dt: float,
    noise: FlatSpectrum | None = None,
    disturbance: FlatSpectrum | None = None,
    reference: OffsetProfile | None = None,
    headings: Sequence[float] | None = None,
) -> Exogenous:
    """Complete heave histories (B, K) at dt with noise, disturbance and reference, each realisation
    seeded from its (seed, sea state) (the sea states' order of first appearance); headings: each
    run's wave heading [deg], or None."""
    b, n = z.shape
    duration = (n - 1) * dt
    nz, dist = [], []
    for noise_seed, dist_seed in zip(stream_seeds(sea_states, seeds, 1), stream_seeds(sea_states, seeds, 2)):
        if noise is not None:
            gen = torch.Generator().manual_seed(noise_seed)
            nz.append(band_limited(noise, 1, duration, dt, gen, channels=2)[0].numpy())
        if disturbance is not None:
            gen = torch.Generator().manual_seed(dist_seed)
            dist.append(band_limited(disturbance, 1, duration, dt, gen)[0, :, 0].numpy())
    ref = None
    if reference is not None:
        r, rdot = reference.evaluate(np.arange(n) * dt)
        ref = np.broadcast_to(np.stack([r, rdot], axis=-1), (b, n, 2)).copy()
    return Exogenous(
        tuple(sea_states), tuple(int(s) for s in seeds), dt, check_stride(record_dt, dt), z, zdot,
        np.stack(nz) if nz else None, np.stack(dist) if dist else None, ref,
        None if headings is None else tuple(float(h) for h in headings),
    )


@dataclass(frozen=True)
class Rollout:
    """states (B, K, 4) [x_p, dp (MPa), zdot_w, z_w] at t_k; actions (B, K) u_p over [t_k, t_k+1). With a
    teacher (`run_actor`): observations (B, K, n_obs), what the actor was given at t_k, and teacher_actions
    (B, K), the teacher's command in the same state."""

    states: np.ndarray
    actions: np.ndarray
    observations: np.ndarray | None = None
    teacher_actions: np.ndarray | None = None

    @staticmethod
    def concatenate(parts: Sequence[Rollout]) -> Rollout:
        """One rollout of the runs of ``parts``, in their order."""
        return Rollout(*(None if getattr(parts[0], f.name) is None
                         else np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(Rollout)))


def run_law(law: LinearLaw, exo: Exogenous, winch: WinchParams = WinchParams(), n_substeps: int = 1,
            actuator_delay: int = 0) -> Rollout:
    """The closed loop from rest (zero winch state) in the compiled kernel, on the plant ``winch``, the
    law seeing the sensed heave; actuator_delay: sub-steps from a command to the swash."""
    if not math.isclose(law.dt, exo.dt, rel_tol=1e-9):
        raise ValueError(f"controller {law.name} runs at dt = {law.dt} s but the signals are at {exo.dt} s")
    r = run_linear_law(
        law, exo.seen_z, exo.seen_zdot, winch, n_substeps, noise=exo.input_noise, disturbance=exo.disturbance,
        reference=exo.reference, actuator_delay=actuator_delay,
    )
    return Rollout(r.states, r.actions)


@torch.no_grad()
def run_actor(
    actor: torch.nn.Module, exo: Exogenous, winch: WinchParams = WinchParams(), n_substeps: int = 10,
    u_max: float = 10.0, dtype: torch.dtype = torch.float32, preview: PreviewConfig | None = None,
    drive: bool = False, history: int = 1, design: WinchParams | None = None, actuator_delay: int = 0,
    base: LinearLaw | None = None, teacher: Callable[[int, np.ndarray], np.ndarray] | None = None,
    follow: np.ndarray | None = None, pressure: bool = False,
) -> Rollout:
    """The closed loop of a plain module observation (B, n_obs) -> u_p (B, 1) (a trained actor) at
    exo.dt, from rest: the env's semantics (observation [z_w - r, zdot_w - rdot, z_winch, zdot_winch]
    with noise and the sensed heave, u clipped to u_max, n_substeps winch sub-steps, then the heave
    preview of `preview`, predicted from the measured heave z_winch + noise, then with ``drive`` the
    drive's signals, with ``pressure`` the load pressure, and ``history`` frames stacked as
    `ahc.envs.observation` lays out) without its per-step TensorDict overhead. An actor whose input width
    (``n_inputs``) differs from that layout is refused. winch: the plant simulated; design (default: the
    plant): the model whose x_p_max, rope speed and holding pressure scale the drive's signals;
    actuator_delay: sub-steps from a command to the swash; base: the law whose command a residual policy
    corrects (`ahc.envs.base_law`, the same recursion; the caller builds it on the design model). teacher:
    a callable (k, state (B, 4) float64) -> command (B,) queried at every step (imitation,
    `ahc.agents.imitation`); the rollout then keeps the observations and the teacher's commands, and the
    runs where ``follow`` (B,) bool is true apply the teacher's command instead of the actor's."""
    from ahc.controllers.policy import LinearLawModule
    from ahc.plant import CommandQueue
    from ahc.winch import WinchStepper

    steps = preview.steps if preview is not None else 0
    layout = ObservationLayout(preview=steps, drive=drive, history=history, base=base is not None, pressure=pressure)
    needs = getattr(actor, "n_inputs", layout.width)
    if needs != layout.width:
        raise ValueError(f"the policy takes {needs} inputs but this evaluation gives it {layout.describe()}: "
                         "evaluate it with the preview, drive and history of its policy.json ('observation')")
    b, k = exo.z.shape
    stepper = WinchStepper(winch, exo.dt, n_substeps, dtype=dtype, check_finite=False)

    def col(x, default=0.0):
        return torch.full((k, b), default, dtype=dtype) if x is None else torch.as_tensor(x, dtype=dtype).T.contiguous()

    z, zdot = col(exo.seen_z), col(exo.seen_zdot)
    noise = exo.input_noise
    nz = col(None) if noise is None else col(noise[..., 0])
    nzd = col(None) if noise is None else col(noise[..., 1])
    r = col(None) if exo.reference is None else col(exo.reference[..., 0])
    rd = col(None) if exo.reference is None else col(exo.reference[..., 1])
    d = None if exo.disturbance is None else col(exo.disturbance)
    # frame = x @ select + offset: [z_w + noise - r, zdot_w + noise - rdot, z_winch, zdot_winch]
    offset = torch.stack([nz - r, nzd - rd, z, zdot], dim=-1)  # (k, b, 4)
    select = torch.zeros(4, 4, dtype=dtype)
    select[3, 0] = select[2, 1] = 1.0
    if steps:
        ahead = torch.as_tensor(preview.channels(exo.z, exo.measured_z, exo.dt), dtype=dtype).transpose(0, 1)
        offset = torch.cat([offset, ahead], dim=-1)  # (k, b, 4 + P)
        select = torch.cat([select, torch.zeros(4, steps, dtype=dtype)], dim=1)
    if drive:  # zdot_w / v_max from the state; sat(x_p) / x_p_max below
        rope = torch.zeros(4, 2, dtype=dtype)
        rope[2, 1] = 1.0 / (design or winch).max_rope_speed
        offset = torch.cat([offset, torch.zeros(k, b, 2, dtype=dtype)], dim=-1)
        select = torch.cat([select, rope], dim=1)
    if pressure:  # dp / dp_hold - 1, dp [MPa] the state's second entry
        load = torch.zeros(4, 1, dtype=dtype)
        load[1, 0] = PRESSURE_SCALE / (design or winch).holding_pressure
        offset = torch.cat([offset, torch.full((k, b, 1), -1.0, dtype=dtype)], dim=-1)
        select = torch.cat([select, load], dim=1)
    if base is not None:  # u_base / u_max, set below
        if not math.isclose(base.dt, exo.dt, rel_tol=1e-9):
            raise ValueError(f"base law {base.name} runs at dt = {base.dt} s but the signals are at {exo.dt} s")
        offset = torch.cat([offset, torch.zeros(k, b, 1, dtype=dtype)], dim=-1)
        select = torch.cat([select, torch.zeros(4, 1, dtype=dtype)], dim=1)
        law = LinearLawModule(base, torch.float64)
        law_state = torch.zeros(b, base.n_states, dtype=torch.float64)  # n = 0: a static law
        reference = torch.stack([r, rd], dim=-1)  # (k, b, 2)
    net_dtype = next(itertools.chain(actor.parameters(), actor.buffers()), torch.empty(0, dtype=dtype)).dtype
    x = torch.zeros(b, 4, dtype=dtype)
    states = torch.empty(k, b, 4, dtype=dtype)
    actions = torch.empty(k, b, dtype=dtype)
    frames = None  # (b, history, frame): the last frames, oldest first
    lim, scale, swash = winch.x_p_max, (design or winch).x_p_max, layout.swash
    sent = CommandQueue(actuator_delay, n_substeps)
    if teacher is not None:
        seen, taught = torch.empty(k, b, layout.width, dtype=dtype), torch.empty(k, b, dtype=dtype)
        follow = torch.zeros(b, dtype=torch.bool) if follow is None else torch.as_tensor(follow, dtype=torch.bool)
    for i in range(k):
        states[i] = x
        obs = torch.addmm(offset[i], x, select)
        if drive:
            obs[:, swash] = x[:, 0].clamp(-lim, lim) / scale
        if base is not None:
            y = LinearLawModule.measurements(obs, reference[i], x).double()
            obs[:, -1] = (law.command(y, law_state) / u_max).to(dtype)
        if history > 1:
            frames = (obs[:, None].repeat(1, history, 1) if frames is None
                      else torch.cat([frames[:, 1:], obs[:, None]], 1))
            obs = frames.reshape(b, -1)
        u = actor(obs.to(net_dtype)).reshape(b).to(dtype).clamp(-u_max, u_max)
        if teacher is not None:
            seen[i] = obs
            taught[i] = torch.as_tensor(teacher(i, x.double().numpy()), dtype=dtype).clamp(-u_max, u_max)
            u = torch.where(follow, taught[i], u)
        actions[i] = u
        if base is not None:
            law_state = law.advance(law_state, y, u.double())
        x = stepper.step(x, sent(u), None if d is None else d[i])
    rollout = Rollout(states.transpose(0, 1).double().numpy(), actions.T.double().numpy())
    if teacher is None:
        return rollout
    return replace(rollout, observations=seen.transpose(0, 1).numpy(), teacher_actions=taught.T.numpy())


def run_mpc(mpc: ModelPredictiveController, exo: Exogenous, winch: WinchParams = WinchParams(),
            n_substeps: int = 10, actuator_delay: int = 0, latency_s: float = 0.0) -> Rollout:
    """The closed loop of `ModelPredictiveController` at exo.dt on the plant ``winch``, from rest: at t_k
    it measures the winch state and gets the heave preview of its config (`ahc.prediction.preview`, from
    the measured heave z_winch + noise for ``predicted`` and ``none``; ``perfect`` is the true future)
    and the commanded reference over the horizon; the disturbance acts on the plant only;
    actuator_delay: sub-steps from a command to the swash; latency_s [s]: the sensed heave's latency to
    compensate (`ahc.prediction.latency`: ``predicted`` predicts latency_s further, ``none`` holds the
    heave now predicted)."""
    from ahc.plant import CommandQueue
    from ahc.prediction.latency import predict_from_late
    from ahc.prediction.preview import heave_preview
    from ahc.winch import WinchStepper

    cfg = mpc.cfg
    if not math.isclose(cfg.dt, exo.dt, rel_tol=1e-9):
        raise ValueError(f"controller mpc runs at dt = {cfg.dt} s but the signals are at {exo.dt} s")
    b, k = exo.z.shape
    if latency_s > 0 and cfg.preview != "perfect":
        ahead = predict_from_late(exo.measured_z, latency_s, exo.dt, cfg.horizon if cfg.preview == "predicted" else 0,
                                  cfg.predictor, rate=exo.seen_zdot)
        target = ahead[..., 1:] if cfg.preview == "predicted" else np.repeat(ahead, cfg.horizon, axis=-1)
    else:
        target = heave_preview(cfg.preview, exo.z, exo.measured_z, cfg.horizon, exo.dt, cfg.predictor)
    if exo.reference is not None:
        target = target - heave_preview("perfect", exo.reference[..., 0], exo.reference[..., 0], cfg.horizon, exo.dt)
    stepper = WinchStepper(winch, exo.dt, n_substeps, dtype=torch.float64, check_finite=False)
    d = None if exo.disturbance is None else torch.as_tensor(exo.disturbance, dtype=torch.float64)
    mpc.reset(b)
    sent = CommandQueue(actuator_delay, n_substeps)
    x = torch.zeros(b, 4, dtype=torch.float64)
    states, actions = np.empty((b, k, 4)), np.empty((b, k))
    for i in range(k):
        states[:, i] = x.numpy()
        actions[:, i] = mpc.act(states[:, i], target[:, i])
        x = stepper.step(x, sent(torch.from_numpy(actions[:, i])), None if d is None else d[:, i])
    return Rollout(states, actions)


def run_policy(
    policy, exo: Exogenous, winch: WinchParams = WinchParams(), n_substeps: int = 1, u_max: float = 10.0,
    transform=None, dtype: torch.dtype = torch.float64, preview: PreviewConfig | None = None,
    drive: bool = False, estimator=None, pressure: bool = False,
) -> Rollout:
    """The closed loop of any TorchRL policy through `HeaveCompensationEnv` at exo.dt, from rest.

    transform: an env transform the policy needs (e.g. `controller_primer`, or
    `ahc.envs.observation.history_transform` for a policy with history). Slower than `run_law`
    (the env's per-step overhead, docs/benchmarks.md) but it runs whatever acts on the env's keys.
    preview: the heave preview appended to the observation (as `run_actor`); drive: the drive's signals too;
    pressure: the load pressure too;
    estimator: a `KalmanHeaveEstimator` the env's observation goes through (`ahc.envs.heave_estimate`, as
    ahc-train trains behind it), the noise then on the heave channels (run_actor behind `with_estimate`).
    """
    from torchrl.envs import Compose, TransformedEnv

    from ahc.envs import EnvConfig, HeaveCompensationEnv, RecordedHeave, RecordedSignal
    from ahc.envs.heave_estimate import KalmanHeaveObservation

    if exo.sensed_z is not None or exo.sensed_zdot is not None:
        raise ValueError("run_policy runs the env, which observes the heave itself: a sensor delay or scale, "
                         "or an estimator, needs run_actor or run_law")
    b, k = exo.z.shape
    cfg = EnvConfig(dt=exo.dt, n_substeps=n_substeps, u_max=u_max, episode_steps=k - 1, initial_state="zero",
                    observe_drive=drive, observe_pressure=pressure, noise_on="winch" if estimator is None else "heave")

    def record(x, name):
        return None if x is None else RecordedSignal(torch.as_tensor(x), exo.dt, random_window=False, name=name)

    ahead = None
    if preview is not None and preview.steps:
        ahead = torch.as_tensor(preview.channels(exo.z, exo.measured_z, exo.dt))
    heave = RecordedHeave(torch.as_tensor(exo.z), torch.as_tensor(exo.zdot), exo.dt, random_window=False, preview=ahead)
    env = HeaveCompensationEnv(
        heave, cfg, winch,
        batch_size=b, noise=record(exo.noise, "noise"), disturbance=record(exo.disturbance, "disturbance"),
        reference=record(exo.reference, "reference"), dtype=dtype, seed=0,
    )
    transforms = [] if estimator is None else [KalmanHeaveObservation(estimator, k - 1)]
    transforms += [] if transform is None else [transform]
    if transforms:
        env = TransformedEnv(env, transforms[0] if len(transforms) == 1 else Compose(*transforms))
    with torch.no_grad():
        td = env.rollout(k - 1, policy, break_when_any_done=False)
    states = torch.cat([td["winch_state"], td["next", "winch_state"][:, -1:]], dim=1)
    actions = torch.cat([td["action"][..., 0], torch.full((b, 1), float("nan"), dtype=dtype)], dim=1)
    return Rollout(states.numpy(), actions.numpy())


def signals(exo: Exogenous, rollout: Rollout) -> dict[str, np.ndarray]:
    """Named (B, K') histories on the record grid (units as `ahc.evaluation.traces.UNITS`)."""
    s = exo.stride
    st = rollout.states[:, ::s]
    z, zdot = exo.z[:, ::s], exo.zdot[:, ::s]
    ref = np.zeros((*z.shape, 2)) if exo.reference is None else exo.reference[:, ::s]
    compensated = st[..., 3] + z
    reward = compensation_reward(
        torch.as_tensor(compensated - ref[..., 0]), torch.as_tensor(st[..., 2] + zdot - ref[..., 1])
    ).numpy()
    out = {
        "z_winch": z, "z_w": st[..., 3], "compensated": compensated, "reference": ref[..., 0],
        "u_p": rollout.actions[:, ::s], "x_p": st[..., 0], "pressure": st[..., 1], "reward": reward,
    }
    if exo.noise is not None:
        out["noise_z"], out["noise_zdot"] = exo.noise[:, ::s, 0], exo.noise[:, ::s, 1]
    if exo.estimated:  # the heave estimate the controller acts on
        out["z_estimated"] = exo.seen_z[:, ::s]
    if exo.disturbance is not None:
        out["disturbance"] = exo.disturbance[:, ::s]
    return out


def scored(settle_s: float, record_dt: float, k: int) -> slice:
    """The samples of a K-sample record (step record_dt [s]) that the metrics score: t_k >= settle_s."""
    if isinstance(settle_s, bool) or not isinstance(settle_s, (int, float)) or not math.isfinite(settle_s) \
            or settle_s < 0:
        raise ValueError(f"settle_s must be a finite number >= 0 s, got {settle_s!r}")
    start = settle_steps(settle_s, record_dt)
    if k - start < 2:
        raise ValueError(f"settle_s = {settle_s} s leaves fewer than 2 samples of a {(k - 1) * record_dt:g} s history")
    return slice(start, None)


def metrics_table(
    exo: Exogenous, sig: Mapping[str, np.ndarray], controller: str, scenario: Scenario, winch: WinchParams,
    u_max: float, settle_s: float = 0.0,
) -> pd.DataFrame:
    """One row per run: the paper's metrics (section 5) and ours, on the record grid from settle_s [s] on."""
    record_dt = exo.dt * exo.stride
    k = sig["z_winch"].shape[1]
    keep = scored(settle_s, record_dt, k)
    sig = {name: v[:, keep] for name, v in sig.items()}
    z, err = sig["z_winch"], sig["compensated"] - sig["reference"]
    gain_error, timing_error = metrics.gain_and_timing_error(z, exo.zdot[:, ::exo.stride][:, keep], err)
    rows = {
        "sea_state": exo.sea_states, "seed": exo.seeds, "controller": controller, "scenario": scenario.name,
        "compensation_pct": metrics.heave_compensation_pct(z, err),
        "uncompensated_rms_m": metrics.rms(z), "compensated_rms_m": metrics.rms(err),
        "compensated_max_abs_m": metrics.max_abs(err),
        "u_saturated_pct": 100 * metrics.saturation_fraction(sig["u_p"], u_max),
        "swash_saturated_pct": 100 * metrics.saturation_fraction(sig["x_p"], winch.x_p_max),
        "rms_control_effort": metrics.rms_control_effort(sig["u_p"]),
        "gain_error_pct": 100 * gain_error, "timing_error_ms": 1000 * timing_error,
        "mean_reward": sig["reward"].mean(axis=-1),
        "control_dt_s": exo.dt, "duration_s": (k - 1) * record_dt, "settle_s": float(settle_s),
    }
    if exo.headings is not None:
        rows["heading_deg"] = exo.headings
    if scenario.reference is not None:
        p = scenario.reference
        t = np.arange(k)[keep] * record_dt
        window = (t >= p.start) & (t <= p.end)
        rows["tracking_rms_m"] = metrics.tracking_rms_error(sig["compensated"][:, window], sig["reference"][:, window])
    if "noise_z" in sig:
        rows["snr_db"] = metrics.snr_db(z, sig["noise_z"])
    if "z_estimated" in sig:  # the estimate's error as the noise of eq. (29)
        rows["estimate_snr_db"] = metrics.snr_db(z, sig["z_estimated"] - z)
    return pd.DataFrame(rows)


def sensor_error_rms(exo: Exogenous, settle_s: float = 0.0) -> np.ndarray:
    """(B,) RMS [m] of the heave the sensor reports less the true heave, on the record grid from settle_s
    [s] on: its latency, scale, MRU filter and drift (the noise group's noise apart; 0 for an ideal sensor).
    Call it before an estimator replaces what the controller sees."""
    keep = scored(settle_s, exo.dt * exo.stride, exo.z[:, ::exo.stride].shape[1])
    return metrics.rms((exo.seen_z - exo.z)[:, ::exo.stride][:, keep])


def with_estimate(exo: Exogenous, estimator: EstimatorConfig, noise: FlatSpectrum | None = None,
                  mru: MruModel | None = None, measured: Exogenous | None = None) -> Exogenous:
    """exo with the controller told the ``estimator``'s heave and rate (`ahc.estimation.estimate_heave`) from
    the sensor's samples, read at each control step: ``measured``'s (the same runs at a whole fraction of
    exo's step: a faster sensor) or exo's own; noise: the noise group's spectrum; mru: the MRU's data sheet.
    ``kind: none``: exo as it is."""
    if estimator.kind == "none":
        return exo
    measured = exo if measured is None else measured
    n = check_stride(exo.dt, measured.dt)
    z_hat, zdot_hat = estimate_heave(estimator, measured.measured_z, measured.measured_zdot, measured.dt, noise, mru)
    return replace(exo, sensed_z=z_hat[:, ::n], sensed_zdot=zdot_hat[:, ::n], estimated=True)


#: The bounds computed in this process, by the sha256 of their inputs: the jobs of a sweep (Hydra runs
#: a multirun's jobs in one process) often share histories, e.g. the compensation and noise cases.
_ORACLE_CACHE: dict[str, float] = {}


def _bound(z: np.ndarray, cfg: OracleConfig, winch: WinchParams, r: np.ndarray | None, d: np.ndarray | None) -> float:
    key = hashlib.sha256(repr((cfg, winch)).encode())
    for x in (z, r, d):
        key.update(b"-" if x is None else np.ascontiguousarray(x, dtype=np.float64).tobytes())
    key = key.hexdigest()
    if key not in _ORACLE_CACHE:
        res = oracle_rollout(z, cfg, winch, reference=r, disturbance=d)
        keep = scored(cfg.settle, cfg.dt, len(z))
        err = z + res.states[:, 3] - (0.0 if r is None else r)
        _ORACLE_CACHE[key] = float(metrics.heave_compensation_pct(z[keep], err[keep]))
    return _ORACLE_CACHE[key]


def oracle_table(exo: Exogenous, cfg: OracleConfig, winch: WinchParams) -> pd.DataFrame:
    """``oracle_pct``: the optimal bound (`ahc.optimal.oracle`) of every run on the record grid (cfg.dt
    = the record step), knowing its heave, reference and disturbance (averaged over each record step),
    scored from cfg.settle on. Noise does not enter: the bound is on the true heave."""
    s = exo.stride
    z = exo.z[:, ::s]
    k = z.shape[1]
    ref = None if exo.reference is None else exo.reference[:, ::s, 0]
    dist = None
    if exo.disturbance is not None:  # the mean over [t_k, t_k+1) of the controller-grid samples
        d = exo.disturbance[:, : (k - 1) * s].reshape(len(z), k - 1, s).mean(axis=-1)
        dist = np.concatenate([d, d[:, -1:]], axis=1)
    pct = [_bound(z[b], cfg, winch, None if ref is None else ref[b], None if dist is None else dist[b])
           for b in range(len(z))]
    return pd.DataFrame({"oracle_pct": pct})


def with_oracle(table: pd.DataFrame, exo: Exogenous, cfg: OracleConfig | None, winch: WinchParams) -> pd.DataFrame:
    """`metrics_table`'s rows with ``oracle_pct`` (`oracle_table`) and ``fraction_of_oracle`` =
    compensation_pct / oracle_pct; unchanged when cfg is None (the bound disabled)."""
    if cfg is None:
        return table
    table = table.join(oracle_table(exo, cfg, winch))
    table["fraction_of_oracle"] = table["compensation_pct"] / table["oracle_pct"]
    return table


def psd_table(
    exo: Exogenous, sig: Mapping[str, np.ndarray], controller: str, scenario: Scenario, settle_s: float = 0.0,
) -> pd.DataFrame:
    """Welch PSDs [m^2 s/rad] of the compensated motion about the reference and of the uncompensated
    heave from settle_s [s] on, long format: one row per run and frequency [rad/s]."""
    dt = exo.dt * exo.stride
    keep = scored(settle_s, dt, sig["z_winch"].shape[1])
    omega, s_comp = metrics.psd((sig["compensated"] - sig["reference"])[:, keep], dt)
    _, s_unc = metrics.psd(sig["z_winch"][:, keep], dt)
    n = len(omega)
    return pd.DataFrame({
        "sea_state": np.repeat(exo.sea_states, n), "seed": np.repeat(exo.seeds, n),
        "controller": controller, "scenario": scenario.name,
        "omega_rad_s": np.tile(omega, len(exo.seeds)),
        "psd_compensated": np.asarray(s_comp).reshape(-1), "psd_uncompensated": np.asarray(s_unc).reshape(-1),
        **({} if exo.headings is None else {"heading_deg": np.repeat(exo.headings, n)}),
    })


def trace_dict(exo: Exogenous, sig: Mapping[str, np.ndarray]) -> dict[str, dict[str, np.ndarray]]:
    """{run label: {signal: (K',)}} for `ahc.evaluation.traces.write_traces`."""
    return {label: {k: v[b] for k, v in sig.items()} for b, label in enumerate(exo.labels)}
