"""Packaging: ament index lookups as `ros2 run` does them, package.xml, the core boundary."""

from __future__ import annotations

import ast
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from catkin_pkg.package import parse_package

ROOT = Path(__file__).resolve().parents[2]
ROS_PACKAGES = ("sim_world", "swarm_rl")
EXECUTABLES = {"sim_world": ["arena"], "swarm_rl": ["controller", "recorder"]}
"""What users type after `ros2 run <package>`."""
CORES = ("swarm_contracts", "sim_world", "swarm_rl", "swarm_harness")
"""The installed Python packages (contracts, the two cores, the harnesses); rclpy only in ros/."""


@pytest.fixture(autouse=True)
def ament_prefix(monkeypatch: pytest.MonkeyPatch) -> None:
    # The venv is the ament prefix; `ros2 run` finds packages through this variable.
    monkeypatch.setenv("AMENT_PREFIX_PATH", sys.prefix)


@pytest.mark.parametrize("package", [*ROS_PACKAGES, "swarm_msgs"])
def test_package_is_in_the_ament_index(package: str) -> None:
    from ament_index_python.packages import get_package_prefix, get_package_share_directory

    assert Path(get_package_prefix(package)) == Path(sys.prefix)
    share = Path(get_package_share_directory(package))
    assert parse_package(share / "package.xml").package_format == 3


@pytest.mark.parametrize("package", ROS_PACKAGES)
def test_every_shipped_executable_resolves_like_ros2_run(package: str) -> None:
    # ros2 run <pkg> <exe> executes <prefix of pkg>/lib/<pkg>/<exe>.
    from ament_index_python.packages import get_package_prefix

    shipped = sorted(p.name for p in (ROOT / "resource" / "lib" / package).glob("*"))
    assert shipped == EXECUTABLES[package]
    installed = Path(get_package_prefix(package), "lib", package)
    for name in shipped:
        path = installed / name
        assert path.is_file(), f"{package}/{name} is not installed at {path}"
        assert path.stat().st_mode & stat.S_IXUSR, f"{path} is not executable"
        first, rest = path.read_text().split("\n", 1)
        source = (ROOT / "resource" / "lib" / package / name).read_text()
        assert rest == source.split("\n", 1)[1]
        # the installing interpreter, whether or not its venv is active (issue 24)
        assert first == f"#!{sys.executable}", first


@pytest.mark.parametrize("package", ROS_PACKAGES)
def test_each_ros_package_installs_its_own_manifest(package: str) -> None:
    # issue 24: `ros2 pkg xml sim_world --tag name` printed swarm_rl
    from ament_index_python.packages import get_package_share_directory

    installed = parse_package(Path(get_package_share_directory(package)) / "package.xml")
    assert installed.name == package
    assert installed.version == parse_package(ROOT / "package.xml").version


def test_the_activated_venv_finds_the_packages_without_extra_variables() -> None:
    # issue 24: ros2cli failed in the activated venv (AMENT_PREFIX_PATH unset)
    venv = Path(sys.prefix)
    if not (venv / "bin" / "activate").is_file():
        pytest.fail(f"{venv} has no bin/activate: tools/setup.sh makes the venv")
    script = (
        f"source {venv}/bin/activate && python -c 'from ament_index_python.packages import "
        'get_package_prefix as g; print(g("sim_world"), g("swarm_msgs"))\''
    )
    env = {k: v for k, v in os.environ.items() if k not in ("AMENT_PREFIX_PATH", "VIRTUAL_ENV")}
    done = subprocess.run(["bash", "-c", script], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(venv), str(venv)]


def test_package_xml_is_valid_format_3() -> None:
    package = parse_package(ROOT / "package.xml")
    package.validate()
    assert package.package_format == 3
    assert package.get_build_type() == "ament_python"
    interfaces = parse_package(ROOT / "msg_defs" / "package.xml")
    interfaces.validate()
    assert interfaces.get_build_type() == "ament_cmake"
    assert interfaces.name == "swarm_msgs"


def _imported_roots(directory: Path) -> set[str]:
    return set().union(*(_imported_roots_of_file(p) for p in directory.rglob("*.py")))


def test_package_xml_declares_every_ros_package_the_code_imports() -> None:
    from ament_index_python.packages import get_packages_with_prefixes

    ros_packages = set(get_packages_with_prefixes()) - set(ROS_PACKAGES)
    imported = set().union(*(_imported_roots(ROOT / core) for core in CORES)) & ros_packages
    declared = {d.name for d in parse_package(ROOT / "package.xml").exec_depends}
    assert imported <= declared, f"imported but not in package.xml: {imported - declared}"


