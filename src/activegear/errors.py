"""Exceptions shared across activegear.

Every user mistake (a bad file, an out-of-range value, an unknown preset) is a
:class:`ConfigError`; the CLI prints its message on one line and exits with 2.
"""

from __future__ import annotations


class ActiveGearError(Exception):
    """Base class for errors that are reported to the user without a traceback."""


class ConfigError(ActiveGearError, ValueError):
    """Invalid configuration: a bad TOML file, a missing or unknown key, a bad value.

    Parameters
    ----------
    problems : str or list of str
        One message per violation; all are reported together.
    """

    def __init__(self, problems: str | list[str]):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        super().__init__("; ".join(self.problems))


class SimulationError(ActiveGearError):
    """A simulation that could not produce a trustworthy result (e.g. it diverged)."""


class OutputError(ActiveGearError):
    """An output folder or file that cannot be written."""


#: Status codes written by the simulation kernel, one per batch element.
STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_BOUND = 2
STATUS_LOOP = 3
STATUS_STIFF = 4
STATUS_STOPPED = 5

STATUS_MESSAGES = {
    STATUS_OK: "ok",
    STATUS_NONFINITE: "diverged: the state became non-finite",
    STATUS_BOUND: "diverged: a displacement exceeded its physical bound "
    "(|z|, |z_i| or |suspension travel| > 10 m, or |pitch|, |roll| > 1 rad)",
    STATUS_LOOP: "diverged: the actuator's algebraic loop (derivative term) did not converge",
    STATUS_STIFF: "too stiff: the design needs a time step below the simulator's minimum "
    "(raise max_substeps or lower the gains)",
    STATUS_STOPPED: "stopped early: its partial cost already exceeded the bound it was given",
}
