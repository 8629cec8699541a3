"""Command line: ``python -m swarm_harness.experiments {run,plots,report,estimate} ...``.

    run EXPERIMENT.yaml --out DIR [--workers N | --scheduler tcp://HOST:8786]
        [--reading NAME ...] [--allow-mixed-versions]
        [--sweep.seeds.count 3 --protocol.learning_hours 2 ...]
    plots DIR [--figures DIR] [--reading NAME ...]
    report DIR [--figures DIR] [--output docs/reproduction.md] [--reading NAME ...]
        [--probe DIR ...] [--beyond DIR ...] [--notes docs/claim_causes.yaml]
    estimate EXPERIMENT.yaml --rate ROBOT_STEPS_PER_S_PER_CORE [--cores N]

Every setting of the experiment's `sweep`, `protocol` and `execution`
sections can be overridden with a flag of its dotted name (generated from
the schema). `run` resumes: the runs already in DIR are skipped; it refuses
a DIR whose rows were made by another code version unless
--allow-mixed-versions. Every command works per reading (`--reading`,
default all the experiment's readings).
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import sys
from pathlib import Path

from swarm_contracts.configio import (
    ConfigError,
    add_arguments,
    from_mapping,
    overrides_from_arguments,
    with_overrides,
)
from swarm_harness.experiments.schema import Experiment, load_experiment
from swarm_harness.experiments.store import ResultStore
from swarm_harness.experiments.sweep import expand

__all__ = ["main"]

OVERRIDABLE = ("sweep", "protocol", "execution")


def _experiment_with_flags(argv: list[str], make_parser) -> tuple:
    # Two passes: the experiment file decides which flags exist (and their
    # defaults), so the first pass must not act on --help.
    first, _ = make_parser(add_help=False).parse_known_args(argv)
    parser = make_parser(add_help=True)
    if first.experiment is None:
        parser.parse_args(argv)  # prints the help or the usage error
        raise SystemExit(2)
    experiment = load_experiment(first.experiment)
    for section in OVERRIDABLE:
        add_arguments(parser, getattr(experiment, section), prefix=f"{section}.")
    args = parser.parse_args(argv)
    overrides = overrides_from_arguments(args)
    if overrides:
        experiment = with_overrides(experiment, overrides, "command line")
    return args, experiment


def _run_parser(add_help: bool) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="swarm_harness.experiments run", description="Run a sweep.", add_help=add_help
    )
    parser.add_argument("experiment", nargs="?", help="experiment file (YAML)")
    parser.add_argument("--out", required=add_help, help="results directory (resumed)")
    parser.add_argument("--workers", type=int, default=None, help="processes (default: cores)")
    parser.add_argument("--scheduler", default=None, help="Dask scheduler address")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument(
        "--reading", action="append", default=None, metavar="NAME",
        help="run only this reading's runs (repeatable; default: every reading)",
    )  # fmt: skip
    parser.add_argument(
        "--allow-mixed-versions", action="store_true",
        help="add to a store whose rows were made by another code version",
    )  # fmt: skip
    return parser


def _run(argv: list[str]) -> int:
    args, experiment = _experiment_with_flags(argv, _run_parser)
    from swarm_harness.experiments.runner import run_sweep

    summary = run_sweep(
        experiment,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        show_progress=not args.no_progress,
        readings=args.reading,
        allow_mixed_versions=args.allow_mixed_versions,
    )
    rate = summary.robot_steps / summary.wall_seconds if summary.wall_seconds > 0 else 0.0
    print(
        f"{experiment.name}: {summary.runs} runs; {summary.skipped} already done (skipped), "
        f"{summary.ran} run now in {summary.wall_seconds:.1f} s "
        f"({summary.robot_steps:,} robot-steps, {rate:,.0f} robot-steps/s); results in "
        f"{Path(args.out) / 'results.parquet'}"
    )
    return 0


def _stored(directory: str) -> Experiment:
    path = Path(directory) / "experiment.json"
    if not path.is_file():
        raise ConfigError(f"{path}: not found; is {directory} a results directory?")
    return from_mapping(Experiment, json.loads(path.read_text()), str(path))


def _plots(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(
        prog="swarm_harness.experiments plots", description="Figures."
    )
    parser.add_argument("results", help="results directory")
    parser.add_argument("--figures", default=None, help="output directory (default: DIR/figures)")
    parser.add_argument(
        "--reading", action="append", default=None, metavar="NAME",
        help="only this reading's figures (repeatable; default: every reading)",
    )  # fmt: skip
    args = parser.parse_args(argv)
    from swarm_harness.experiments.analysis import index_rows
    from swarm_harness.experiments.plots import plot_all

    experiment = _stored(args.results)
    rows = index_rows(ResultStore(args.results).rows())
    out = Path(args.figures or Path(args.results) / "figures")
    written = plot_all(experiment, rows, out, args.reading)
    print(f"{len(written)} figures in {out}")
    return 0


def _report(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(
        prog="swarm_harness.experiments report", description="Report."
    )
    parser.add_argument("results", help="results directory")
    parser.add_argument("--figures", default=None, help="figures directory (default: DIR/figures)")
    parser.add_argument("--output", default=None, help="markdown file (default: DIR/report.md)")
    parser.add_argument("--command", default=None, help="the command that made the results")
    parser.add_argument(
        "--probe", action="append", default=[], help="results directory of a learning-curve "
        "probe whose curves the report shows too (repeatable)",
    )  # fmt: skip
    parser.add_argument(
        "--reading", action="append", default=None, metavar="NAME",
        help="report only this reading (repeatable; default: every reading, the first in full)",
    )  # fmt: skip
    parser.add_argument(
        "--beyond", action="append", default=[], metavar="DIR", help="results directory of "
        "an experiment of readings beyond the paper, shown in a section of its own "
        "(repeatable; its figures in DIR/figures)",
    )  # fmt: skip
    parser.add_argument(
        "--notes", default=None, metavar="YAML", help="the measured cause of claims that "
        "disagree: a YAML file mapping a claim's number to markdown, shown beside the claim",
    )  # fmt: skip
    args = parser.parse_args(argv)
    from swarm_harness.experiments.analysis import index_rows
    from swarm_harness.experiments.report import load_notes, render_report

    notes = load_notes(args.notes) if args.notes else {}

    experiment = _stored(args.results)
    rows = index_rows(ResultStore(args.results).rows())
    output = Path(args.output or Path(args.results) / "report.md")
    figures = Path(args.figures or Path(args.results) / "figures")
    command = args.command or (
        f"python -m swarm_harness.experiments run {shlex.quote(args.results)}/experiment.json"
    )
    probes = [(_stored(d), index_rows(ResultStore(d).rows())) for d in args.probe]
    beyond = [
        (_stored(d), index_rows(ResultStore(d).rows()),
         os.path.relpath(Path(d) / "figures", output.parent))
        for d in args.beyond
    ]  # fmt: skip
    text = render_report(
        experiment, rows, figures, output, command, probes, args.reading, notes=notes,
        existing_figures_only=True, beyond=beyond,
    )  # fmt: skip
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(text)
    print(f"report: {output} ({len(rows)} runs)")
    return 0


def _estimate_parser(add_help: bool) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="swarm_harness.experiments estimate",
        description="Cost of a sweep at a given speed.",
        add_help=add_help,
    )
    parser.add_argument("experiment", nargs="?", help="experiment file (YAML)")
    parser.add_argument("--rate", type=float, required=add_help, help="robot-steps/s per core")
    parser.add_argument("--cores", type=int, default=os.cpu_count() or 1, help="cores")
    return parser


def _estimate(argv: list[str]) -> int:
    args, experiment = _experiment_with_flags(argv, _estimate_parser)
    runs = expand(experiment)
    steps = sum(run.robot_steps for run in runs)
    hours = steps / (args.rate * args.cores) / 3600.0
    learning = sum(run.learns for run in runs)
    print(
        f"{experiment.name}: {len(runs)} runs ({learning} learning), {steps:,} robot-steps; "
        f"at {args.rate:,.0f} robot-steps/s per core on {args.cores} cores: {hours:,.2f} h"
    )
    return 0


COMMANDS = {"run": _run, "plots": _plots, "report": _report, "estimate": _estimate}


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in COMMANDS:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        return COMMANDS[argv[0]](argv[1:])
    except ConfigError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
