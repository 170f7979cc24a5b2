"""ahc-evaluate: one controller in one case over sea states x seeds -> metrics.csv, psd.csv, traces.rrd.

    ahc-evaluate                                            # PD, compensation, the paper's four seas
    ahc-evaluate controller=feedforward scenario=noise_high seeds=[0,1,2]
    ahc-evaluate scenario=offset_tracking sea_state=moderate waves.duration=1000
    ahc-evaluate heave=file heave.path=/data/mru.csv heave.dt=0.1
    rerun runs/evaluate/<date>/traces.rrd                   # open the traces in the viewer
"""

from __future__ import annotations

import hashlib
import json
import time
from collections import OrderedDict
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields, replace
from pathlib import Path

import hydra
import numpy as np
import pandas as pd
import torch
from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig

from ahc.config import (
    build, build_controller, build_disturbance, build_heave_model, build_mpc, build_noise, build_oracle, build_preview,
    build_scenario, build_sea_states, build_seeds, build_traces, build_winch, refuse_unknown, to_dict,
)
from ahc.agents.export import BUILTIN, check_runtime, load_policy
from ahc.envs.observation import ObservationLayout
from ahc.evaluation.harness import (
    Exogenous, Rollout, check_stride, exogenous, metrics_table, psd_table, resample_record, run_actor, run_law,
    run_mpc, scored, sensor_error_rms, signals, stream_seeds, synthetic_heave, trace_dict, with_estimate, with_oracle,
)
from ahc.estimation import EstimatorConfig
from ahc.estimation.floor import HeaveSpectrum, noise_floor
from ahc.estimation.kalman import WHITE_FLOOR
from ahc.ocean.ship_motion import WinchHeaveModel
from ahc.signals import FlatSpectrum
from ahc.evaluation.traces import write_traces
from ahc.plant import ActuatorConfig, PlantConfig, build_plant, delay_substeps
from ahc.prediction.autoregressive import ARConfig
from ahc.prediction.preview import PreviewConfig
from ahc.prediction.latency import LATENCY_COMPENSATION, compensate_latency
from ahc.sensor import SensorConfig, sensed_heave
from ahc.winch import WinchParams
from ahc.ocean.recorded import load_heave_file
from ahc.runinfo import atomic_write_csv, completed_run, write_run_record
from ahc.tracking import build_logger_config, log_once, require, table_scalars

HEAVE_SOURCES = ("synthetic", "file")
#: The synthetic seas of this process, by their config, control step and sensor: the jobs of a sweep
#: (Hydra runs a multirun's jobs in one process) mostly share them. The latest few are kept (about 20 MB
#: each for four seas x 3000 s at 100 Hz).
_HEAVE_CACHE: OrderedDict[str, tuple] = OrderedDict()
_HEAVE_CACHE_SIZE = 8


def _cached(key: str, make: Callable[[], tuple]) -> tuple:
    """``make()``, or its result for the same key earlier in this process (`_HEAVE_CACHE`)."""
    if key not in _HEAVE_CACHE:
        _HEAVE_CACHE[key] = make()
        while len(_HEAVE_CACHE) > _HEAVE_CACHE_SIZE:
            _HEAVE_CACHE.popitem(last=False)
    _HEAVE_CACHE.move_to_end(key)
    return _HEAVE_CACHE[key]


#: The noise floors of this process [%], by sea model, noise and sensor: each takes seconds, and the jobs of
#: a sweep share them.
_FLOOR_CACHE: dict[str, float] = {}


def _noise_floor_pct(model: WinchHeaveModel, noise: FlatSpectrum, sensor: SensorConfig) -> float:
    """`ahc.estimation.floor.noise_floor` of the model's heave seen through the noise and the (ideal)
    sensor's latency and scale, on the Kalman filter's white floor."""
    heave = HeaveSpectrum.of(model)
    key = f"{hashlib.sha256(heave.density.tobytes()).hexdigest()}|{noise!r}|{sensor!r}"
    if key not in _FLOOR_CACHE:
        _FLOOR_CACHE[key] = noise_floor(heave, noise, WHITE_FLOOR * noise.density, sensor.latency_s,
                                        sensor.scale).floor_pct
    return _FLOOR_CACHE[key]


