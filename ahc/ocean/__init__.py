"""Sea, waves and ship response: spectra, wave components, fast synthesis, RAOs, winch heave."""

from ahc.ocean.rao import RaoTable, load_rao
from ahc.ocean.recorded import HeaveFileConfig, HeaveFileReport, load_heave_csv, load_heave_file
from ahc.ocean.ship_motion import CraneGeometry, HeaveHistory, WinchHeaveModel, net_heave_transfer
from ahc.ocean.spectra import PAPER_SEA_STATES, SeaState, jonswap, pierson_moskowitz
from ahc.ocean.waves import WaveComponents, sample_components

__all__ = [
    "PAPER_SEA_STATES",
    "CraneGeometry",
    "HeaveFileConfig",
    "HeaveFileReport",
    "HeaveHistory",
    "RaoTable",
    "SeaState",
    "WaveComponents",
    "WinchHeaveModel",
    "jonswap",
    "load_heave_csv",
    "load_heave_file",
    "load_rao",
    "net_heave_transfer",
    "pierson_moskowitz",
    "sample_components",
]
