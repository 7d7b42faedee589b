"""``activegear``: simulate touchdowns, show configuration, optimize and reproduce the paper.

Commands stay thin: parse, call the library, render. Results go to stdout,
messages and progress to stderr. Exit codes are in ``_exit.py``; every option
can also be set by an ``ACTIVEGEAR_<OPTION>`` environment variable.
"""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

import click

from activegear.cli import _exit
from activegear.cli._console import err, error, note, out, print_table
from activegear.cli.certify_cmd import certify, droptest
from activegear.cli.calibrate_cmd import calibrate
from activegear.cli._options import MODEL_KEYS, aircraft_option, config_option, model_options, with_model_options
from activegear.cli.pareto_cmd import pareto
from activegear.cli._resume import resumable
from activegear.cli.paths_cmd import paths
from activegear.cli.reproduce_cmd import reproduce
from activegear.cli.size_cmd import size
from activegear.cli.sweep_cmd import check_cluster_options, cluster_options, cluster_simulator, sweep


@click.group(context_settings={"auto_envvar_prefix": "ACTIVEGEAR", "help_option_names": ["-h", "--help"]},
             epilog=_exit.epilog())
@click.version_option(package_name="activegear")
def app():
    """Touchdown simulation and Bees-Algorithm optimization of passive and active landing gear."""


@app.command("examples")
@click.argument("folder", type=click.Path(path_type=Path))
@click.option("--overwrite", is_flag=True, help="Replace example files already in FOLDER.")
def examples(folder, overwrite):
    """Write the example input files into FOLDER: a drop-test record and its scenario, the paper's
    Table 6 as a calibration target, and a Monte Carlo study file (the README's commands use them)."""
    from activegear.examples import write_examples

    for path in write_examples(folder, overwrite=overwrite):
        out.print(str(path))


@app.group("config")
def config_app():
    """Inspect configuration."""


def scenario_options(f):
    """--scenario plus the flags that override its fields."""
    opts = [
        click.option("--scenario", default="three-point", show_default=True,
                     help="Scenario preset (three-point, two-point, one-point, sensitivity) or TOML file."),
        click.option("--sink-speed", type=float, help="Override: sink speed [m/s], positive down."),
        click.option("--pitch-deg", type=float, help="Override: initial pitch [deg], nose up."),
        click.option("--roll-deg", type=float, help="Override: initial roll [deg], right wing down."),
        click.option("--mass-factor", type=float, help="Override: factor on the sprung mass."),
        click.option("--duration", type=float, help="Override: simulated time [s]."),
        click.option("--touchdown", type=click.Choice(["simultaneous", "sequential"]),
                     help="Override: touchdown reading of the paper's model."),
        *model_options,
        click.option("--seat-x", type=float, help="Override: comfort measured this far ahead of the centre of gravity [m]."),
    ]
    for opt in reversed(opts):
        f = opt(f)
    return f


def _scenario(kw: dict):
    from activegear.cli._inputs import scenario_from_options

    keys = ("sink_speed", "pitch_deg", "roll_deg", "mass_factor", "duration", "touchdown", "seat_x", *MODEL_KEYS)
    return scenario_from_options(kw.pop("scenario"), **{k: kw.pop(k) for k in keys})


# ----------------------------------------------------------------------------- simulate
@app.command()
@click.option("--design", "design", multiple=True,
              help="Design preset (passive, zn, ba1, ba2) or TOML file; repeat to compare.  [default: passive]")
