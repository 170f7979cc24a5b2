"""Exogenous signals: the paper's disturbance and measurement noise (flat spectra), the offset reference."""

from ahc.signals.flat_band import (
    PAPER_DISTURBANCE,
    PAPER_NOISE,
    BandLimitedSignal,
    FlatSpectrum,
    band_limited,
)
from ahc.signals.offset import OffsetProfile, OffsetReference

__all__ = [
    "PAPER_DISTURBANCE",
    "PAPER_NOISE",
    "BandLimitedSignal",
    "FlatSpectrum",
    "OffsetProfile",
    "OffsetReference",
    "band_limited",
]
