"""``python -m swarm_rl.fixedpoint header [--out PATH]``: the C tables header."""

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
    head = sub.add_parser("header", help="write the C tables header")
    head.add_argument("--out", default=str(header.DEFAULT_PATH), help="default: %(default)s")
    return parser


def main(args: list[str] | None = None) -> int:
    """Run the command line."""
    opts = _parser().parse_args(args)
    print(f"wrote {header.write(opts.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