@aircraft_option
@scenario_options
@config_option
@click.option("--sample-rate", type=float, default=1000.0, show_default=True, help="Measure grid [Hz].")
@click.option("--output-rate", type=float, default=100.0, show_default=True, help="Recorded time histories [Hz].")
@click.option("--json", "json_", is_flag=True, help="Print one JSON document instead of a table.")
@click.option("--out", "out_dir", type=click.Path(path_type=Path), help="Write time histories (CSV), metrics (JSON) and a figure here.")
def simulate(design, aircraft, config_file, sample_rate, output_rate, json_, out_dir, **scenario_kw):
    """Simulate a touchdown and print its RMS and peak measures and ITAE objectives.

    --config FILE takes the aircraft, design and scenario from one file; the
    scenario flags (--sink-speed, ...) still override its scenario.
    """
    from activegear.cli._inputs import aircraft_from_option, case_from_options, designs_from_options
    from activegear.files import prepare_output_dir
    from activegear.sim import simulate as run

    case = case_from_options(config_file, aircraft=aircraft, design=list(design), scenario=scenario_kw["scenario"])
    scenario_kw["scenario"] = case["scenario"]
    ac = aircraft_from_option(case["aircraft"])
    sc = _scenario(scenario_kw)
    designs = designs_from_options(case["design"])
    # a rolling landing's load combinations need the channels on the measure grid
    rate = sample_rate if sc.rolling and out_dir is None else output_rate
    resp = run(ac, sc, designs, sample_rate=sample_rate, output_rate=rate, record=out_dir is not None or sc.rolling)
    combinations = _load_combinations(resp, designs)
    if out_dir is not None:  # only now: a run that raises (bad rates, say) leaves no folder behind
        prepare_output_dir(out_dir)
        _write_simulation(resp, out_dir, combinations)
    if json_:
        docs = _documents(resp, combinations)
        doc = docs[0] if len(docs) == 1 else {"schema_version": docs[0]["schema_version"], "results": docs}
        sys.stdout.write(json.dumps(doc, indent=2, allow_nan=False) + "\n")
    else:
        from activegear.report.tables import engineering_rich_table, measures_rich_table

        print_table(measures_rich_table(resp), key=2)
        print_table(engineering_rich_table(resp), key=2)
        if combinations:
            from activegear.report.tables import load_combinations_rich_table

            for name, table in zip(resp.names, combinations):
                print_table(load_combinations_rich_table(table, name), key=2)
        if out_dir is not None:
            err.print(f"wrote {out_dir}/metrics.json, timeseries_*.csv and response.png")
    if resp.diverged.any():
        for name, msg, ok in zip(resp.names, resp.message, resp.success):
            if not ok:
                error(f"design {name}: {msg}")
        raise click.exceptions.Exit(_exit.FAILED)


def _load_combinations(resp, designs) -> list:
    """Each design's load combinations (a rolling landing), from channels recorded on the measure grid.

    Recorded at another rate (``--out`` with its ``--output-rate``), the extremes would
    miss the peaks: the landing is then flown again, recorded at the sample rate.
    Empty without a forward speed.
    """
    from activegear.signals import load_combinations
    from activegear.sim import simulate as run

    if not resp.model.rolling:
        return []
    fine = resp
    if resp.output_rate != resp.sample_rate:
        fine = run(resp.aircraft, resp.scenario, designs, sample_rate=resp.sample_rate,
                   output_rate=resp.sample_rate, record=True)
    return [load_combinations(fine, i) for i in range(len(resp))]


def _documents(resp, combinations: list) -> list[dict]:
    from activegear.signals import load_combinations_to_dict

    docs = [resp.to_dict(i) for i in range(len(resp))]
    for doc, table in zip(docs, combinations):
        doc["load_combinations"] = load_combinations_to_dict(table)
    return docs


def _write_simulation(resp, out_dir: Path, combinations: list) -> None:
    from activegear.files import atomic_write_text
    from activegear.report.figures import response_figure, save_figure

    docs = _documents(resp, combinations)
    atomic_write_text(out_dir / "metrics.json", json.dumps(docs[0] if len(docs) == 1 else {"results": docs},
                                                           indent=2, allow_nan=False) + "\n")
    for i, name in enumerate(resp.names):
        safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in name)
        atomic_write_text(out_dir / f"timeseries_{safe}.csv", resp.to_pandas(i).to_csv(index=False))
    save_figure(response_figure(resp, title=f"{resp.aircraft.name}: {resp.scenario.name} landing"), out_dir / "response.png")


# ----------------------------------------------------------------------------- optimize
def _budget(budget: dict) -> str:
    """A budget of :func:`~activegear.tuning.run.budget_of` in the command line's words."""
    flags = {"iterations": "--iterations", "evaluations": "--evaluations", "seconds": "--time-limit",
             "stagnation": "--stagnation"}
    return ", ".join(f"{flags[k]} {v:g}" for k, v in budget.items() if k in flags) or "none"


def _finite(value):
    """A float option's value, refused unless finite (click's FloatRange lets nan and inf through)."""
    if value is not None and not math.isfinite(value):
        raise click.BadParameter(f"{value} is not a finite number.")
    return value


@app.command()
@click.option("--objective",
              help="type1, type2, or a weighted sum like '2*rms.bounce_displacement + rms.suspension_travel'.  "
                   "[default: type2 on the paper's model; on the physical model "
                   "'engineering.load_factor_peak + engineering.strut_force_peak', each relative to passive]")
@click.option("--scenario", "scenarios", multiple=True,
              help="Scenario preset or TOML file; repeat to require a design good on all.  [default: three-point]")
