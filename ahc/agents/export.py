"""Trained policies on disk: ``policy.pt2`` (a `torch.export` program, loadable without ahc or torchrl),
``policy.onnx`` (the same function for onnxruntime and other ONNX runtimes) and ``policy.json`` (what
it needs from the env: control step, sub-steps, bound, its provenance, and ``onnx``: file, opset,
input/output names and n_obs).

    from ahc.agents.export import load_policy
    policy, meta = load_policy("runs/train/<date>/policy")     # policy(obs (B, 4)) -> u_p (B, 1)

Outside ahc: ``torch.export.load("policy.pt2").module()(obs)``, or with numpy and onnxruntime only
``InferenceSession("policy.onnx").run(["action"], {"observation": obs})`` (docs/deployment.md).
The observation (B, n_obs) float32, any batch size, is the env's [z_w - r, zdot_w - rdot, z_winch,
zdot_winch] [m, m/s] at t_k, followed by the heave preview that ``policy.json``'s ``preview``
describes (`ahc.prediction.PreviewConfig`) if it has one, the drive's signals, the load pressure and
the frames of history that its ``observation`` entry records (`ahc.envs.observation.ObservationLayout`); the action
u_p (B, 1) in [-u_max, u_max] is held over dt. `export_onnx` adds policy.onnx to a folder that only has policy.pt2.
"""

from __future__ import annotations

import json
import logging
import warnings
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

import torch

from ahc.envs.observation import ObservationLayout
from ahc.runinfo import atomic_path, atomic_write_bytes

PROGRAM, META, ONNX = "policy.pt2", "policy.json", "policy.onnx"
#: ONNX operator set of policy.onnx (IR version 10: onnxruntime >= 1.18 runs it).
ONNX_OPSET = 18
#: ``controller.path`` prefix of the policies shipped in the package (ahc/data/policies/<name>).
BUILTIN = "builtin:"


def builtin_policies() -> list[str]:
    """Names of the shipped policies (``controller.path=builtin:<name>``)."""
    root = Path(__file__).resolve().parents[1] / "data" / "policies"
    return sorted(p.name for p in root.iterdir() if (p / PROGRAM).is_file()) if root.is_dir() else []


def resolve_policy_path(path: str | Path) -> Path:
    """A policy folder from ``controller.path``: ``builtin:<name>`` or a path."""
    path = str(path)
    if not path.startswith(BUILTIN):
        return Path(path)
    name = path[len(BUILTIN):]
    if name not in builtin_policies():
        raise ValueError(f"controller.path: unknown builtin policy {name!r}; available: {builtin_policies()}")
    return Path(__file__).resolve().parents[1] / "data" / "policies" / name


