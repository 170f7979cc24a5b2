"""What a policy observes: the layout of its input vector.

One frame at t_k is ``[z_w - r, zdot_w - rdot, z_winch, zdot_winch]`` (eq. 24: the winch's rope, then the MRU's
heave at the winch) [m, m/s], then the heave preview's P samples [m] (if any), then the
drive's own two signals (if ``drive``): the swash angle against its bound, sat(x_p) / x_p_max [-], and
the rope speed against its limit, zdot_w / v_max [-] (v_max = `WinchParams.max_rope_speed`, 1.125 m/s
for Table 2), then (if ``pressure``) the load pressure against the design model's holding pressure,
dp / dp_hold - 1 [-] (0 with the design payload at rest: `WinchParams.holding_pressure`, 9.4 MPa for
Table 2's 1 t; another payload holds at m / m_design - 1), then (if ``base``) the command of the
classical law a residual policy corrects, u_base / u_max [-] (`ahc.envs.base_law`). A policy with
``history`` H > 1 sees the last H frames side by side, oldest first, newest (t_k) last, as TorchRL's
``CatFrames`` stacks them; before H frames exist the first one is repeated (``CatFrames``' padding "same").
With ``history_inputs`` ``heave`` the older frames reach the networks only through the MRU's heave and rate
(channels 2 and 3, z_winch and zdot_winch): a memory of the ship's motion, outside the loop. With ``rope`` only
through the rope's z_w - r and zdot_w - rdot (channels 0 and 1): a memory inside the loop, what ``heave`` kept
until session 29 (docs/environment.md). The networks' weights on every other channel of an older frame are zero:
the input vector is the same, what the policy reads of it is not.
"""

from __future__ import annotations

from dataclasses import dataclass

from torchrl.envs import CatFrames

from ahc.config_keys import check_count

MEASUREMENTS = 4
DRIVE_CHANNELS = 2
PRESSURE_CHANNELS = 1
BASE_CHANNELS = 1
#: What the older history frames carry to the networks: every channel, or the two that ``KEPT_CHANNELS`` names.
HISTORY_INPUTS = ("all", "heave", "rope")
#: A frame's MRU heave and rate (z_winch, zdot_winch), and the rope's motion (z_w - r, zdot_w - rdot).
HEAVE_CHANNELS, ROPE_CHANNELS = (2, 3), (0, 1)
#: The channels of an older frame that ``history_inputs`` keeps.
KEPT_CHANNELS = {"heave": HEAVE_CHANNELS, "rope": ROPE_CHANNELS}


@dataclass(frozen=True)
class ObservationLayout:
    """preview: heave-preview samples per frame; drive: the drive's two channels per frame; pressure: the
load pressure's channel; base: the base law's command as the frame's last channel; history: frames stacked
(1: the current one only); history_inputs: all | heave | rope, what the older frames carry (the module's
docstring)."""

    preview: int = 0
    drive: bool = False
    history: int = 1
    base: bool = False
    pressure: bool = False
    history_inputs: str = "all"

    def __post_init__(self) -> None:
        for key, low in (("preview", 0), ("history", 1)):
            check_count(getattr(self, key), f"observation {key}", low)
        for key in ("drive", "base", "pressure"):
            if not isinstance(getattr(self, key), bool):
                raise ValueError(f"observation {key} must be true or false, got {getattr(self, key)!r}")
        if self.history_inputs not in HISTORY_INPUTS:
            raise ValueError(f"observation history_inputs must be one of {list(HISTORY_INPUTS)}, "
                             f"got {self.history_inputs!r}")

    @property
    def frame(self) -> int:
        """Features of one frame."""
        return (MEASUREMENTS + self.preview + DRIVE_CHANNELS * self.drive + PRESSURE_CHANNELS * self.pressure
                + BASE_CHANNELS * self.base)

    @property
    def swash(self) -> int:
        """Index of the swash channel in a frame (with ``drive``; the rope speed's is the next)."""
        return MEASUREMENTS + self.preview

    @property
    def load_pressure(self) -> int:
        """Index of the load pressure's channel in a frame (with ``pressure``)."""
        return MEASUREMENTS + self.preview + DRIVE_CHANNELS * self.drive

    @property
    def width(self) -> int:
        """Features of the whole input: history x frame."""
        return self.history * self.frame

    @property
    def older_first_two(self) -> list[int]:
        """Indices of the older frames' first two channels (every frame but the newest)."""
        return [h * self.frame + c for h in range(self.history - 1) for c in range(2)]

    @property
    def unread(self) -> list[int]:
        """Indices of the inputs the networks do not read (``history_inputs`` heave or rope: every channel of an
        older frame but the two it keeps, ``KEPT_CHANNELS``)."""
        if self.history_inputs == "all":
            return []
        kept = KEPT_CHANNELS[self.history_inputs]
        return [h * self.frame + c for h in range(self.history - 1) for c in range(self.frame) if c not in kept]

    def describe(self) -> str:
        parts = [f"{self.history} frame(s) of {self.frame}: 4 measurements"]
        if self.preview:
            parts.append(f"{self.preview} preview samples")
        if self.drive:
            parts.append("2 drive signals (x_p / x_p_max, zdot_w / v_max)")
        if self.pressure:
            parts.append("the load pressure (dp / dp_hold - 1)")
        if self.base:
            parts.append("the base law's command (u_base / u_max)")
        kept = {"heave": "the heave and its rate", "rope": "the rope's z_w - r and its rate"}
        older = f"; of the older frames only {kept[self.history_inputs]} are read" if self.unread else ""
        return f"{self.width} inputs = " + ", ".join(parts) + older

    def to_dict(self) -> dict:
        return {"preview": self.preview, "drive": self.drive, "history": self.history, "base": self.base,
                "pressure": self.pressure, "history_inputs": self.history_inputs, "width": self.width}

    @classmethod
    def from_meta(cls, meta: dict) -> "ObservationLayout":
        """The layout a policy.json records (``observation``); a policy exported before the entry existed
        observes the 4 measurements and its preview; one from before ``base`` or ``pressure``, neither; one from
        before ``history_inputs``, every channel of its frames."""
        entry = meta.get("observation")
        if entry is None:
            return cls(preview=int((meta.get("preview") or {}).get("steps", 0)))
        return cls(int(entry["preview"]), bool(entry["drive"]), int(entry["history"]), bool(entry.get("base", False)),
                   bool(entry.get("pressure", False)), str(entry.get("history_inputs", "all")))


def history_transform(history: int) -> CatFrames:
    """The env transform that stacks the last ``history`` observation frames into ``observation``."""
    ObservationLayout(history=history)
    return CatFrames(N=history, dim=-1, in_keys=["observation"], out_keys=["observation"], padding="same")
