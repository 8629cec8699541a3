"""Inspect a recorded run: ``python -m swarm_harness.bag {summary,plots,render} RUN_DIR``.

RUN_DIR is a run directory written by ``launch_scripts.swarm`` (holding
``bag/``) or a rosbag2 bag directory itself. No ROS installation is needed.

  summary RUN [--json]          topics, counts, duration, pucks, stages per robot
  plots RUN --out DIR           pucks.png, stages.png, votes.png
  render RUN --out FILE         contact sheet (.png) or animation (.gif)
  recover BAG --out NEW_BAG     rebuild a readable bag from a truncated MCAP file
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from swarm_harness.bag.reader import BagError, read_run


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m swarm_harness.bag",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=__doc__.split("\n\n", 2)[2],
    )
    commands = parser.add_subparsers(dest="command", required=True)
    summary = commands.add_parser("summary", help="print the run's summary")
    summary.add_argument("run", type=Path)
    summary.add_argument("--json", action="store_true", help="print JSON instead of text")
    plots = commands.add_parser("plots", help="write the figures")
    plots.add_argument("run", type=Path)
    plots.add_argument("--out", type=Path, required=True, help="directory for the PNGs")
    render = commands.add_parser("render", help="draw the trajectories")
    render.add_argument("run", type=Path)
    render.add_argument("--out", type=Path, required=True, help=".png sheet or .gif animation")
    render.add_argument("--panels", type=int, default=12, help="contact sheet panels (12)")
    render.add_argument("--step", type=float, default=1.0, help="GIF: simulated s per frame")
    for sub in (summary, plots, render):
        sub.add_argument("--progress", action="store_true", help="show a progress bar")
    recover = commands.add_parser("recover", help="rebuild a bag from a truncated MCAP file")
    recover.add_argument("run", type=Path, help="the damaged bag directory or .mcap file")
    recover.add_argument("--out", type=Path, required=True, help="the new bag (must not exist)")
    return parser


def _recover(options: argparse.Namespace) -> int:
    from swarm_harness.bag.recover import recover

    try:
        result = recover(options.run, options.out)
    except BagError as error:
        print(f"swarm_harness.bag: {error}", file=sys.stderr)
        return 2
    state = "complete" if result.complete else "cut off (no footer)"
    kept = ", ".join(f"{topic} {n}" for topic, n in sorted(result.messages.items()))
    print(f"{result.out}: {sum(result.messages.values())} messages kept from a {state} file")
    print(f"  {kept or 'no messages'}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code (2 for a bag that cannot be read)."""
    parser = _parser()
    options = parser.parse_args(argv)
    if options.command == "recover":
        return _recover(options)
    if options.command == "render" and options.out.suffix.lower() not in (".png", ".gif"):
        parser.error(f"render --out {options.out}: a .png sheet or a .gif animation")
    try:
        _make_room(options)  # before the bag is read: a typo'd --out costs nothing
        run = read_run(options.run, progress=options.progress)
        return _command(options, run)
    except BagError as error:
        print(f"swarm_harness.bag: {error}", file=sys.stderr)
        return 2


def _make_room(options: argparse.Namespace) -> None:
    """Create the output's directory (plots: --out itself); BagError when it cannot be."""
    where = getattr(options, "out", None)
    if where is None:
        return
    where = where if options.command == "plots" else where.parent
    try:
        where.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise BagError(f"--out {options.out}: cannot create {where}: {error.strerror}") from None


def _command(options: argparse.Namespace, run) -> int:
    """Run `summary`, `plots` or `render` on the bag read."""
    if options.command == "summary":
        from swarm_harness.bag.summary import format_summary, summary

        figures = summary(run)
        print(
            json.dumps(figures, indent=1, default=str) if options.json else format_summary(figures)
        )
    elif options.command == "plots":
        from swarm_harness.bag.plots import all_plots

        for path in all_plots(run, options.out):
            print(path)
    else:
        from swarm_harness.bag import render

        if options.out.suffix.lower() == ".gif":
            print(render.animation(run, options.out, step=options.step))
        else:
            print(render.contact_sheet(run, options.out, panels=options.panels))
    return 0


if __name__ == "__main__":
    sys.exit(main())
