"""A distribution of sea states and headings to draw training histories from (``train_seas`` group).

``kind: fixed`` is one sea (``train.sea_state``) at the ship's heading, as the paper trains. ``kind:
random`` draws each history's sea from ``seas`` (names of the ``sea_state`` group, or ranges
``{hs: [lo, hi], tp: [lo, hi], spectrum, gamma}`` drawn uniformly), chosen with ``weights`` (null:
equally), its wave heading uniformly in ``heading_deg`` [deg] and, optionally, the crane's slewing
angle uniformly in ``slew_deg`` [deg]. A number instead of [lo, hi] fixes the value. ``sampling: stratified``
chooses the entries so that every prefix of the draws holds each entry in proportion to its weight within
one (equal weights: each block of len(seas) draws is a random permutation of the entries), where ``random``
(the default) draws them independently: a small pool, or the first histories of one (``imitation.records``),
then covers every sea.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ahc.config_keys import is_number, refuse_unknown, to_dict
from ahc.ocean.spectra import SPECTRA, SeaState

KINDS = ("fixed", "random")
SAMPLINGS = ("random", "stratified")


def _range(value, key: str, positive: bool) -> tuple[float, float]:
    """A number or [lo, hi] as (lo, hi), lo <= hi, finite (and > 0 if positive); else a ValueError naming key."""
    pair = (value, value) if is_number(value) else tuple(value) if isinstance(value, (list, tuple)) else ()
    allowed = "a number or [lo, hi] with lo <= hi" + (", both > 0" if positive else "")
    if not (len(pair) == 2 and all(is_number(v) and math.isfinite(v) for v in pair) and pair[0] <= pair[1]
            and (not positive or pair[0] > 0)):
        raise ValueError(f"{key} must be {allowed}, got {value!r}")
    return float(pair[0]), float(pair[1])


@dataclass(frozen=True)
class SeaRange:
    """Hs [m] and Tp [s] uniform in their [lo, hi], of one spectrum shape (gamma: JONSWAP's peak factor)."""

    hs: tuple[float, float]
    tp: tuple[float, float]
    spectrum: str = "pierson_moskowitz"
    gamma: float = 3.3

    @property
    def label(self) -> str:
        return f"hs {self.hs[0]:g}-{self.hs[1]:g} m, tp {self.tp[0]:g}-{self.tp[1]:g} s"


@dataclass(frozen=True)
class SeaDraw:
    """One training history's sea: the entry it came from (a name or a range's label), the sea state,
    the wave heading [deg] and the crane's slewing angle [deg] (None: the ship group's)."""

    entry: str
    sea: SeaState
    heading_deg: float
    slew_deg: float | None


@dataclass(frozen=True)
class TrainingSeas:
    """kind: fixed | random; seas: names (str) or `SeaRange`s; weights: one per entry (None: equal);
    heading_deg, slew_deg: (lo, hi) [deg] (slew None: the ship group's); sampling: random | stratified (how
    the entries are chosen, `stratified_entries`)."""

    kind: str = "fixed"
    seas: tuple = ()
    weights: tuple[float, ...] | None = None
    heading_deg: tuple[float, float] = (135.0, 135.0)
    slew_deg: tuple[float, float] | None = None
    sampling: str = "random"

    def draw(self, n: int, named: Mapping[str, SeaState], seed: int) -> list[SeaDraw]:
        """n draws from the distribution, reproducible from ``seed``; names are looked up in ``named``."""
        rng = np.random.default_rng(np.random.SeedSequence([int(seed), 15]))
        p = None if self.weights is None else np.asarray(self.weights) / sum(self.weights)
        if self.sampling == "stratified":
            entries = stratified_entries(n, np.full(len(self.seas), 1 / len(self.seas)) if p is None else p, rng)
        else:
            entries = rng.choice(len(self.seas), size=n, p=p)
        draws = []
        for i in entries:
            entry = self.seas[i]
            if isinstance(entry, str):
                sea, label = named[entry], entry
            else:
                sea = SeaState(float(rng.uniform(*entry.hs)), float(rng.uniform(*entry.tp)), entry.spectrum,
                               entry.gamma, name="range")
                label = entry.label
            heading = float(rng.uniform(*self.heading_deg))
            slew = None if self.slew_deg is None else float(rng.uniform(*self.slew_deg))
            draws.append(SeaDraw(label, sea, heading, slew))
        return draws


def stratified_entries(n: int, p: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """n entry indices whose every prefix of length m holds entry j m p_j times within one: each draw takes the
    entry furthest below its quota, ties broken at random."""
    counts, out = np.zeros(len(p)), np.empty(n, dtype=int)
    for i in range(n):
        deficit = (i + 1) * p - counts
        ties = np.flatnonzero(deficit >= deficit.max() - 1e-12)
        out[i] = ties[rng.integers(len(ties))]
        counts[out[i]] += 1
    return out


def build_training_seas(node, named: Mapping[str, SeaState], heading_deg: float) -> TrainingSeas:
    """The ``train_seas`` group's node -> `TrainingSeas` (absent: fixed); ``named`` are the sea_state
    group's entries, heading_deg the ship's (the fixed kind's heading). Errors name the key."""
    values = to_dict(node) if node is not None else {"kind": "fixed"}
    kind = values.get("kind")
    if kind not in KINDS:
        raise ValueError(f"train_seas.kind must be one of {KINDS}, got {kind!r}")
    if kind == "fixed":
        refuse_unknown(values, ("kind",), "train_seas")
        return TrainingSeas(heading_deg=(heading_deg, heading_deg))
    refuse_unknown(values, ("kind", "seas", "weights", "heading_deg", "slew_deg", "sampling"), "train_seas")
    sampling = values.get("sampling", "random")
    if sampling not in SAMPLINGS:
        raise ValueError(f"train_seas.sampling must be one of {SAMPLINGS}, got {sampling!r}")
    raw = values.get("seas")
    if not isinstance(raw, (list, tuple)) or not raw:
        raise ValueError(f"train_seas.seas must be a non-empty list of sea_state names or ranges, got {raw!r}")
    seas = tuple(_entry(e, f"train_seas.seas[{i}]", named) for i, e in enumerate(raw))
    weights = values.get("weights")
    if weights is not None:
        if not (isinstance(weights, (list, tuple)) and len(weights) == len(seas)
                and all(is_number(w) and math.isfinite(w) and w >= 0 for w in weights) and sum(weights) > 0):
            raise ValueError(f"train_seas.weights must be null or {len(seas)} numbers >= 0 (one per entry of "
                             f"train_seas.seas) with a positive sum, got {weights!r}")
        weights = tuple(float(w) for w in weights)
    slew = values.get("slew_deg")
    heading = _range(values.get("heading_deg", heading_deg), "train_seas.heading_deg", positive=False)
    return TrainingSeas("random", seas, weights, heading,
                        None if slew is None else _range(slew, "train_seas.slew_deg", positive=False), sampling)


def _entry(value, key: str, named: Mapping[str, SeaState]) -> str | SeaRange:
    if isinstance(value, str):
        if value not in named:
            raise ValueError(f"{key} = {value!r} is not a sea_state entry; known: {sorted(named)}")
        return value
    if not isinstance(value, Mapping):
        raise ValueError(f"{key} must be a sea_state name or {{hs: [lo, hi], tp: [lo, hi]}}, got {value!r}")
    refuse_unknown(value, ("hs", "tp", "spectrum", "gamma"), key)
    for required in ("hs", "tp"):
        if required not in value:
            raise ValueError(f"{key}.{required} is missing: give a number or [lo, hi]")
    spectrum = value.get("spectrum", "pierson_moskowitz")
    if spectrum not in SPECTRA:
        raise ValueError(f"{key}.spectrum must be one of {SPECTRA}, got {spectrum!r}")
    gamma = value.get("gamma", 3.3)
    if not (is_number(gamma) and math.isfinite(gamma) and gamma > 0):
        raise ValueError(f"{key}.gamma must be a finite number > 0, got {gamma!r}")
    return SeaRange(_range(value["hs"], f"{key}.hs", positive=True), _range(value["tp"], f"{key}.tp", positive=True),
                    spectrum, float(gamma))


def draws_table(draws: Sequence[SeaDraw]) -> dict[str, list]:
    """The draws as columns (for pool.csv)."""
    return {"entry": [d.entry for d in draws], "hs_m": [d.sea.hs for d in draws], "tp_s": [d.sea.tp for d in draws],
            "spectrum": [d.sea.spectrum for d in draws], "heading_deg": [d.heading_deg for d in draws],
            "slew_deg": [d.slew_deg for d in draws]}
