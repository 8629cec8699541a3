"""Every script under bench/ still runs (issue 26): each at its smallest size, as a user runs it.

A benchmark that no longer imports is found here, not by its next user: each
case runs the script as a user would (a child process, this checkout first on
the path), then checks its exit status, the two lines every figure carries
(`bench/machine_info.describe`: the command line and the machine) and one of
its figures. The sizes are the smallest that still print every part; the
figures themselves are not judged (speed is measured by the benchmarks, never
asserted by a test). `machine_info.py` is the helper that prints those lines and
`ros_echo.py` the echo nodes `bench_ros.py` starts; both run through the others.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "bench"
HELPERS = {"machine_info.py", "ros_echo.py"}
"""Modules of bench/ that are no script of their own (see the module docstring)."""

CASES: dict[str, tuple[list[str], str]] = {
    "bench_world.py": (
        ["--ticks", "20", "--batch-ticks", "5", "--repeats", "1"],
        r"^\s+20\s+36\s+5\s+[\d,]+",
    ),
    "bench_robot.py": (["--ticks", "30", "--worlds", "2"], r"fixed / float = \d\.\d+"),
    "bench_sweep.py": (
        ["--minutes", "0.1", "--worlds", "1", "--counts", "4"],
        r"modular\s+[\d,]+ robot-steps/s per core",
    ),
    "bench_firmware.py": (["--trace", "{trace}"], r"decision, all\s+n=\s*\d+\s+worst"),
    "forage_times.py": (
        ["--robots", "4", "--seeds", "1", "--minutes", "0.1"],
        r"arena1\s+4 robots, random.*pucks per world",
    ),
    "oracle_council.py": (
        ["--robots", "4", "--seeds", "1", "--warmup-minutes", "0.1", "--minutes", "0.1"],
        r"modular_oracle [\d.]+",
    ),
    "overlaps.py": (["--robots", "4", "--ticks", "20"], r"worst overlap: robots [\d.]+ mm"),
    "digest.py": (["--ticks", "5", "--quick"], r"^modular-a1-single 5 [0-9a-f]{64}"),
    "bench_ros.py": (
        ["--robots", "4", "--duration", "2", "--layouts", "hosted", "--repeat", "1"],
        r"^N=\s+4 hosted swarm\s+[\d.]+ ticks/s",
    ),
    "bench_standard.py": (
        ["--robots", "4", "--duration", "2", "--repeat", "1"],
        r"^N=\s+4 hosted: standard on\s+[\d.]+ ticks/s",
    ),
}
"""Script -> (its smallest arguments, a regular expression one of its figures matches)."""

ROS = {"bench_ros.py", "bench_standard.py"}
"""The scripts that start DDS participants (run in the private network namespace)."""


def test_every_bench_script_has_a_case() -> None:
    scripts = {p.name for p in BENCH.glob("*.py")} - HELPERS
    assert scripts == set(CASES), f"bench scripts without a smoke case: {scripts - set(CASES)}"


@pytest.fixture(scope="module")
def trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small fixed-mode trace for bench_firmware (its default records 36 robots x 3000 ticks)."""
    from swarm_harness.firmware import trace as traces

    path = tmp_path_factory.mktemp("bench") / "trace.txt"
    lines = traces.record(robots=4, seeds=[0], ticks=100, progress=False)
    traces.write(path, lines)
    return path


def _params() -> list:
    return [
        pytest.param(name, marks=[pytest.mark.ros] if name in ROS else [], id=name)
        for name in sorted(CASES)
    ]


@pytest.mark.parametrize("script", _params())
def test_the_script_runs_and_prints_its_figures_and_machine(
    script: str, source_env: dict[str, str], request: pytest.FixtureRequest
) -> None:
    args, figure = CASES[script]
    if "{trace}" in args:
        args = [str(request.getfixturevalue("trace")) if a == "{trace}" else a for a in args]
    done = subprocess.run(
        [sys.executable, str(BENCH / script), *args],
        cwd=ROOT, env=source_env, capture_output=True, text=True, timeout=400,
    )  # fmt: skip
    out = done.stdout
    assert done.returncode == 0, f"{script} exited {done.returncode}:\n{done.stderr[-3000:]}"
    assert re.search(rf"^command: python \S*{re.escape(script)}", out, re.M), out[:2000]
    assert re.search(r"^machine: .+, \d+ cores; Python .*load average", out, re.M), out[:2000]
    assert re.search(figure, out, re.M), f"no figure like {figure!r} in:\n{out[-3000:]}"
