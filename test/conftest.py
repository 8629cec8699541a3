"""Shared test set-up.

Tests marked `argos` need the argos backend's compiled extension: where it is
not built (CI: no ARGoS source) they are skipped, with the reason printed.

Tests marked `ros` start DDS participants. DDS must never reach the machine's
network interfaces, so they run only inside a private network namespace that
holds nothing but loopback (tools/test.sh starts pytest in one). Outside one,
they fail at once with a message saying how to run them, rather than leak.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def network_isolated() -> bool:
    """True when the only network interface in this namespace is loopback."""
    # /proc/net follows the reading process's network namespace (/sys/class/net
    # shows the namespace that mounted sysfs, usually the host's).
    with open("/proc/self/net/dev") as table:
        names = [line.split(":")[0].strip() for line in table.readlines()[2:]]
    return names == ["lo"]


def pytest_runtest_setup(item: pytest.Item) -> None:
    if item.get_closest_marker("argos"):
        from sim_world.argos import native

        if not native.available():
            pytest.skip(
                f"needs the ARGoS extension, not built in {native.prefix()} (tools/argos.sh)"
            )
    if item.get_closest_marker("ros") and not network_isolated():
        pytest.fail(
            "this test starts DDS participants and must run in a network namespace "
            "holding only loopback: run it through tools/test.sh "
            "(or: unshare -n sh -c 'ip link set lo up && pytest ...')",
            pytrace=False,
        )


@pytest.fixture
def source_env() -> dict[str, str]:
    """Environment for child processes: this checkout's sources first on the path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    env.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    return env


# Modules under test/support/ (message samples, child-process scripts) are
# imported by the tests as top-level modules.
sys.path.insert(0, str(ROOT / "test" / "support"))


@pytest.fixture
def ros_args(request):
    """rclpy initialised with `--ros-args` and the test's parameters (indirect
    parametrisation: ``@pytest.mark.parametrize("ros_args", [[...]], indirect=True)``)."""
    import rclpy

    rclpy.init(args=["node", "--ros-args", *request.param])
    yield
    rclpy.shutdown()
