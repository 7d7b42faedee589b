"""Run a landing-gear design optimization end to end: problem, algorithm, stopping, outputs."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from activegear.config import load_design
from activegear.config.schema import Aircraft, Design, Scenario
from activegear.errors import ConfigError, SimulationError
from activegear.optimize import (
    BeesAlgorithm, BeesSettings, MaxEvaluations, MaxIterations, MaxTime, OptimizeResult, Stagnation,
    TerminateIfAny, cmaes_baseline, differential_evolution_baseline, minimize,
)

BASELINES = {"de": differential_evolution_baseline, "cmaes": cmaes_baseline}
from activegear.tuning.problem import TouchdownProblem
from activegear.tuning.space import DesignSpace


@dataclass
class DesignOptimization:
    """An optimized design with its run: the optimizer result and the costs of the reference designs."""

    problem: TouchdownProblem
    result: OptimizeResult
    design: Design
    baseline_costs: dict[str, float]

    def summary(self) -> dict:
        r = self.result
        return {
            "objective": self.problem.terms, "scenarios": [s.name for s in self.problem.scenarios],
            "best_cost": r.fun, "nfev": r.nfev, "nit": r.nit, "success": r.success, "message": r.message,
            "baselines": self.baseline_costs, "elapsed_s": r.elapsed,
        }


def termination(*, iterations: int | None = None, evaluations: int | None = None,
                seconds: float | None = None, stagnation: int | None = None, tol: float = 1e-9):
    """Stop on whichever limit comes first; ``iterations=100`` when nothing is given."""
    terms = []
    if iterations is not None:
        terms.append(MaxIterations(iterations))
    if evaluations is not None:
        terms.append(MaxEvaluations(evaluations))
    if seconds is not None:
        terms.append(MaxTime(seconds))
    if stagnation is not None:
        terms.append(Stagnation(tol, stagnation))
    if not terms:
        terms.append(MaxIterations(100))
    return terms[0] if len(terms) == 1 else TerminateIfAny(*terms)


def optimize_design(aircraft: Aircraft, scenarios: list[Scenario], *, objective="type2",
                    settings: BeesSettings | None = None, stop=None, seed: int | None = 0,
                    space: DesignSpace | None = None, checkpoint: str | os.PathLike | None = None,
                    resume: bool = False, progress=None, name: str | None = None,
                    max_substeps: int = 64, algorithm: str = "bees",
                    max_evaluations: int | None = None, early_stopping: bool = True) -> DesignOptimization:
    """Optimize the 14 design values with the Bees Algorithm (or a baseline for comparison).

    ``algorithm="de"`` (scipy differential evolution) and ``"cmaes"`` (the ``cma``
    package) run on the same problem with a budget of ``max_evaluations``
    simulations; they have no checkpoint.

    ``early_stopping`` lets the simulator drop a candidate as soon as it cannot
    matter to the colony; the result is the same without it.

    Returns a :class:`DesignOptimization`; raises :class:`SimulationError` when every
    candidate diverged (no feasible design).
    """
    problem = TouchdownProblem(aircraft, scenarios, objective=objective, space=space, max_substeps=max_substeps,
                               early_stopping=early_stopping)
    if resume and checkpoint is not None:
        check_checkpoint(problem, settings or BeesSettings(), checkpoint, seed=seed)
    if algorithm == "bees":
        result = minimize(problem, BeesAlgorithm(settings or BeesSettings()), stop or termination(), rng=seed,
                          checkpoint=checkpoint, resume=resume, progress=progress)
    elif algorithm in BASELINES:
        if max_evaluations is None:
            raise ConfigError(f"algorithm {algorithm!r} needs an evaluation budget (max_evaluations)")
        try:
            result = BASELINES[algorithm](problem, max_evaluations=max_evaluations, rng=seed)
        except ValueError as exc:
            raise ConfigError(f"--algorithm {algorithm}: {exc}") from None
    else:
        raise ConfigError(f"algorithm = {algorithm!r}: must be bees, {' or '.join(BASELINES)}")
    if not result.success or result.x is None:
        raise SimulationError(f"optimization failed: {result.message}")
    prefix = {"bees": "ba", "de": "de", "cmaes": "cmaes"}[algorithm]
    label = name or f"{prefix}-{'-'.join(problem.terms)}"
    title = {"bees": "Bees-Algorithm", "de": "Differential-evolution", "cmaes": "CMA-ES"}[algorithm]
    design = problem.space.design(result.x, name=label, description=(
        f"{title} design for {objective} on {', '.join(s.name for s in scenarios)} "
        f"(seed {seed}, {result.nfev} evaluations, cost {result.fun:.6g})."))
    refs = [load_design(n) for n in ("passive", "zn", "ba1", "ba2")]
    costs = problem.evaluate_designs(refs)
    baseline = {d.name: float(c) for d, c in zip(refs, costs)}
    return DesignOptimization(problem, result, design, baseline)


#: Largest checkpoint file read [bytes] (a 100-iteration run writes about 100 kB).
MAX_CHECKPOINT_BYTES = 256 << 20


class _AlreadyDone:
    """A termination that has already happened: :func:`minimize` only loads the checkpoint."""

    message = "checkpoint checked"

    def has_terminated(self, algorithm) -> bool:
        return True


def check_checkpoint(problem: TouchdownProblem, settings: BeesSettings, checkpoint: str | os.PathLike,
                     *, seed: int | None = 0) -> None:
    """Load ``checkpoint`` exactly as a resumed run would, on a throw-away algorithm, without evaluating.

    Checkpoints are JSON (never pickle): a garbage, truncated, foreign or tampered
    file, one written for another configuration (its fingerprint differs) or one whose
    state does not fit the settings is refused here, before any work.

    Raises
    ------
    ConfigError
        With one line saying what is wrong with the file.
    """
    path = Path(checkpoint)
    where = f"--resume: checkpoint {path}"
    try:
        if not path.exists():
            raise ConfigError(f"{where}: no such file")
        if not path.is_file():
            raise ConfigError(f"{where}: not a regular file")
        if path.stat().st_size > MAX_CHECKPOINT_BYTES:
            raise ConfigError(f"{where}: larger than {MAX_CHECKPOINT_BYTES} bytes, not a checkpoint")
        minimize(problem, BeesAlgorithm(settings), _AlreadyDone(), rng=seed, checkpoint=path, resume=True)
    except ConfigError:
        raise
    except UnicodeDecodeError:
        raise ConfigError(f"{where}: not a valid checkpoint (not UTF-8 text)") from None
    except KeyError as exc:
        raise ConfigError(f"{where}: not a valid checkpoint (missing field {exc})") from None
    except RecursionError:
        raise ConfigError(f"{where}: not a valid checkpoint (nested too deeply)") from None
    except OSError as exc:
        raise ConfigError(f"{where}: cannot read: {exc.strerror or exc}") from None
    except (ValueError, TypeError, AttributeError, IndexError, OverflowError) as exc:
        text = str(exc).replace(f"{path} is ", "").replace(f"cannot resume from {path}: ", "")
        if not text.startswith(("not ", "it was written")):
            text = f"not a valid checkpoint ({text or type(exc).__name__})"
        if len(text) > 400:
            text = text[:400] + "..."
        raise ConfigError(f"{where}: {text}") from None
