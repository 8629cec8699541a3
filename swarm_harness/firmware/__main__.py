"""``python -m swarm_harness.firmware trace --out FILE [...]``: a fixed-mode decision trace."""

from __future__ import annotations

import argparse
import sys

from swarm_rl import encodings as enc

from . import trace


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m swarm_harness.firmware",
        description="Decision traces of in-process runs of the fixed-point modular learner.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    tr = sub.add_parser("trace", help="record a run's decisions in fixed mode")
    tr.add_argument("--out", required=True, help="the trace file to write")
    tr.add_argument("--robots", type=int, default=36, help="robots per world (%(default)s)")
    tr.add_argument("--seeds", type=int, nargs="+", default=[0, 1], help="one world each")
    tr.add_argument("--ticks", type=int, default=3000, help="control ticks (%(default)s)")
    tr.add_argument("--learning-ticks", type=int, default=None, help="default: 80%% of ticks")
    tr.add_argument("--arena", default="arena1", help="(%(default)s)")
    tr.add_argument("--clear-vote", choices=enc.CLEAR_VOTE.names, default="sector")
    tr.add_argument("--sigma-unit", choices=enc.SIGMA_UNIT.names, default="deg")
    tr.add_argument("--bonus-scale", choices=enc.BONUS_SCALE.names, default="std")
    tr.add_argument("--reward", choices=enc.REWARD.names, default="delta")
    tr.add_argument("--credit", choices=enc.CREDIT.names, default="vote")
    tr.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(args: list[str] | None = None) -> int:
    """Run the command line."""
    opts = _parser().parse_args(args)
    overrides = {
        "council.clear_vote": opts.clear_vote,
        "council.sigma_unit": opts.sigma_unit,
        "ucb.bonus_scale": opts.bonus_scale,
        "reward.kind": opts.reward,
        "council.credit": opts.credit,
    }
    lines = trace.record(
        robots=opts.robots,
        seeds=opts.seeds,
        ticks=opts.ticks,
        learning_ticks=opts.learning_ticks,
        overrides=overrides,
        arena=opts.arena,
        progress=not opts.quiet,
    )
    trace.write(opts.out, lines)
    decisions = sum(line.startswith("D ") for line in lines)
    updates = sum(line.startswith("L ") for line in lines)
    print(f"wrote {opts.out}: {decisions} decisions, {updates} updates", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
