"""Signals and measures: channel names, RMS, peak, ITAE, objectives, spectra and load combinations."""

from activegear.signals.channels import CHANNELS, MEASURES, Channel, channel_index
from activegear.signals.combinations import load_combinations, load_combinations_to_dict
from activegear.signals.measures import itae, peak, psd, rms
from activegear.signals.objective import Measure, Objective, measure, parse_objective

__all__ = [
    "CHANNELS", "MEASURES", "Channel", "Measure", "Objective", "channel_index",
    "itae", "load_combinations", "load_combinations_to_dict", "measure", "parse_objective", "peak", "psd", "rms",
]
