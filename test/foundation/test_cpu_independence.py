"""The same bits on every CPU (issue 15): swarm_contracts.fmath and the golden digests.

numpy's exp, log, sin, cos and arctan2 (and BLAS products) take other code
paths on other CPU feature levels. The simulation uses swarm_contracts.fmath
instead; these tests check its accuracy, pin its bits, keep the dispatched
functions out of the simulation's modules, and (slow) run the golden digests
under numpy's dispatch settings and numba's baseline CPU.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from swarm_contracts import fmath

ROOT = Path(__file__).resolve().parents[2]


def _ulps(got: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(got - ref) / np.spacing(np.abs(ref))))


def _reference(function, *args: np.ndarray) -> np.ndarray:
    return np.array([function(*map(float, values)) for values in zip(*args, strict=True)])


def test_accuracy_against_the_c_library() -> None:
    rng = np.random.default_rng(3)
    x = rng.uniform(-700.0, 700.0, 50_000)
    assert _ulps(fmath.exp(x), _reference(math.exp, x)) <= 2.0
    x = np.exp(rng.uniform(-300.0, 300.0, 50_000))
    assert _ulps(fmath.log(x), _reference(math.log, x)) <= 2.0
    x = np.arange(1.0, 20_000.0)  # the UCB1 counts
    assert _ulps(fmath.log(x), _reference(math.log, x)) <= 2.0
    x = rng.uniform(-3e5, 3e5, 50_000)
    sin, cos = fmath.sincos(x)
    assert _ulps(sin, _reference(math.sin, x)) <= 3.0
    assert _ulps(cos, _reference(math.cos, x)) <= 3.0
    y, x = rng.normal(size=(2, 50_000))
    assert _ulps(fmath.atan2(y, x), _reference(math.atan2, y, x)) <= 4.0


def test_log_count_is_log() -> None:
    counts = np.array([[1, 2, 3], [1023, 1024, 70_000]])
    assert np.array_equal(fmath.log_count(counts), fmath.log(counts.astype(float)))
    assert fmath.log_count(np.array([5])).shape == (1,)


def test_special_values() -> None:
    assert fmath.exp(0.0) == 1.0 and fmath.log(1.0) == 0.0
    assert fmath.exp(-800.0) == 0.0 and fmath.exp(800.0) == np.inf
    assert np.isnan(fmath.exp(np.nan)) and np.isnan(fmath.log(-1.0))
    assert fmath.log(0.0) == -np.inf and fmath.log(np.inf) == np.inf
    assert fmath.atan2(0.0, -1.0) == math.pi and fmath.atan2(-0.0, -1.0) == -math.pi
    assert fmath.atan2(1.0, 0.0) == math.pi / 2 and fmath.atan2(-1.0, 0.0) == -math.pi / 2
    assert fmath.atan2(0.0, 0.0) == 0.0
    sin, cos = fmath.sincos(np.array([0.0, math.pi / 2, math.pi, -math.pi / 2]))
    np.testing.assert_allclose(sin, [0.0, 1.0, 0.0, -1.0], atol=1e-15)
    np.testing.assert_allclose(cos, [1.0, 0.0, -1.0, 0.0], atol=1e-15)


def _grid_digest() -> str:
    x = np.linspace(-40.0, 40.0, 200_001)
    h = hashlib.sha256()
    outputs = (
        fmath.exp(x),
        fmath.log(np.abs(x) + 1e-3),
        *fmath.sincos(x * 100.0),
        fmath.atan2(x, x[::-1] + 0.5),
    )
    for out in outputs:
        h.update(np.ascontiguousarray(out).tobytes())
    return h.hexdigest()


def test_bits_pinned() -> None:
    """The bits of 1.2 million results, as computed on an Intel Xeon (AVX-512) in 2026-12.

    A CPU, numpy build or dispatch level that rounds one result otherwise fails here.
    """
    assert _grid_digest() == "51ec00bc18e4235cbae87b3a6739f95eff997a3d0be736599a10b1e3eec28bca"


def test_compiled_sincos_has_the_same_bits() -> None:
    """The world's compiled sincos (a loop over elements) has fmath.sincos's bits."""
    from sim_world.kernels import sincos

    x = np.random.default_rng(5).uniform(-1e5, 1e5, 100_000)
    quarter = np.arange(-64, 65) * (math.pi / 4)  # the quadrant boundaries, and next to them
    near = np.concatenate([quarter, np.nextafter(quarter, np.inf), np.nextafter(quarter, -np.inf)])
    small = np.random.default_rng(6).uniform(-4.0, 4.0, 100_000)  # the headings a tick sees
    x = np.concatenate([x, near, small, [0.0, -0.0, 2.0**19, -(2.0**19), 1e-300, -5e-324]])
    for compiled, plain in zip(sincos(x), fmath.sincos(x), strict=True):
        assert np.array_equal(compiled, plain)


# modules whose arithmetic decides a run (not plots, markers or reports)
_SIMULATION = [
    *sorted((ROOT / "swarm_contracts").glob("*.py")),
    *sorted((ROOT / "sim_world").glob("*.py")),
    *sorted((ROOT / "swarm_rl").glob("*.py")),
    *sorted((ROOT / "swarm_rl" / "learners").glob("*.py")),
    *sorted((ROOT / "swarm_rl" / "fixedpoint").glob("*.py")),
]
_NOT_SIMULATION = {"render.py", "fmath.py", "testing.py"}
_COMPILED = [
    ROOT / "sim_world" / "kernels.py",
    ROOT / "swarm_rl" / "kernels.py",
    ROOT / "swarm_rl" / "fixedpoint" / "kernels.py",
]
"""The numba kernels (the world's and the robot core's): simulation modules too."""
_DISPATCHED = re.compile(
    r"\bnp\.(exp|expm1|log|log1p|log2|log10|sin|cos|tan|arcsin|arccos|arctan|arctan2|hypot"
    r"|sinh|cosh|tanh|power|dot|matmul|einsum|angle)\b"
    r"|\bmath\.(exp|log|sin|cos|tan|atan|atan2|asin|acos|hypot|pow)\b"
    r"| @ "
)


def test_the_compiled_kernels_are_checked() -> None:
    assert all(path in _SIMULATION and path.name not in _NOT_SIMULATION for path in _COMPILED)


def test_compiled_robot_core_scalars_have_fmaths_bits() -> None:
    """swarm_rl.kernels' atan2 and log (one scalar, compiled) are fmath's, to the bit."""
    from swarm_rl import kernels

    rng = np.random.default_rng(7)
    y, x = rng.normal(size=(2, 5000))
    compiled = np.array([kernels.atan2(a, b) for a, b in zip(y, x, strict=True)])
    assert compiled.tobytes() == fmath.atan2(y, x).tobytes()
    counts = np.arange(1.0, 3000.0)
    assert np.array([kernels.log(c) for c in counts]).tobytes() == fmath.log(counts).tobytes()


def test_no_dispatched_math_in_the_simulation() -> None:
    offenders = []
    for path in _SIMULATION:
        if path.name in _NOT_SIMULATION:
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            code = line.split("#", 1)[0]
            if "# exact:" in line:  # e.g. an integer product
                continue
            if (
                _DISPATCHED.search(code)
                and '"""' not in code
                and not code.lstrip().startswith(("-", "*"))
            ):
                offenders.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not offenders, "use swarm_contracts.fmath (CPU-independent) instead:\n" + "\n".join(
        offenders
    )


