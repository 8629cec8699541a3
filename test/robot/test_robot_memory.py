"""Memory accounting (`python -m swarm_rl.memory`); that it follows each method's real tables:
test_robot_methods_conformance.py."""

from __future__ import annotations

import subprocess
import sys

from swarm_rl import memory, registry
from swarm_rl.robot import ArenaGeometry

GEOMETRY = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])


def by_key() -> dict[tuple[str, str], memory.MemoryRow]:
    return {(r.method, r.state): r for r in memory.rows()}


def test_state_counts_are_the_papers():
    rows = by_key()
    assert rows["modular", "binary"].states == 16
    assert rows["modular", "extended"].states == 72
    assert rows["r_learning", "binary"].states == 256
    assert rows["q_learning_ct", "extended"].states == 43_046_721
    assert not rows["r_learning", "extended"].implemented


def _memory_cli(env: dict[str, str]) -> str:
    """What ``python -m swarm_rl.memory`` prints."""
    return subprocess.run(
        [sys.executable, "-m", "swarm_rl.memory"], capture_output=True, text=True, env=env,
        check=True,
    ).stdout  # fmt: skip


def test_cli_prints_every_method_and_table_1(source_env):
    out = _memory_cli(source_env)
    for name in registry.names():
        assert name in out
    for robot in memory.TABLE_1_RAM:
        assert robot in out
    assert "43,046,721" in out and "128.0 KB" in out


def test_table_1_ram_and_flash_are_separate_and_the_kilobot_has_2_kb_of_ram():
    assert memory.TABLE_1_RAM["Kilobot"] == 2 * 1024  # Table 1's 32 KB is its flash
    assert memory.TABLE_1_FLASH["Kilobot"] == 32 * 1024
    assert set(memory.TABLE_1_FLASH) == set(memory.TABLE_1_RAM)


def test_the_measured_avr_figures_are_printed_beside_the_estimates(source_env):
    measured = memory.measured_avr()
    assert measured is not None, "firmware/measured.json: python bench/bench_firmware.py --write"
    assert measured["sram_plus_stack_bytes"] <= memory.TABLE_1_RAM["Kilobot"]
    assert measured["flash_bytes"] <= memory.TABLE_1_FLASH["Kilobot"]
    out = _memory_cli(source_env)
    assert "Measured: modular binary/fixed in C" in out
    assert f"= {measured['sram_plus_stack_bytes']:,d} B" in out
    assert f"flash: {measured['flash_bytes']:,d} B" in out
    assert "\nRAM " in out and "\nflash " in out


def test_without_measured_figures_the_report_says_how_to_get_them(tmp_path):
    assert memory.measured_avr(tmp_path / "absent.json") is None
    assert "bench_firmware.py --write" in "\n".join(memory.measured_report(None))
