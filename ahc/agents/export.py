"""Trained policies on disk: ``policy.pt2`` (a `torch.export` program, loadable without ahc or torchrl)
and ``policy.json`` (what it needs from the env: control step, sub-steps, bound, and its provenance).

    from ahc.agents.export import load_policy
    policy, meta = load_policy("runs/train/<date>/policy")     # policy(obs (B, 4)) -> u_p (B, 1)

Outside ahc: ``torch.export.load("policy.pt2").module()(obs)``. The observation is the env's
[z_w - r, zdot_w - rdot, z_winch, zdot_winch] [m, m/s] at t_k, followed by the heave preview that
``policy.json``'s ``preview`` describes (`ahc.prediction.PreviewConfig`) if it has one; the action u_p
is held over dt.
"""

from __future__ import annotations

import json
from pathlib import Path

import torch

from ahc.runinfo import atomic_path, atomic_write_bytes

PROGRAM, META = "policy.pt2", "policy.json"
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


def export_policy(policy: torch.nn.Module, folder: str | Path, meta: dict) -> Path:
    """Write ``folder/policy.pt2`` (batch size dynamic) and ``folder/policy.json`` atomically."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    batch = torch.export.Dim("batch", min=1)
    n_obs = 4 + int(meta.get("preview", {}).get("steps", 0))
    program = torch.export.export(policy.eval(), (torch.zeros(2, n_obs),), dynamic_shapes=({0: batch},))
    with atomic_path(folder / PROGRAM) as tmp:
        torch.export.save(program, tmp)
    atomic_write_bytes(folder / META, json.dumps(meta, indent=2).encode())
    return folder


def load_policy(folder: str | Path) -> tuple[torch.nn.Module, dict]:
    """(policy module, metadata) from a folder written by `export_policy`; clear errors if absent."""
    folder = resolve_policy_path(folder)
    for name in (PROGRAM, META):
        if not (folder / name).is_file():
            raise FileNotFoundError(
                f"controller.path: no {name} in {folder} (expected the 'policy' folder of a training run)"
            )
    meta = json.loads((folder / META).read_text())
    for key in ("dt", "n_substeps", "u_max"):
        if key not in meta:
            raise ValueError(f"{folder / META} lacks the key {key!r}")
    return torch.export.load(folder / PROGRAM).module(), meta