_SETTINGS = [
    pytest.param({}, id="numpy-all-features"),
    pytest.param({"NPY_DISABLE_CPU_FEATURES": "X86_V4"}, id="numpy-no-avx512"),
    pytest.param({"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4"}, id="numpy-no-avx2"),
    pytest.param({"NUMBA_CPU_NAME": "generic"}, id="numba-generic-cpu"),
]


@pytest.mark.slow
@pytest.mark.parametrize("env", _SETTINGS)
def test_golden_digests_under_every_dispatch_setting(env: dict[str, str], tmp_path: Path) -> None:
    """bench/digest.py --check bench/digest_golden.txt, every case, in a fresh interpreter."""
    environment = {**os.environ, **env, "PYTHONPATH": str(ROOT)}
    if "NUMBA_CPU_NAME" in env:
        environment["NUMBA_CACHE_DIR"] = str(tmp_path / "numba")  # compile for the baseline
    done = subprocess.run(
        [
            sys.executable,
            str(ROOT / "bench" / "digest.py"),
            "--check",
            str(ROOT / "bench" / "digest_golden.txt"),
        ],
        env=environment,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert "digests MATCH" in done.stdout


def test_fixed_point_decisions_pinned() -> None:
    """ucb.arithmetic: fixed (issue 16): a short run's trace, as recorded in 2026-12.

    Integer arithmetic only, so no CPU, numpy build or dispatch level may change a
    bit of it (the tables are computed once with fmath and np.sqrt, both exact).
    """
    from swarm_harness.firmware import trace

    lines = trace.record(
        robots=12, seeds=(2,), ticks=400, overrides={"council.sigma_unit": "step"}
    )
    digest = hashlib.sha256("\n".join(lines).encode()).hexdigest()
    assert digest == "3a71b9782d7ab1a37cb7d0621ed9909eafc95899f21524dc7f89af3406603d08"
