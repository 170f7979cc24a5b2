"""Rewards of a transition: the paper's eq. (26) and two squared-error alternatives (``env.reward``)."""

from __future__ import annotations

import functools

import torch

#: ``env.reward`` options: eq. (26) of the paper, -(e / env.reward_scale)^2, or the error relative to the
#: RMS heave sigma_z of the episode's own history, squared within sigma_z and linear beyond (`relative_reward`).
REWARDS = ("paper", "squared", "relative")
#: Compensated-motion threshold of eq. (26) [m].
REWARD_THRESHOLD = 0.05
# Both branches of eq. (26) as one affine map of (e, edot): rows "e <= 0.05" and "e > 0.05".
_SLOPES = ((-20.0, -1.0), (-10.0, -2.0))
_OFFSETS = ((1.0,), (0.0,))


@functools.lru_cache(maxsize=8)
def reward_coefficients(dtype: torch.dtype, device: torch.device | str = "cpu") -> tuple[torch.Tensor, torch.Tensor]:
    """Eq. (26) as offsets (2, 1) and slopes (2, 2) of its two branches: row 0 for e <= 0.05 m, row 1 above;
    r = offsets[i] + slopes[i] @ [e, edot]."""
    kw = dict(dtype=dtype, device=device)
    return torch.tensor(_OFFSETS, **kw), torch.tensor(_SLOPES, **kw)


def compensation_reward(compensated: torch.Tensor, compensated_rate: torch.Tensor) -> torch.Tensor:
    """r = 1 - 20 e - edot if e <= 0.05 m, else -10 e - 2 edot; e = |z_w + z_winch| [m],
    edot = |zdot_w + zdot_winch| [m/s]. Any shape; evaluated in a handful of batched ops."""
    err = torch.stack([compensated.reshape(-1), compensated_rate.reshape(-1)]).abs_()  # (2, N)
    branches = torch.addmm(*reward_coefficients(err.dtype, err.device), err)
    return torch.where(err[0] <= REWARD_THRESHOLD, branches[0], branches[1]).reshape(compensated.shape)


def squared_reward(compensated: torch.Tensor, scale: float) -> torch.Tensor:
    """r = -(e / scale)^2, e = z_w + z_winch [m], scale [m]. An episode's mean reward is
    -(compensated RMS / scale)^2: the reward ranks policies as the heave compensation % does. Eq. (26)
    is linear in |e| on either side of 0.05 m and pays +1 at zero error, so it prefers one large error
    to the same error spread, which the squared error prefers: for an error the rope-speed limit makes
    unavoidable, 0.2 m at one step and none at the next, or 0.1 m at both, score -1 and -2 by
    eq. (26) and -16 and -8 here (scale 0.05 m)."""
    return -(compensated / scale).square()


def heave_rms(z: torch.Tensor, floor: float = 1e-6) -> torch.Tensor:
    """sigma_z [m]: the RMS of each history z (..., K) over its last axis, at least ``floor`` (a calm
    history would otherwise divide by zero)."""
    return z.square().mean(dim=-1).sqrt().clamp_min(floor)


def relative_reward(squared: torch.Tensor) -> torch.Tensor:
    """r from ``squared`` = -(e / sigma_z)^2 (`squared_reward` at the scale sigma_z = `heave_rms` of the
    episode's history), Huber-shaped: -(e / sigma_z)^2 while |e| <= sigma_z, then -(2 |e| / sigma_z - 1)
    (value and slope continuous). Where a controller compensates at all (|e| < sigma_z) its episode mean is
    -(1 - compensation)^2: every sea state weighs by its relative error, the millimetres of a slight sea
    as the metres of a beam sea. Beyond sigma_z it grows linearly, as eq. (26) does: the squared form
    reached -1e4 per step in the calm seas after the uniform random actions first moved the winch by
    metres (100 sigma_z), and a logarithmic tail, -ln(1 + (e / sigma_z)^2), passed no gradient back from there; both
    trainings kept a saturated actor (docs/environment.md)."""
    x2 = -squared
    return torch.where(x2 <= 1.0, squared, 1.0 - 2.0 * x2.clamp_min(1.0).sqrt())