@pytest.mark.parametrize("core", CORES)
def test_cores_never_import_ros(core: str) -> None:
    # The contracts, the world and robot cores stay free of rclpy and message types;
    # only their ros/ subpackages may import them.
    from ament_index_python.packages import get_packages_with_prefixes

    ros = set(get_packages_with_prefixes()) - set(ROS_PACKAGES)
    paths = list((ROOT / core).rglob("*.py"))
    assert paths, f"{core}/ has no modules"
    for path in paths:
        if "ros" in path.relative_to(ROOT / core).parts[:-1]:
            continue
        found = _imported_roots_of_file(path) & ros
        assert not found, f"{path.relative_to(ROOT)} imports {sorted(found)}"


def _imported_roots_of_file(path: Path) -> set[str]:
    roots: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            roots.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            roots.add(node.module.split(".")[0])
    return roots


def test_core_boundary_check_would_catch_an_import(tmp_path: Path) -> None:
    bad = tmp_path / "core.py"
    bad.write_text("import rclpy\nfrom sensor_msgs.msg import LaserScan\n")
    assert _imported_roots_of_file(bad) == {"rclpy", "sensor_msgs"}


def test_setup_registers_both_ros_packages() -> None:
    markers = Path(sys.prefix, "share", "ament_index", "resource_index", "packages")
    for package in ROS_PACKAGES:
        assert (markers / package).is_file()
        assert (ROOT / "resource" / package).is_file()
    assert os.access(ROOT / "tools" / "setup.sh", os.X_OK)


ROSDEP_KEYS = {
    # rosdep key (ros/rosdistro rosdep/python.yaml) -> the PyPI distribution it installs
    "python3-numpy": "numpy",
    "python3-yaml": "pyyaml",
    "python3-pydantic": "pydantic",
    "python3-matplotlib": "matplotlib",
    "python3-scipy": "scipy",
    "python3-pandas": "pandas",
    "python3-tqdm": "tqdm",
    "python3-rosbags-pip": "rosbags",
    "python3-gymnasium-pip": "gymnasium",
    "python3-pytest": "pytest",
    "python3-pytest-timeout": "pytest-timeout",
    "mcap-ros2-support": "mcap-ros2-support",
}
COMES_WITH = {"pydantic-core": "pydantic"}
"""Distributions imported directly that a declared one always installs."""
COMES_WITH = {"pydantic-core": "pydantic"}
"""Distributions imported directly that a declared one always installs."""


def _distribution_name(name: str) -> str:
    return name.lower().replace("_", "-")


def test_every_third_party_import_comes_from_rosdep_or_requirements_ros() -> None:
    """On a ROS install each distribution the code imports is a rosdep key or a pip line, once."""
    from importlib.metadata import packages_distributions

    package = parse_package(ROOT / "package.xml")
    keys = {d.name for d in (*package.exec_depends, *package.test_depends)}
    unknown = {k for k in keys if k.startswith("python3-") or k == "mcap-ros2-support"}
    assert unknown <= set(ROSDEP_KEYS), (
        f"keys without a known PyPI name: {unknown - set(ROSDEP_KEYS)}"
    )
    from_rosdep = {ROSDEP_KEYS[k] for k in unknown}
    pip_lines = [
        line.split("#")[0].strip()
        for line in (ROOT / "requirements-ros.txt").read_text().splitlines()
    ]
    from_pip = {
        _distribution_name(line.split("=")[0].split(">")[0].split("<")[0])
        for line in pip_lines
        if line
    }
    assert not from_rosdep & from_pip, f"listed twice: {from_rosdep & from_pip}"
    from ament_index_python.packages import get_packages_with_prefixes

    ros_packages = set(get_packages_with_prefixes())
    modules = packages_distributions()
    imported = set().union(*(_imported_roots(ROOT / core) for core in (*CORES, "launch_scripts")))
    needed = set()
    for module in imported - ros_packages - set(sys.stdlib_module_names) - set(CORES):
        for dist in modules.get(module, []):
            name = _distribution_name(dist)
            if not name.startswith("ros-"):
                needed.add(COMES_WITH.get(name, name))
    missing = needed - from_rosdep - from_pip
    assert not missing, (
        f"imported, but neither a rosdep key nor in requirements-ros.txt: {missing}"
    )
    assert {"pymunk", "numba", "pettingzoo"} <= needed, needed  # the check sees the imports