@aircraft_option
@click.option("--iterations", type=click.IntRange(min=1),
              help="Stop after this many iterations (refined: after the 25th, each is a CMA-ES batch of 64).  "
                   "[default: once converged (the best cost improved by under 1e-6 over 4,000 simulations), "
                   "at most the evaluations of 100 iterations of the Bees Algorithm, 44,948 for the paper colony]")
@click.option("--evaluations", type=click.IntRange(min=1), help="Stop before exceeding this many simulations.")
@click.option("--time-limit", type=click.FloatRange(min=0, min_open=True), callback=lambda ctx, param, v: _finite(v),
              help="Stop after this many seconds.")
@click.option("--stagnation", type=click.IntRange(min=1), help="Stop after this many iterations without improvement.")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Random seed (same seed, same result).")
@click.option("--colony", default="200,30,8,16,7,100", show_default=True,
              help="Bees Algorithm n,m,e,nep,nsp,ngh (paper Table 2); ngh in per mille of each range.")
@click.option("--shrink", type=float, help="Neighbourhood shrinking factor in (0, 1].  [default: 0.75]")
@click.option("--stlim", type=click.IntRange(min=1), help="Abandon a site after this many iterations without improvement.  [default: 3]")
@click.option("--selection", type=click.Choice(["colony", "patch"]),
              help="Next sites: the best bees of the whole colony, one per patch (colony), or the best bee of each patch (patch).  [default: colony]")
@click.option("--out", "out_dir", type=click.Path(path_type=Path), help="Write best design, history, summary and figure here.")
@click.option("--checkpoint", type=click.Path(path_type=Path), help="Checkpoint file, written after every iteration.  [default: OUT/checkpoint.json]")
@click.option("--resume", is_flag=True, help="Continue from the checkpoint.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@click.option("--algorithm", type=click.Choice(["bees", "de", "cmaes"]), default="bees", show_default=True,
              help="bees, or a baseline for comparison at the same --evaluations budget.")
@click.option("--no-early-stopping", is_flag=True,
              help="Simulate every candidate to the end, even one that can no longer matter (same result, slower).")
@click.option("--preset", type=click.Choice(["refined", "standard", "paper"]), default="refined", show_default=True,
              help="refined: the Bees Algorithm, its sites refined by CMA-ES after 25 iterations; standard: the Bees "
                   "Algorithm alone (shrinking, abandonment, colony selection); paper: the paper's basic algorithm. "
                   "--shrink, --stlim and --selection override it.")
@click.option("--restarts", type=click.IntRange(min=1), default=1, show_default=True,
              help="Run this many seeds (--seed, --seed + 1, ...), each within the limits, and keep the best.")
