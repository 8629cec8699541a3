"""``python -m swarm_rl.fixedpoint header [--out PATH] [--codes PATH]``: the C headers."""

from __future__ import annotations

import argparse

from . import header


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m swarm_rl.fixedpoint",
        description="The fixed-point modular learner's C header (decision traces: "
        "python -m swarm_harness.firmware trace).",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    head = sub.add_parser("header", help="write the C tables and codes headers")
    head.add_argument("--out", default=str(header.DEFAULT_PATH), help="default: %(default)s")
    head.add_argument(
        "--codes", default=str(header.CODES_PATH), help="the codes header; default: %(default)s"
    )
    return parser


def main(args: list[str] | None = None) -> int:
    """Run the command line."""
    opts = _parser().parse_args(args)
    for path in header.write(opts.out, opts.codes):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
