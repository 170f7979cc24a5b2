"""The paper's networks (section 4), composed from TorchRL modules.

Actor: observation [z_w - r, zdot_w - rdot, z_winch, zdot_winch] (and what `ObservationLayout` adds:
preview, drive signals, history) -> (optional fixed scaling) -> MLP 4 -> 256 -> 256 -> 1 (ReLU) ->
``TanhModule`` to [-u_max, u_max]; with ``skip`` a bias-free linear map of the features added to the MLP's
output (`LinearSkip`); with a base law (``layout.base``, `ahc.envs.base_law`) that is a residual
added to the law's command, the sum clipped to [-u_max, u_max]. Critic: the observation through a 64-unit
branch and the action through a 32-unit branch, concatenated, then 512 units, then Q (the paper's text); ``critic:
paper_code`` gives the paper's code's 32/32 and 32 branches, then 256/256.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import torch
from tensordict.nn import InteractionType, TensorDictModule, TensorDictSequential
from tensordict.nn.distributions import NormalParamExtractor
from torch import nn
from torchrl.data import Bounded
from torchrl.modules import MLP, ProbabilisticActor, TanhModule, TanhNormal, ValueOperator

from ahc.envs.observation import MEASUREMENTS, ObservationLayout

#: critic variant -> (state branch, action branch, joint layers)
CRITICS = {
    "paper": ((64,), (32,), (512,)),
    "paper_code": ((32, 32), (32,), (256, 256)),
}


class ObservationScale(nn.Module):
    """The networks' input features: (obs @ map) / scale, frame by frame (`ObservationLayout`).
    ``features='paper'``: map = identity (the observation as it is); ``'error'``: a frame's first two
    become z_w + z_winch and zdot_w + zdot_winch, the compensated motion and its rate that the reward
    measures. The scale (1 = none) has 4 numbers, one per measurement of [z_w or e, zdot_w or edot,
    z_winch, zdot_winch]; heave-preview features share z_winch's, the drive's two, the load pressure
    and the base law's command (already fractions of their limits or of the holding pressure) are not
    scaled. z and zdot differ by orders of magnitude between sea states and the compensated motion is
    millimetres: a network learns faster on features of order one. The inputs the layout leaves unread
    (``history_inputs`` heave or rope: an older frame's channels but the two it keeps) have zero rows in the map,
    and the features in their places zero columns: an older frame's features are its two kept channels. With
    ``'error'`` and rope they are the rope's motion, no compensated motion in millimetres but of the heave's size,
    and take z_winch's and zdot_winch's scales."""

    def __init__(self, scale: Sequence[float], layout: ObservationLayout = ObservationLayout(),
                 features: str = "paper"):
        super().__init__()
        scale = torch.as_tensor(scale, dtype=torch.float32)
        if scale.shape != (4,) or not bool(torch.isfinite(scale).all() and (scale > 0).all()):
            raise ValueError(f"agent.obs_scale must be 4 finite numbers > 0, got {scale.tolist()}")
        frame = torch.eye(layout.frame)
        if features == "error":
            frame[2, 0] = frame[3, 1] = 1.0  # column j is feature j: e = z_w + z_winch, edot likewise
        frame_scale = torch.cat([scale, scale[2].repeat(layout.preview),
                                 torch.ones(layout.frame - MEASUREMENTS - layout.preview)])
        full_scale, full_map = frame_scale.repeat(layout.history), torch.block_diag(*[frame] * layout.history)
        if layout.unread:  # the unread inputs' rows and the features in their places (no older compensated motion)
            full_map[layout.unread] = 0.0
            full_map[:, layout.unread] = 0.0
            if features == "error" and layout.history_inputs == "rope":
                full_scale[layout.older_first_two] = scale[[2, 3]].repeat(layout.history - 1)  # z_winch's, zdot_winch's
        self.register_buffer("scale", full_scale)
        self.register_buffer("map", full_map)
        self.unread = list(layout.unread)
        # forward applies the map frame by frame (the same block on every frame; the unread inputs masked out):
        # the dense block-diagonal product costs history x more and is the same sum, its other terms exact zeros
        keep = torch.ones(layout.width)
        keep[self.unread] = 0.0
        self.register_buffer("frame_map", frame, persistent=False)
        self.register_buffer("keep", keep, persistent=False)
        self.history = layout.history

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return (self._frames(obs) if not self.unread else self._frames(obs * self.keep) * self.keep) / self.scale

    def _frames(self, obs: torch.Tensor) -> torch.Tensor:
        """The frame map applied to each frame, as one 2-D product (what ``matmul`` does without gradients; with
        them, on the env's transposed observation, it would broadcast the map over the batch instead)."""
        return (obs.reshape(-1, self.frame_map.shape[0]) @ self.frame_map).reshape(obs.shape)

    def input_matrix(self) -> torch.Tensor:
        """(n_obs, n_obs): features = obs @ input_matrix()."""
        return self.map / self.scale

    def input_inverse(self) -> torch.Tensor:
        """(n_obs, n_obs) float64: obs-form weights -> feature-form, M^-1 (M = input_matrix()); with unread inputs
        the pseudo-inverse, exact for weights that are zero on them."""
        m = self.input_matrix().double()
        return torch.linalg.pinv(m) if self.unread else torch.linalg.inv(m)


class TwoBranchCritic(nn.Module):
    """Q(observation, action): separate state and action branches, concatenated, then the joint MLP (ReLU).
    With ``context`` > 0 the state branch also takes the episode's plant (B, context) beside the observation's
    features (a privileged critic: the env's ``plant``, `ahc.plant.distribution.PlantDistribution.context`)."""

    def __init__(self, variant: str = "paper", obs_scale: Sequence[float] = (1.0,) * 4, u_max: float = 10.0,
                 layout: ObservationLayout = ObservationLayout(), features: str = "paper", context: int = 0):
        super().__init__()
        if variant not in CRITICS:
            raise ValueError(f"agent.critic must be one of {list(CRITICS)}, got {variant!r}")
        state, action, joint = CRITICS[variant]
        self.scale, self.u_max, self.context = ObservationScale(obs_scale, layout, features), float(u_max), int(context)
        self.state = MLP(in_features=layout.width + context, out_features=state[-1], num_cells=list(state[:-1]),
                         activation_class=nn.ReLU, activate_last_layer=True)
        self.action = MLP(in_features=1, out_features=action[-1], num_cells=list(action[:-1]),
                          activation_class=nn.ReLU, activate_last_layer=True)
        self.joint = MLP(in_features=state[-1] + action[-1], out_features=1, num_cells=list(joint),
                         activation_class=nn.ReLU)

    def forward(self, observation: torch.Tensor, action: torch.Tensor,
                plant: torch.Tensor | None = None) -> torch.Tensor:
        if (plant is None) != (self.context == 0):
            raise ValueError(f"the critic takes {self.context} plant values and was given "
                             f"{'none' if plant is None else plant.shape[-1]}")
        features = self.scale(observation) if plant is None else torch.cat([self.scale(observation), plant], dim=-1)
        s, a = self.state(features), self.action(action / self.u_max)
        return self.joint(torch.cat([s, a], dim=-1))


def _actor_mlp(n_obs: int, n_out: int, hidden: Sequence[int], bias: bool, out_init: float | None) -> MLP:
    """The actor's ReLU MLP, with or without biases; its output layer uniform in +-out_init if given."""
    mlp = MLP(in_features=n_obs, out_features=n_out, num_cells=list(hidden), activation_class=nn.ReLU,
              layer_kwargs={"bias": bias}, bias_last_layer=bias)
    if out_init is not None:
        for p in mlp[-1].parameters():
            nn.init.uniform_(p, -out_init, out_init)
    return mlp


class LinearSkip(nn.Module):
    """mlp(x) + W x: the actor's MLP beside a bias-free linear map of its input, W starting at zero, so that an
    actor imitating a law that is linear where its constraints are inactive (the MPC's) fits it there exactly."""

    def __init__(self, mlp: nn.Module, n_in: int, n_out: int = 1):
        super().__init__()
        self.mlp = mlp
        self.linear = nn.Linear(n_in, n_out, bias=False)
        nn.init.zeros_(self.linear.weight)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.mlp(x) + self.linear(x)


def clip_straight_through(u: torch.Tensor, u_max: float) -> torch.Tensor:
    """clip(u, -u_max, u_max) whose gradient is that of u: a residual keeps a gradient where the sum it adds to
    is saturated (the straight-through estimator), so that the actor can learn to leave the rail."""
    return u + (u.clamp(-u_max, u_max) - u).detach()


class ResidualAction(nn.Module):
    """u = clip(u_max c_base + residual) [u_p]: c_base, the base law's command / u_max, is the observation's
    last channel (the newest frame's, `ahc.envs.observation`)."""

    def __init__(self, u_max: float):
        super().__init__()
        self.u_max = float(u_max)

    def forward(self, residual: torch.Tensor, observation: torch.Tensor) -> torch.Tensor:
        return clip_straight_through(self.u_max * observation[..., -1:] + residual, self.u_max)


def make_actor(u_max: float, obs_scale: Sequence[float] = (1.0,) * 4, hidden: Sequence[int] = (256, 256),
               layout: ObservationLayout = ObservationLayout(), features: str = "paper", bias: bool = True,
               out_init: float | None = None, skip: bool = False):
    """Deterministic actor: ``observation`` (layout.width) -> ``param`` (MLP, with ``skip`` plus a linear map of
    the features: `LinearSkip`) -> ``action`` (TanhModule, [-u_max, u_max]); with ``layout.base`` the
    TanhModule's output is the ``residual`` and ``action`` its sum with the base law's command (`ResidualAction`)."""
    mlp = _actor_mlp(layout.width, 1, hidden, bias, out_init)
    net = nn.Sequential(ObservationScale(obs_scale, layout, features), LinearSkip(mlp, layout.width) if skip else mlp)
    head = "residual" if layout.base else "action"
    modules = [TensorDictModule(net, in_keys=["observation"], out_keys=["param"]),
               TanhModule(in_keys=["param"], out_keys=[head], low=-u_max, high=u_max)]
    if layout.base:
        modules.append(TensorDictModule(ResidualAction(u_max), in_keys=["residual", "observation"],
                                        out_keys=["action"]))
    return TensorDictSequential(*modules)


def make_sac_actor(u_max: float, obs_scale: Sequence[float] = (1.0,) * 4, hidden: Sequence[int] = (256, 256),
                   layout: ObservationLayout = ObservationLayout(), features: str = "paper", bias: bool = True,
                   out_init: float | None = None):
    """Stochastic actor for SAC: the same MLP with two outputs (loc, softplus scale) and a TanhNormal
    on [-u_max, u_max]; its deterministic action is u_max tanh(loc)."""
    net = nn.Sequential(
        ObservationScale(obs_scale, layout, features),
        _actor_mlp(layout.width, 2, hidden, bias, out_init),
        NormalParamExtractor(scale_mapping="biased_softplus_1.0", scale_lb=1e-4),
    )
    return ProbabilisticActor(
        TensorDictModule(net, in_keys=["observation"], out_keys=["loc", "scale"]),
        in_keys=["loc", "scale"], spec=Bounded(-u_max, u_max, shape=(1,)), distribution_class=TanhNormal,
        distribution_kwargs={"low": -u_max, "high": u_max, "tanh_loc": False},
        default_interaction_type=InteractionType.RANDOM, return_log_prob=False,
    )


def make_critic(variant: str, u_max: float, obs_scale: Sequence[float] = (1.0,) * 4,
                layout: ObservationLayout = ObservationLayout(), features: str = "paper",
                context: int = 0) -> ValueOperator:
    """The critic on ``observation`` and ``action``, and with ``context`` > 0 on the env's ``plant`` too."""
    return ValueOperator(TwoBranchCritic(variant, obs_scale, u_max, layout, features, context),
                         in_keys=["observation", "action", *(["plant"] if context else [])])


class DeterministicPolicy(nn.Module):
    """A snapshot of the actor as a plain module: observation (B, n_obs) -> u_p (B, 1) in [-u_max, u_max].

    The same function as the TorchRL actor (feature map, ReLU MLP plus the optional linear path ``skip`` (B,
    n_obs) @ (n_obs, 1), then u_max tanh; a residual one adds the base law's command, the observation's last
    channel, and clips), written as a
    chain of ``addmm`` on copied weights, the feature map folded into the first layer: about twice as
    fast per call as the module tree at small batches (the evaluation's 4-16 envs), free of torchrl
    for export, and unaffected by further training.
    """

    def __init__(self, weights: Sequence[torch.Tensor], biases: Sequence[torch.Tensor], u_max: float,
                 residual: bool = False, skip: torch.Tensor | None = None):
        super().__init__()
        for i, (w, b) in enumerate(zip(weights, biases)):  # buffers w0, b0, w1, ...: x @ w_i + b_i
            self.register_buffer(f"w{i}", w.detach().T.contiguous())
            self.register_buffer(f"b{i}", b.detach().clone())
        if skip is not None:  # (1, n_obs) -> buffer (n_obs, 1)
            self.register_buffer("skip", skip.detach().T.contiguous())
        self.n_layers, self.u_max, self.residual = len(weights), float(u_max), bool(residual)
        self.has_skip = skip is not None

    @classmethod
    def from_actor(cls, actor: TensorDictSequential, u_max: float) -> "DeterministicPolicy":
        net = actor[0].module
        mlp, skip = _mlp_and_skip(net)
        linears = [m for m in mlp.modules() if isinstance(m, nn.Linear)]
        weights = [m.weight for m in linears]
        biases = [m.weight.new_zeros(len(m.weight)) if m.bias is None else m.bias for m in linears]
        weights[-1], biases[-1] = weights[-1][:1], biases[-1][:1]  # SAC's (loc, scale) head: loc
        weights[0] = weights[0] @ net[0].input_matrix().T  # the feature map folded into the first layer
        skip = None if skip is None else skip.weight @ net[0].input_matrix().T  # ... and into the linear path
        return cls(weights, biases, u_max, residual=isinstance(getattr(actor[-1], "module", None), ResidualAction),
                   skip=skip)

    @property
    def n_inputs(self) -> int:
        """The observation width it takes."""
        return int(self.w0.shape[0])

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        buffers, h = self._buffers, observation
        for i in range(self.n_layers):
            h = torch.addmm(buffers[f"b{i}"], h, buffers[f"w{i}"])
            if i < self.n_layers - 1:
                h = h.relu()
        if self.has_skip:
            h = torch.addmm(h, observation, buffers["skip"])
        u = self.u_max * torch.tanh(h)
        if self.residual:  # the base law's command, the observation's last channel, plus the residual
            u = (u + self.u_max * observation[..., -1:]).clamp(-self.u_max, self.u_max)
        return u


def with_first_layer(policy: nn.Module, first: Callable[[torch.Tensor], torch.Tensor], u_max: float,
                     residual: bool = False) -> DeterministicPolicy:
    """``policy`` (an exported `DeterministicPolicy`: its buffers w0, b0, ..., skip) with the weights on its input,
    the first layer's and the linear path's (n_obs, out), replaced by ``first`` of them (cast back to their dtype);
    the other layers as they are. An identity ``first`` copies the policy."""
    buffers = dict(policy.named_buffers())
    layers = sum(1 for name in buffers if name[0] == "w" and name[1:].isdigit())
    mapped = lambda w: first(w).to(w.dtype)  # noqa: E731
    weights = [mapped(buffers["w0"]).T, *(buffers[f"w{i}"].T for i in range(1, layers))]
    return DeterministicPolicy(weights, [buffers[f"b{i}"] for i in range(layers)], u_max, residual=residual,
                               skip=mapped(buffers["skip"]).T if "skip" in buffers else None)


def with_older_inputs(policy: nn.Module, n: int, u_max: float, residual: bool = False) -> DeterministicPolicy:
    """``policy`` (an exported `DeterministicPolicy`) as the same function of an observation ``n`` inputs wider at
    its start (older history frames, which `CatFrames` puts first), those inputs at zero weight: how a policy of
    fewer frames starts one of more."""
    return with_first_layer(policy, lambda w: torch.cat([w.new_zeros(n, w.shape[1]), w]), u_max, residual)


@torch.no_grad()
def load_actor_weights(actor: TensorDictSequential, policy: nn.Module, name: str = "agent.init_policy") -> None:
    """Start ``actor`` (from `make_actor`) as an exported policy (`DeterministicPolicy`'s buffers w0, b0, ...):
    the feature map folded into its first layer is unfolded again, so the actor computes the policy's
    function. Refused, naming ``name``, where the layers' shapes or the biases differ."""
    net = actor[0].module
    mlp, skip = _mlp_and_skip(net)
    linears = [m for m in mlp.modules() if isinstance(m, nn.Linear)]
    buffers = dict(policy.named_buffers())
    if (skip is not None) != ("skip" in buffers):
        raise ValueError(f"{name}: the policy's actor has {'a' if 'skip' in buffers else 'no'} linear skip path, "
                         f"this one {'one' if skip is not None else 'none'} (agent.actor_skip)")
    weights = [buffers.get(f"w{i}") for i in range(len(linears))]
    if any(w is None for w in weights) or f"w{len(linears)}" in buffers:
        raise ValueError(f"{name}: the policy has {sum(k.startswith('w') for k in buffers)} layers, this actor "
                         f"{len(linears)}")
    unfold = net[0].input_inverse()  # features = obs @ M: W0 obs-form = M^-1 w0
    unread = net[0].unread
    for key in ("w0", "skip"):
        w = buffers.get(key)
        if unread and w is not None and w.shape[0] == unfold.shape[0] and bool(w[unread].abs().max() > 0):
            raise ValueError(f"{name}: the policy reads channels of older history frames that this actor does not "
                             "read (agent.history_inputs; before session 29 heave kept the rope's channels, now "
                             "rope)")
    for i, (layer, w) in enumerate(zip(linears, weights)):
        if i == 0 and w.shape[0] == unfold.shape[0]:
            w = (unfold @ w.double()).to(layer.weight.dtype)
        if tuple(w.T.shape) != tuple(layer.weight.shape):
            raise ValueError(f"{name}: layer {i} is {tuple(w.T.shape)} in the policy but {tuple(layer.weight.shape)} "
                             "in this actor (its observation layout or hidden sizes differ)")
        b = buffers[f"b{i}"]
        if layer.bias is None and bool(b.abs().max() > 0):
            raise ValueError(f"{name}: the policy's actor has biases, this one none (agent.actor_bias)")
        layer.weight.copy_(w.T)
        if layer.bias is not None:
            layer.bias.copy_(b)
    if skip is not None:
        w = buffers["skip"]
        if tuple(w.T.shape) != tuple(skip.weight.shape):
            raise ValueError(f"{name}: the linear skip path is {tuple(w.T.shape)} in the policy but "
                             f"{tuple(skip.weight.shape)} in this actor (its observation layout differs)")
        skip.weight.copy_((unfold @ w.double()).to(skip.weight.dtype).T)


def _mlp_and_skip(net: nn.Sequential) -> tuple[nn.Module, nn.Linear | None]:
    """The actor network's MLP and its `LinearSkip` linear path (None without one)."""
    core = net[1]
    return (core.mlp, core.linear) if isinstance(core, LinearSkip) else (net, None)