@dataclass(frozen=True)
class Runner:
    """A controller ready to run: its name, control step dt [s], bound u_max and closed loop; a trained
    policy's ``trained_behind``: the estimator kind it was trained behind (policy.json), else None."""

    name: str
    dt: float
    u_max: float
    run: Callable[[Exogenous], Rollout]
    trained_behind: str | None = None


def build_runner(node, winch: WinchParams, n_substeps: int, plant: WinchParams | None = None,
                 sensor: SensorConfig = SensorConfig(), actuator: ActuatorConfig = ActuatorConfig(),
                 policy_runtime: str = "torch", threads: int = 1) -> Runner:
    """A classical law (`build_controller`), the MPC (``kind: mpc``) or, with ``kind: policy``, a trained
    policy from ``controller.path`` (a training run's ``policy`` folder), run at the step it was trained at.

    The laws and the MPC are designed on ``winch``; every controller runs on ``plant`` (default: winch),
    seeing the heave through ``sensor``, its commands delayed by ``actuator``. ``controller.latency_compensation``
    (none | predict, `ahc.prediction.latency`) predicts the heave forward by the sensor's latency first (the
    MPC: its preview, that much further); its name then ends in ``+predict``. A policy runs as policy.pt2's
    program or, with policy_runtime ``onnx``, as policy.onnx in onnxruntime on ``threads`` threads."""
    check_runtime(policy_runtime)  # whatever the controller: a bad value is never ignored
    values = to_dict(node)
    plant = plant or winch
    compensation = values.pop("latency_compensation", "none")
    if compensation not in LATENCY_COMPENSATION:
        raise ValueError(f"controller.latency_compensation must be one of {LATENCY_COMPENSATION}, "
                         f"got {compensation!r}")
    kind, trained_behind = values.get("kind"), None
    if kind == "mpc":
        mpc = build_mpc(values, winch)
        name, dt, u_max, steps, predictor = mpc.name, mpc.dt, mpc.u_max, n_substeps, None
        lead = sensor.latency_s if compensation == "predict" else 0.0  # predicted in its preview
        run = lambda exo, delay: run_mpc(mpc, exo, plant, steps, actuator_delay=delay, latency_s=lead)  # noqa: E731
    elif kind != "policy":
        law = build_controller(values, winch)
        name, dt, u_max, steps, predictor = law.name, law.dt, law.u_max, n_substeps, ARConfig()
        run = lambda exo, delay: run_law(law, exo, plant, steps, actuator_delay=delay)  # noqa: E731
    else:
        refuse_unknown(values, ("kind", "path", "name", "predictor"), "controller")
        path = str(values.get("path"))
        policy, meta = load_policy(path if path.startswith(BUILTIN) else to_absolute_path(path), policy_runtime,
                                   threads)
        steps, u_max, dt, predictor = int(meta["n_substeps"]), float(meta["u_max"]), float(meta["dt"]), ARConfig()
        preview = policy_preview(build_preview(meta.get("preview")), values.get("predictor"), path)
        layout = ObservationLayout.from_meta(meta)
        trained_behind = (meta.get("estimator") or {}).get("kind", "none")  # a policy from before the key: none
        # controller.name, else a shipped policy by its name (ddpg, ddpg_noise, ...), a trained one by its agent
        name = values.get("name") or (path[len(BUILTIN):] if path.startswith(BUILTIN)
                                      else str(meta.get("agent", "policy")))
        base = None if meta.get("base") is None else build_controller(meta["base"], winch)  # a residual's law
        if layout.base != (base is not None):
            raise ValueError(f"{path}: policy.json's observation has base={layout.base} but its 'base' law is "
                             f"{meta.get('base')!r}")
        run = lambda exo, delay: run_actor(  # noqa: E731
            policy, exo, plant, steps, u_max, preview=preview, drive=layout.drive, history=layout.history,
            design=winch, actuator_delay=delay, base=base, pressure=layout.pressure)
    h = dt / steps
    delay_substeps(sensor.latency_s, h, "sensor.latency_s")
    delay = delay_substeps(actuator.latency_s, h, "actuator.latency_s")

    def closed_loop(exo: Exogenous) -> Rollout:
        if compensation == "predict" and sensor.latency_s > 0 and predictor is not None:
            exo = replace(exo, sensed_z=compensate_latency(exo.seen_z, sensor.latency_s, exo.dt, predictor,
                                                           rate=exo.seen_zdot),
                          sensed_zdot=compensate_latency(exo.seen_zdot, sensor.latency_s, exo.dt, predictor))
        return run(exo, delay)

    return Runner(name if compensation == "none" else f"{name}+{compensation}", dt, u_max, closed_loop,
                  trained_behind)