@cluster_options
@with_model_options
@resumable
def optimize(objective, scenarios, aircraft, iterations, evaluations, time_limit, stagnation, seed, colony,
             shrink, stlim, selection, out_dir, checkpoint, resume, quiet, algorithm, no_early_stopping,
             preset, restarts, local_cluster, scheduler, recorded_options, **model_kw):
    """Optimize PID gains, pressures and struts of nose and main gears with the Bees Algorithm.

    With --local-cluster or --scheduler each iteration's simulations are spread over
    the workers of a dask.distributed cluster, with the same result as in-process.
    --resume continues the run of the checkpoint as it was; options given again must
    match it, except a larger --iterations, --evaluations or --time-limit, which extends it.
    """
    from activegear.cli._inputs import load_aircraft, scenario_from_options
    from activegear.cli._progress import iteration_progress
    from activegear.report.optimization import write_optimization
    from activegear.signals.objective import Objective, default_objective, parse_objective, static_weight_warning
    from activegear.tuning.run import (
        bees_evaluations, colony_settings, default_termination, output_paths, prepare_optimization, termination,
    )

    check_cluster_options(local_cluster, scheduler)
    if objective is not None:
        parse_objective(objective)  # a bad objective is an error before the files are read
    ac = load_aircraft(aircraft)
    scs = [scenario_from_options(s, **model_kw) for s in (scenarios or ["three-point"])]
    objective = objective or default_objective(s.model for s in scs)
    warning = static_weight_warning(objective, [s.model for s in scs])
    if warning:
        note(warning, "warning")
    settings = colony_settings(colony, preset=preset, shrink=shrink, stlim=stlim, selection=selection)
    checkpoint = output_paths(out_dir, checkpoint, resume)
    # by default until converged, within the evaluations of 100 iterations of the Bees Algorithm alone
    stop = termination(iterations=iterations, evaluations=evaluations, seconds=time_limit, stagnation=stagnation,
                       default=default_termination(settings))
    job = prepare_optimization(ac, scs, objective=objective, settings=settings, stop=stop, seed=seed,
                               checkpoint=checkpoint, resume=resume, algorithm=algorithm,
                               max_evaluations=evaluations or settings.evaluations_per_iteration * (iterations or 100),
                               early_stopping=not no_early_stopping, restarts=restarts, options=recorded_options)
    if job.finished:
        err.print((f"{checkpoint}: this run has already ended within its budget (seed {seed}); nothing to do. "
                         "Give a larger --iterations, --evaluations or --time-limit with --resume to extend it."))
        return
    if job.extension is not None:
        err.print((f"extending the run of {checkpoint}: {_budget(job.extension['from'])} → "
                         f"{_budget(job.extension['to'])}"))
    by_default = not (iterations or evaluations or time_limit or stagnation)
    total = iterations or (bees_evaluations(settings, 100) if by_default else None)  # the default counts evaluations
    total = None if total is None else total * restarts
    what = (f"Bees Algorithm: {settings.evaluations_per_iteration} simulations per iteration"
            if algorithm == "bees" else f"{algorithm} baseline")
    if algorithm == "bees" and settings.refine is not None:
        what += f", refined by CMA-ES after {settings.refine.after} iterations ({settings.refine.popsize} per iteration)"
    err.print(f"{what}, objective {objective}, scenarios {', '.join(s.name for s in scs)}, seed {seed}")
    try:
        with cluster_simulator(job.problem, local_cluster, scheduler):
            with iteration_progress(total, enabled=not quiet) as bar:
                run = job.run((lambda i, nfev, best: bar(nfev, nfev, best)) if by_default else bar)
    except KeyboardInterrupt:
        if checkpoint is not None:
            error(f"interrupted; continue with the same command and --resume (checkpoint {checkpoint})")
        else:
            error("interrupted (no checkpoint was written; use --out or --checkpoint)")
        raise click.exceptions.Exit(_exit.INTERRUPTED)
    from activegear.config import dumps

    r = run.result
    err.print(f"{r.message}: best cost {r.fun:.6g} after {r.nit} iterations, {r.nfev} simulations, {r.elapsed:.1f} s")
    if len(run.runs) > 1:
        costs = sorted(x["best_cost"] for x in run.runs)
        err.print(f"{len(costs)} runs (seeds {run.runs[0]['seed']}..{run.runs[-1]['seed']}): best {costs[0]:.6g} "
                  f"(seed {run.seed}), worst {costs[-1]:.6g} ({100 * (costs[-1] / costs[0] - 1):.2g} % above)")
    if run.at_bounds:
        err.print("at a bound of the search space (the design might go further; docs/optimization.md gives the "
                  "bounds): " + ", ".join(
            f"{b['variable']} = {b['value']:.4g} ({b['bound']})" for b in run.at_bounds))
    if run.problem.simulated_fraction < 1.0:
        err.print(f"early stopping: {run.problem.simulated_fraction:.0%} of the landing time was simulated")
    if run.baseline_costs and Objective(objective).relative:
        total = sum(Objective(objective).terms.values())
        err.print(f"costs relative to the passive design: each measure divided by passive's, so passive costs {total:g}")
    for name, cost in run.baseline_costs.items():
        err.print(f"  {name:8s} cost {cost:.6g}")
    if out_dir is not None:
        files = write_optimization(run, out_dir)
        err.print("wrote " + ", ".join(str(f) for f in files))
    sys.stdout.write(dumps(design=run.design))


# ----------------------------------------------------------------------------- tune
@app.group()
def tune():
    """Classic controller tuning on the model."""


@tune.command("zn")
@aircraft_option
@click.option("--design", default="zn", show_default=True, help="Struts, pressures and actuator of the loops under test.")
@click.option("--out", "out_file", type=click.Path(path_type=Path), help="Write the tuned design as TOML here.")
@click.option("--scenario", default="three-point", show_default=True,
              help="Scenario whose model and mass the loops are linearised in (preset or TOML file).")
