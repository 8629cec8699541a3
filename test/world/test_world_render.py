"""The picture tool, and the world core's independence from ROS."""

from __future__ import annotations

import subprocess
import sys

from sim_world.render import main


def test_render_writes_a_png(tmp_path):
    out = tmp_path / "arena3.png"
    assert main(["--arena", "arena3", "--robots", "6", "--seed", "2", "--ticks", "20",
                 "--out", str(out)]) == 0  # fmt: skip
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 10_000


def test_render_reports_bad_input(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["--arena", "arena7", "--out", str(out)]) == 2
    assert "arenas.arena7: no such arena" in capsys.readouterr().err
    assert main(["--robots", "5000", "--out", str(out)]) == 2
    assert "cannot fit" in capsys.readouterr().err
    assert not out.exists()


def test_world_core_does_not_import_rclpy(source_env):
    code = (
        "import sys, sim_world, sim_world.render, sim_world.world, sim_world.sensing\n"
        "assert 'rclpy' not in sys.modules, 'rclpy imported'\n"
        "assert 'matplotlib' not in sys.modules, 'matplotlib imported eagerly'\n"
    )
    subprocess.run([sys.executable, "-c", code], env=source_env, check=True, timeout=120)