def policy_preview(preview: PreviewConfig, override: Mapping | None, path: str) -> PreviewConfig:
    """A policy's preview (policy.json's) behind ``controller.predictor``'s `ARConfig` keys instead of the ones it
    was trained with (e.g. ``startup_order``: a predictor that starts at once); refused, naming the key, for a
    policy that observes no predicted preview."""
    if not override:
        return preview
    if preview.kind != "predicted" or not preview.steps:
        raise ValueError(f"controller.predictor: the policy {path} observes no predicted heave preview (its "
                         f"preview: {preview.steps} samples, kind {preview.kind}); only a policy trained with "
                         "preview=predicted runs behind another predictor")
    trained = {f.name: getattr(preview.predictor, f.name) for f in fields(ARConfig)}
    return replace(preview, predictor=build(ARConfig, {**trained, **to_dict(override)}, "controller.predictor"))


def _sensor_samples(exo: Exogenous, sensor: SensorConfig, synthesize, resynthesize, step: float,
                    record_dt: float, noise) -> Exogenous:
    """The measurement of exo's runs at the sensor's step [s] (a whole fraction of the control step): the
    same seas, noise and MRU drift realisations (each depends on its seeds, not on the grid) sampled finer."""
    _, _, z, zdot = synthesize(None, step)
    fine = exogenous(exo.sea_states, exo.seeds, z, zdot, record_dt, step, None if noise is None else noise.spectrum)
    seen = None if resynthesize is None else (lambda s: resynthesize(s, step))
    sensed_z, sensed_zdot = sensed_heave(sensor, z, zdot, step, seen, stream_seeds(exo.sea_states, exo.seeds, 3))
    return replace(fine, sensed_z=sensed_z, sensed_zdot=sensed_zdot)


def plant_columns(plant: PlantConfig, params: WinchParams, sensor: SensorConfig,
                  actuator: ActuatorConfig, dt: float) -> dict:
    """metrics.csv's record of the simulated plant, the sensor and the delays (SI units); dt [s]: the control
    step, whose rate a sensor without its own rate_hz outputs at."""
    return {
        "plant": plant.name, "sensor": sensor.kind, "payload_kg": params.m, "K_oil_pa": params.K_oil,
        "T_w_s": params.T_w, "leakage_m3_s_pa": params.k_1p + params.k_1m, "sensor_latency_s": sensor.latency_s,
        "sensor_scale": sensor.scale, "sensor_rate_hz": sensor.samples_per_step(dt) / dt,
        "actuator_latency_s": actuator.latency_s,
    }