def export_policy(policy: torch.nn.Module, folder: str | Path, meta: dict, onnx: bool = True) -> Path:
    """Write ``folder/policy.pt2`` (batch size dynamic), ``policy.onnx`` and ``policy.json`` (``meta`` plus
    an ``onnx`` entry) atomically; both programs are built before any file is replaced. onnx=False (a
    training run's intermediate bests; the ONNX export takes about 3 s) writes no .onnx and removes a
    stale one, so policy.onnx is never older than policy.pt2; `export_onnx` adds it later."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    batch = torch.export.Dim("batch", min=1)
    n_obs = ObservationLayout.from_meta(meta).width
    program = torch.export.export(policy.eval(), (torch.zeros(2, n_obs),), dynamic_shapes=({0: batch},))
    onnx_bytes, onnx_meta = _to_onnx(program) if onnx else (None, None)
    (folder / ONNX).unlink(missing_ok=True)
    with atomic_path(folder / PROGRAM) as tmp:
        torch.export.save(program, tmp)
    if onnx:
        atomic_write_bytes(folder / ONNX, onnx_bytes)
        meta = {**meta, "onnx": onnx_meta}
    atomic_write_bytes(folder / META, json.dumps(meta, indent=2).encode())
    return folder


def export_onnx(folder: str | Path) -> Path:
    """Write ``policy.onnx`` from a folder's ``policy.pt2`` (``builtin:<name>`` or a path; the .pt2 is
    left as it is) and add its ``onnx`` entry to ``policy.json``; returns the .onnx path."""
    folder = resolve_policy_path(folder)
    onnx_bytes, onnx_meta = _to_onnx(torch.export.load(folder / PROGRAM))
    meta = json.loads((folder / META).read_text())
    atomic_write_bytes(folder / ONNX, onnx_bytes)
    atomic_write_bytes(folder / META, json.dumps({**meta, "onnx": onnx_meta}, indent=2).encode())
    return folder / ONNX


def _to_onnx(program: torch.export.ExportedProgram) -> tuple[bytes, dict]:
    """The serialized ONNX model of a policy program (input ``observation``, output ``action``, dynamic
    axis ``batch``) and its ``policy.json`` entry."""
    with _quiet_exporter():
        onnx_program = torch.onnx.export(
            program, dynamo=True, opset_version=ONNX_OPSET, input_names=["observation"], output_names=["action"],
            dynamic_shapes=({0: "batch"},), verbose=False,
        )
    n_obs = int(onnx_program.model.graph.inputs[0].shape[1])
    entry = {"file": ONNX, "opset": ONNX_OPSET, "input": "observation", "output": "action", "n_obs": n_obs,
             "dtype": "float32", "batch": "dynamic"}
    return onnx_program.model_proto.SerializeToString(), entry


@contextmanager
def _quiet_exporter() -> Iterator[None]:
    """Silence the exporter's per-call noise: 'torchvision is not installed' log warnings, onnxscript's
    optimiser passes logged at INFO (shown under Hydra's logging) and a FutureWarning of torch's own
    pytree (``LeafSpec``)."""
    loggers = [logging.getLogger(name) for name in ("torch.onnx", "onnxscript", "onnx_ir")]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.ERROR)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*LeafSpec", category=FutureWarning)
            yield
    finally:
        for logger, level in zip(loggers, levels):
            logger.setLevel(level)


class OnnxPolicy(torch.nn.Module):
    """policy.onnx run by onnxruntime (CPU, ``threads`` threads) as a module: observation (B, n_obs) float32 ->
    u_p (B, 1), the function the deployment runs (docs/deployment.md)."""

    def __init__(self, path: Path, threads: int = 1):
        super().__init__()
        import onnxruntime

        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = options.inter_op_num_threads = threads
        self.session = onnxruntime.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])
        self.input = self.session.get_inputs()[0].name
        self.n_inputs = self.session.get_inputs()[0].shape[1]  # n_obs (the batch dimension is dynamic)

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        x = observation.detach().to(torch.float32).numpy()
        return torch.from_numpy(self.session.run(None, {self.input: x})[0])


#: `load_policy`'s runtimes: the torch.export program (policy.pt2) or onnxruntime (policy.onnx).
RUNTIMES = ("torch", "onnx")


def check_runtime(runtime: str) -> None:
    """Refuse a runtime outside `RUNTIMES`, naming the key (``policy_runtime``)."""
    if runtime not in RUNTIMES:
        raise ValueError(f"policy_runtime must be one of {list(RUNTIMES)}, got {runtime!r}")


def load_policy(folder: str | Path, runtime: str = "torch", threads: int = 1) -> tuple[torch.nn.Module, dict]:
    """(policy module, metadata) from a folder written by `export_policy`, the module policy.pt2's program or,
    with runtime ``onnx``, policy.onnx in onnxruntime on ``threads`` threads; clear errors if absent."""
    check_runtime(runtime)
    folder = resolve_policy_path(folder)
    for name in (PROGRAM if runtime == "torch" else ONNX, META):
        if not (folder / name).is_file():
            hint = ("; export_onnx(folder) writes it from policy.pt2" if name == ONNX
                    else " (expected the 'policy' folder of a training run)")
            raise FileNotFoundError(f"controller.path: no {name} in {folder}{hint}")
    meta = json.loads((folder / META).read_text())
    for key in ("dt", "n_substeps", "u_max"):
        if key not in meta:
            raise ValueError(f"{folder / META} lacks the key {key!r}")
    if runtime == "onnx":
        return OnnxPolicy(folder / ONNX, threads), meta
    return torch.export.load(folder / PROGRAM).module(), meta
