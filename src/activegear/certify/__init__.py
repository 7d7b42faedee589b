"""Certification of a gear on the physical model: the landing cases, their limits, drop tests and stroke sizing.

See docs/certification.md. :func:`certify` flies the cases of CS-25 / 14 CFR Part 25
(§25.473–§25.483, §25.723(b)) and checks them against the aircraft's ``[limits]``;
:func:`drop_test` runs a single-gear drop test (§25.723) with the drop weights of
the former §25.725(b) (:func:`drop_weight`); :func:`size_strokes`
finds the least stroke of each gear at which every case passes, :func:`size_oleo_gear`
sizes a passive oleo gear on its drop tests and :func:`size_oleo_design` a design's gears on
their drop tests and the landing cases (docs/sizing.md).
"""

from activegear.certify.cases import CASE_NAMES, CASES, Case, CertifySettings, nose_clear_pitch
from activegear.certify.design_sizing import OleoDesignSizing, size_oleo_design
from activegear.certify.droptest import DropTestResult, drop_test, drop_weight, rig
from activegear.certify.limits import LimitAssumptions, effective_masses, estimate_limits
from activegear.certify.run import CaseResult, CertificationResult, DesignCertification, Failure, certify
from activegear.certify.sizing import (
    GearSizingTargets, OleoGearSizing, SizingError, StrokeSizing, size_oleo_gear, size_strokes, textbook_stroke,
)

__all__ = [
    "CASES", "CASE_NAMES", "Case", "CaseResult", "CertificationResult", "CertifySettings", "DesignCertification",
    "DropTestResult", "Failure", "GearSizingTargets", "LimitAssumptions", "OleoDesignSizing", "OleoGearSizing",
    "SizingError",
    "StrokeSizing", "certify", "drop_test", "drop_weight", "effective_masses", "estimate_limits", "nose_clear_pitch",
    "rig", "size_oleo_design", "size_oleo_gear", "size_strokes", "textbook_stroke",
]