@with_model_options
def tune_zn_command(aircraft, design, out_file, scenario, **model_kw):
    """Ziegler-Nichols ultimate-gain tuning of the nose and main loops, shown beside the paper's Table 1."""
    from rich.table import Table

    from activegear.config import dumps, load_aircraft, load_design
    from activegear.files import atomic_write_text
    from activegear.tuning.zn import tune_zn

    from activegear.cli._inputs import scenario_from_options

    base = load_design(design)
    tuned, results = tune_zn(load_aircraft(aircraft), base, scenario=scenario_from_options(scenario, **model_kw))
    paper = {"nose": (0.2, 2.5, 0.0076), "main": (0.5, 275.0, 0.0003)}
    table = Table(title="Ziegler-Nichols tuning (ultimate-gain method) beside paper Table 1", title_justify="left")
    for col in ("loop", "Ku [s]", "Tu [s]", "kp", "ki", "kd", "paper kp", "paper ki", "paper kd"):
        table.add_column(col, justify="right")
    for r in results:
        table.add_row(r.gear, f"{r.ku:.4g}", f"{r.tu:.4g}", f"{r.kp:.4g}", f"{r.ki:.4g}", f"{r.kd:.4g}",
                      *(f"{v:g}" for v in paper[r.gear]))
    print_table(table, console=err)
    text = dumps(design=tuned)
    if out_file is not None:
        atomic_write_text(out_file, text)
        err.print(f"wrote {out_file}")
    sys.stdout.write(text)


# ----------------------------------------------------------------------------- config
@config_app.command("show")
@aircraft_option
@click.option("--design", default="passive", show_default=True, help="Design preset or TOML file.")
@click.option("--scenario", default="three-point", show_default=True, help="Scenario preset or TOML file.")
@config_option
def config_show(aircraft, design, scenario, config_file):
    """Print the fully resolved aircraft, design and scenario as TOML: a case file for --config.

    Save it (`activegear config show --design ba2 > case.toml`), edit any field,
    and run it with `activegear simulate --config case.toml`.
    """
    from activegear.cli._inputs import aircraft_from_option, case_from_options, designs_from_options
    from activegear.cli._inputs import scenario_from_options
    from activegear.config import dumps

    case = case_from_options(config_file, aircraft=aircraft, design=[design], scenario=scenario)
    sys.stdout.write(dumps(aircraft=aircraft_from_option(case["aircraft"]),
                           design=designs_from_options(case["design"])[0],
                           scenario=scenario_from_options(case["scenario"])))


@config_app.command("presets")
def config_presets():
    """List the built-in presets."""
    from activegear.config import presets

    for kind in ("aircraft", "design", "scenario"):
        out.print(f"{kind}: {', '.join(presets(kind))}")

app.add_command(reproduce)
app.add_command(certify)
app.add_command(droptest)
app.add_command(calibrate)
app.add_command(sweep)
app.add_command(pareto)
app.add_command(size)
config_app.add_command(paths)

# ----------------------------------------------------------------------------- entry point
def flag_labels(group: click.Group | None = None) -> dict[str, str]:
    """Each option's keyword name as the library names it (``sample_rate``) → its flag (``--sample-rate``).

    The library reports a bad keyword argument by its name
    (:class:`~activegear.errors.Violation` with ``argument=True``); the CLI prints the flag.
    """
    labels: dict[str, str] = {}
    for command in (group or app).commands.values():
        if isinstance(command, click.Group):
            labels.update(flag_labels(command))
            continue
        for param in command.params:
            for opt in getattr(param, "opts", ()):
                if opt.startswith("--"):
                    labels[opt[2:].replace("-", "_")] = opt
    return labels


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; user mistakes print one ``error:`` line, never a traceback (unless ``--debug``)."""
    from activegear.errors import ActiveGearError, ConfigError, OutputError

    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv or os.environ.get("ACTIVEGEAR_DEBUG") == "1"
    argv = [a for a in argv if a != "--debug"]
    try:
        code = app.main(args=argv, prog_name="activegear", standalone_mode=False)
        # click returns (not raises) an Exit's code when standalone_mode is False
        return code if isinstance(code, int) and not isinstance(code, bool) else _exit.OK
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.exceptions.Abort:
        error("interrupted")
        return _exit.INTERRUPTED
    except click.ClickException as exc:
        error(" ".join(exc.format_message().split()))  # one line, also where click lists the choices
        return _exit.USAGE
    except (ConfigError, OutputError) as exc:
        if debug:
            raise
        error(exc.render(flag_labels()))
        return _exit.USAGE
    except ActiveGearError as exc:
        if debug:
            raise
        error(exc.render(flag_labels()))
        return _exit.FAILED
    except KeyboardInterrupt:
        error("interrupted")
        return _exit.INTERRUPTED
    except Exception as exc:  # a bug: say so plainly
        if debug:
            raise
        error(f"internal error: {type(exc).__name__}: {exc} (rerun with --debug for the traceback)")
        return _exit.INTERNAL


def entry() -> None:
    sys.exit(main())