def evaluate(cfg: DictConfig, choices: dict[str, str] | None = None) -> dict:
    """Run the configured evaluation; returns {metrics, psd, traces, time_s, elapsed_s}."""
    torch.set_num_threads(int(cfg.threads))
    winch = build_winch(cfg.winch)
    plant_cfg = build_plant(cfg.get("plant"))
    plant = plant_cfg.params(winch)
    sensor = build(SensorConfig, cfg.get("sensor", {}), "sensor")
    estimator = build(EstimatorConfig, cfg.get("estimator", {}), "estimator")
    actuator = build(ActuatorConfig, cfg.get("actuator", {}), "actuator")
    controller = build_runner(cfg.controller, winch, int(cfg.n_substeps), plant, sensor, actuator,
                              str(cfg.policy_runtime), int(cfg.threads))
    if controller.trained_behind not in (None, estimator.kind):
        print(f"note: the policy was trained behind estimator={controller.trained_behind}; this evaluation runs it "
              f"behind estimator={estimator.kind}")
    sensor.samples_per_step(controller.dt)  # a sensor rate off the control grid is refused before the runs
    scenario = build_scenario(cfg.scenario)
    dt = controller.dt
    noise, dist = build_noise(cfg.noise, dt), build_disturbance(cfg.disturbance, dt)
    if cfg.heave.source not in HEAVE_SOURCES:
        raise ValueError(f"heave.source must be one of {HEAVE_SOURCES}, got {cfg.heave.source!r}")
    seeds = build_seeds(cfg.seeds, "seeds")
    t0 = time.perf_counter()
    if cfg.heave.source == "file":
        h, report = load_heave_file(cfg.heave)
        if report.gaps:
            print(report)
        record_dt = h.dt

        def synthesize(seen_by: SensorConfig | None, step: float = dt) -> tuple:  # the record on the grid step
            zs, zdots = resample_record(h.z.double().numpy(), h.zdot.double().numpy(), record_dt, step)
            return seas, runs, zs.repeat(len(seeds), 0), zdots.repeat(len(seeds), 0)

        seas, runs, headings, models = (str(cfg.heave.name),) * len(seeds), tuple(seeds), None, None
        _, _, z, zdot = synthesize(None)
        resynthesize = None
    else:
        waves = to_dict(cfg.waves)
        record_dt = float(waves["dt"])
        seas_cfg = build_sea_states(cfg.sea_state)
        models = {name: build_heave_model(sea, cfg.ship, waves) for name, sea in seas_cfg.items()}
        sea_key = json.dumps([to_dict(cfg.sea_state), to_dict(cfg.ship), waves, seeds, dt], sort_keys=True)

        def synthesize(seen_by: SensorConfig | None, step: float = dt) -> tuple:
            """The seas on the grid step [s]: as they are (None), or as the sensor ``seen_by`` reports them."""
            return _cached(f"{sea_key}|{seen_by!r}|{step!r}", lambda: synthetic_heave(
                models, seeds, float(waves["duration"]), record_dt, step,
                response=None if seen_by is None else seen_by.transfer))

        def resynthesize(seen_by: SensorConfig, step: float = dt) -> tuple[np.ndarray, np.ndarray]:
            return synthesize(seen_by, step)[2:]

        seas, runs, z, zdot = synthesize(None)
        headings = [next(iter(models.values())).heading_deg] * len(seas)
    settle_s = cfg.settle_s
    n_record = (z.shape[1] - 1) // check_stride(record_dt, dt) + 1
    scored(settle_s, record_dt, n_record)  # before the runs
    time_s = np.arange(n_record) * record_dt
    kept = build_traces(cfg.traces).indices(time_s)  # a window outside the history is refused before the runs
    exo = exogenous(
        seas, runs, z, zdot, record_dt, dt,
        None if noise is None else noise.spectrum, None if dist is None else dist.spectrum, scenario.reference,
        headings,
    )
    sensed_z, sensed_zdot = sensed_heave(sensor, z, zdot, dt, resynthesize, stream_seeds(seas, runs, 3))
    exo = replace(exo, sensed_z=sensed_z, sensed_zdot=sensed_zdot)
    sensor_error = sensor_error_rms(exo, settle_s)
    if estimator.kind != "none":  # the estimate from every sensor sample, read at each control step
        n = sensor.samples_per_step(dt)
        measured = exo if n == 1 else _sensor_samples(exo, sensor, synthesize, resynthesize, dt / n, record_dt,
                                                      noise)
        exo = with_estimate(exo, estimator, None if noise is None else noise.spectrum, sensor.mru_model, measured)
    sig = signals(exo, controller.run(exo))
    # behind an MRU or an estimator the controller is named apart (pd+mru+kalman), so tables never mix them
    name = "+".join([controller.name, *[kind for kind, plain in ((sensor.kind, "ideal"), (estimator.kind, "none"))
                                        if kind != plain]])
    table = metrics_table(exo, sig, name, scenario, plant, controller.u_max, settle_s)
    table = with_oracle(table, exo, build_oracle(cfg.oracle, record_dt, controller.u_max, settle_s), plant)
    choices = choices or {}
    table.insert(4, "noise", choices.get("noise", str(cfg.noise.kind)))
    table.insert(5, "disturbance", choices.get("disturbance", str(cfg.disturbance.kind)))
    table["estimator"] = estimator.kind
    table["sensor_error_rms_m"] = sensor_error
    if estimator.kind != "none" and noise is not None and models is not None and sensor.kind == "ideal":
        table["noise_floor_pct"] = table["sea_state"].map(
            {name: _noise_floor_pct(model, noise.spectrum, sensor) for name, model in models.items()})
    if "perturbation" in choices:  # a point of the robustness grid (conf/robustness.yaml)
        table.insert(6, "perturbation", choices["perturbation"])
    for column, value in plant_columns(plant_cfg, plant, sensor, actuator, dt).items():
        table[column] = value
    return {
        "metrics": table, "psd": psd_table(exo, sig, name, scenario, settle_s),
        "traces": {label: {k: v[kept] for k, v in run.items()} for label, run in trace_dict(exo, sig).items()},
        "time_s": time_s[kept],
        "elapsed_s": time.perf_counter() - t0,
    }


