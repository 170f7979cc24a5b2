"""A preview policy's preview replaced by a fixed predictor in its own first layer: a history-only policy.

A policy that observes a heave preview (``td3_preview``: the newest frame's P samples z(t_k + j stride dt))
reads it through the first layer of its MLP and its linear path only, both linear. A fixed linear predictor
(`ahc.prediction.fixed`) writes each preview sample as a linear map of the last ``lags`` heave samples (and
their rates), preview = C^T z[k - lags + 1..k]. Substituting it, the first layer's weights on the preview W_p
become C W_p on the heave channel (and the rate's) of each of the last ``lags`` frames: the folded policy is
exactly the preview policy behind that predictor, and it observes ``lags`` frames of history without any preview
(`ObservationLayout`: preview 0, history ``lags``, the other channels as the source's newest frame).
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import torch

from ahc.agents.networks import DeterministicPolicy, with_first_layer
from ahc.envs.observation import HEAVE_CHANNELS, MEASUREMENTS, ObservationLayout


def fold_preview(policy: torch.nn.Module, meta: dict, coefficients: np.ndarray, rate: bool = False,
                 name: str = "policy") -> tuple[DeterministicPolicy, dict]:
    """(folded policy, its policy.json entries) from an exported preview policy (``policy`` with buffers w0,
    b0, ..., skip; ``meta`` its policy.json) and the (lags, P) coefficients of a fixed predictor of its P
    preview samples from the heave, or with ``rate`` the (2 lags, P) ones from the heave and then its rate. The
    metadata keep the source's and record ``fold`` (the lags, the inputs and the preview it replaced); errors name
    ``name``, the setting that gave the policy."""
    layout = ObservationLayout.from_meta(meta)
    coefficients = torch.as_tensor(np.asarray(coefficients, dtype=np.float64))
    if not layout.preview:
        raise ValueError(f"{name}: the policy observes no heave preview, so there is nothing to fold")
    if layout.history != 1:
        raise ValueError(f"{name}: the policy observes {layout.history} frames; only a one-frame preview policy "
                         "is folded")
    rows = "2 lags" if rate else "lags"
    if (coefficients.ndim != 2 or coefficients.shape[1] != layout.preview or coefficients.shape[0] % (1 + rate)
            or not torch.isfinite(coefficients).all()):
        raise ValueError(f"{name}: the predictor's coefficients must be finite, ({rows}, {layout.preview}) for the "
                         f"policy's {layout.preview} preview samples, got {tuple(coefficients.shape)}")
    lags = int(coefficients.shape[0]) // (1 + rate)
    folded = dataclasses.replace(layout, preview=0, history=lags)
    preview = slice(MEASUREMENTS, MEASUREMENTS + layout.preview)
    # the predictor's inputs: each frame's heave z_winch, then (rate) its zdot_winch, oldest frame first
    inputs = torch.cat([torch.arange(lags) * folded.frame + HEAVE_CHANNELS[c] for c in range(1 + rate)])
    newest = (lags - 1) * folded.frame

    def fold(w: torch.Tensor) -> torch.Tensor:  # (source width, out) -> (folded width, out)
        w = w.double()
        out = w.new_zeros(folded.width, w.shape[1])
        out[newest:newest + MEASUREMENTS] = w[:MEASUREMENTS]
        out[newest + MEASUREMENTS:newest + folded.frame] = w[preview.stop:]
        out[inputs] += coefficients @ w[preview]
        return out

    out = with_first_layer(policy, fold, meta["u_max"], residual=layout.base)
    entries = copy.deepcopy(meta)
    entries.pop("onnx", None)
    entries["fold"] = {"lags": lags, "inputs": ["heave", "rate"][:1 + rate], "replaced_preview": meta.get("preview")}
    entries["preview"] = {**(meta.get("preview") or {}), "steps": 0}
    entries["observation"] = folded.to_dict()
    return out, entries
