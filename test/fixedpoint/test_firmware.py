"""The C learner of firmware/ decides as the Python fixed mode, bit for bit (issue 16).

Traces come from `swarm_harness.firmware.trace` (real runs of the batched fixed
mode; their D records carry its action and votes). The host build, the same
build under UBSan + ASan and the ATmega328P build under simavr replay them;
every stage's action and votes must be identical. A missing toolchain
(gcc-avr, avr-libc, simavr, libsimavr-dev: tools/setup.sh) fails these tests
with the missing package named; it never skips them.
"""

from __future__ import annotations

import re
import subprocess

import pytest

from swarm_harness.firmware import build as firmware
from swarm_harness.firmware import trace


@pytest.fixture(scope="module")
def build_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("firmware-build")


@pytest.fixture(scope="module")
def small_trace(tmp_path_factory):
    path = tmp_path_factory.mktemp("traces") / "small.txt"
    records = trace.record(robots=6, seeds=(0, 1), ticks=400, learning_ticks=300)
    return trace.write(path, records)


def _first_difference(got, want) -> str:
    for k, (g, w) in enumerate(zip(got, want, strict=False)):
        if g != w:
            return f"D record {k}: C {g}, Python {w}"
    return f"{len(got)} decisions from C, {len(want)} in the trace"


def test_the_host_build_decides_as_the_trace(build_dir, small_trace):
    want = firmware.expected(small_trace)
    assert len(want) > 100
    got = firmware.run_host(small_trace, build_dir)
    assert got == want, _first_difference(got, want)


@pytest.mark.parametrize(
    "readings",
    [
        {
            "council.clear_vote": "heading",
            "council.sigma_unit": "step",
            "ucb.bonus_scale": "range",
            "reward.kind": "omega",
            "council.credit": "executed",
        },
        {"council.sigma_unit": "step", "reward.kind": "ei"},
    ],
    ids=["heading-step-range-omega-executed", "sector-step-std-ei-vote"],
)
def test_the_host_build_decides_as_the_trace_in_other_readings(build_dir, tmp_path, readings):
    records = trace.record(robots=6, seeds=(2,), ticks=400, learning_ticks=300, overrides=readings)
    path = trace.write(tmp_path / "t.txt", records)
    want = firmware.expected(path)
    got = firmware.run_host(path, build_dir)
    assert got == want, _first_difference(got, want)


def test_the_host_build_is_clean_under_ubsan_and_asan(build_dir, small_trace):
    # run_host raises on a non-zero exit or any sanitizer report on stderr
    got = firmware.run_host(small_trace, build_dir, sanitized=True)
    assert got == firmware.expected(small_trace)


def test_the_arithmetic_helpers_meet_their_definitions(build_dir):
    firmware.build(("unit",), build_dir)  # make unit runs build/test_helpers; fails on a miss


def test_a_missing_toolchain_is_an_error_naming_the_packages(monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(firmware.FirmwareError, match="gcc-avr avr-libc"):
        firmware.require_toolchain(avr=True)


def test_the_avr_build_decides_as_the_host_on_a_short_trace(build_dir, small_trace):
    run = firmware.run_avr(small_trace, build_dir)
    want = firmware.expected(small_trace)
    assert run.decisions == want, _first_difference(run.decisions, want)
    # Timer1 agrees with the simulator's cycle counter, up to one overflow interrupt
    assert run.marker_mismatch <= 64
    assert 0 < run.stack_peak < run.ram_free


SLOW_READINGS = {
    "sector": {"council.clear_vote": "sector"},  # the defaults
    "heading": {
        "council.clear_vote": "heading",
        "council.sigma_unit": "step",
        "ucb.bonus_scale": "range",
    },
}


def test_the_avr_build_links_no_floating_point_and_no_heap(build_dir):
    out = firmware.build(("avr",), build_dir)
    symbols = subprocess.run(
        ["avr-nm", str(out / "firmware.elf")], capture_output=True, text=True, check=True
    ).stdout
    assert re.search(r"__\w+[sd]f\d?\b|__fix|__float|malloc", symbols) is None, symbols
    size = firmware.avr_size(build_dir)
    assert size["sram"] + 256 <= 1280  # static SRAM leaves room for the measured stack


@pytest.mark.slow
@pytest.mark.parametrize("clear_vote", sorted(SLOW_READINGS))
def test_ten_thousand_stages_of_36_robots_are_identical_on_python_host_and_avr(
    build_dir, tmp_path, clear_vote
):
    readings = SLOW_READINGS[clear_vote]
    records = trace.record(robots=36, seeds=(0, 1), ticks=3000, overrides=readings)
    path = trace.write(tmp_path / f"{clear_vote}.txt", records)
    want = firmware.expected(path)
    assert len(want) >= 10_000
    host = firmware.run_host(path, build_dir)
    assert host == want, _first_difference(host, want)
    avr = firmware.run_avr(path, build_dir)
    assert avr.decisions == want, _first_difference(avr.decisions, want)
    assert len(avr.learn_cycles) == sum(r.startswith("L ") for r in records)