@hydra.main(version_base="1.3", config_path="pkg://ahc.conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    hc = HydraConfig.get()
    out = Path(hc.runtime.output_dir)
    if cfg.skip_existing and completed_run(out, cfg, "metrics.csv"):
        print(f"skipped: {out / 'metrics.csv'} exists from the same config")
        return
    traces, tracking = build_traces(cfg.traces), build_logger_config(cfg.get("logger"), default="none")
    require(tracking.kind)  # a missing tracker package is named before the evaluation, not after it
    write_run_record(out, cfg, build_seeds(cfg.seeds, "seeds")[0])
    result = evaluate(cfg, dict(hc.runtime.choices))
    # Traces and PSDs first, metrics.csv last: a run with metrics.csv is complete.
    if traces.enabled:
        write_traces(out / "traces.rrd", result["time_s"], result["traces"], recording_name=out.name)
    atomic_write_csv(out / "psd.csv", result["psd"])
    atomic_write_csv(out / "metrics.csv", result["metrics"])
    # logger=mlflow | tensorboard | ...: one scalar per (sea_state, seed, metric), docs/tracking.md
    log_once(tracking, out, table_scalars(result["metrics"]), "ahc-evaluate", hparams=cfg)
    columns = ["sea_state", "seed", "controller", "scenario", "compensation_pct", "compensated_rms_m",
               "u_saturated_pct", "swash_saturated_pct"]
    columns += [c for c in ("tracking_rms_m", "snr_db", "oracle_pct", "fraction_of_oracle") if c in result["metrics"]]
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(result["metrics"][columns].round(3).to_string(index=False))
    print(f"simulated in {result['elapsed_s']:.2f} s; results: {out / 'metrics.csv'}")
    if traces.enabled:
        print(f"traces: rerun {out / 'traces.rrd'}")


if __name__ == "__main__":
    main()
