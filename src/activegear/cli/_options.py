"""Options shared by several commands: the aircraft, and the model with its lift."""

from __future__ import annotations

from pathlib import Path

import click

__all__ = ["MODEL_KEYS", "aircraft_option", "config_option", "model_options", "with_model_options"]


def aircraft_option(f):
    return click.option("--aircraft", default="a320", show_default=True, help="Aircraft preset or TOML file.")(f)


def config_option(f):
    return click.option("--config", "config_file", type=click.Path(path_type=Path),
                        help="One TOML file with the whole case: its [aircraft], [design] and [scenario] tables "
                             "(as `activegear config show` writes); a table left out is the default preset.")(f)


#: --model and the physical model's lift, shared by simulate, optimize and tune
model_options = (
    click.option("--model", type=click.Choice(["paper", "physical"]),
                 help="Override: the paper's linear model or the physical touchdown (gravity, lift decay, "
                      "unilateral tyres, stroke limits, oleo struts)."),
    click.option("--lift-decay-time", type=float,
                 help="Override (physical model): lift falls to --lift-end over this time [s]; inf: lift stays equal to weight."),
    click.option("--lift-end", type=float, help="Override (physical model): lift left after the decay, fraction of the weight."),
    click.option("--lift-start", type=float, help="Override (physical model): lift at touchdown, fraction of the weight."),
    click.option("--forward-speed", type=float,
                 help="Override (physical model): forward ground speed at touchdown [m/s]; the wheels spin up."),
)
MODEL_KEYS = ("model", "lift_decay_time", "lift_end", "lift_start", "forward_speed")


def with_model_options(f):
    for opt in reversed(model_options):
        f = opt(f)
    return f
