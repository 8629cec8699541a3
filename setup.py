"""Installs the two ROS 2 Python packages of this project, `sim_world` and `swarm_rl`.

With them go two plain Python packages, no ROS packages of their own (no ament
index marker, no executables): `swarm_contracts`, which both depend on (the
contracts between the world and the robots, issue 14), and `swarm_harness`,
which composes the world and the robots in one process (experiments, the
Farama environments, the bag tools, the firmware traces; issue 26).

One distribution holds both, since the experiments need the world and the robot
in one process. Each package gets what `ros2 run` and `ros2 pkg` look for: an
ament index marker in share/ament_index/resource_index/packages/, its
package.xml in share/<pkg>/, and its executables in lib/<pkg>/ (shipped as
data files, because pip ignores setup.cfg's install_scripts).
"""

import sys
from pathlib import Path

from setuptools import find_packages, setup
from setuptools.command.install import install

ROS_PACKAGES = ("sim_world", "swarm_rl")
HERE = Path(__file__).parent
MANIFESTS = {"swarm_rl": "package.xml", "sim_world": "resource/manifests/sim_world/package.xml"}
"""Each ROS package's own manifest, installed as share/<pkg>/package.xml."""
SHEBANG = b"#!/usr/bin/env python3\n"


def _files(pattern: str) -> list[str]:
    return sorted(str(p.relative_to(HERE)) for p in HERE.glob(pattern) if p.is_file())


def _data_files() -> list[tuple[str, list[str]]]:
    files = [
        ("share/ament_index/resource_index/packages", [f"resource/{p}" for p in ROS_PACKAGES])
    ]
    for pkg in ROS_PACKAGES:
        files.append((f"share/{pkg}", [MANIFESTS[pkg]]))
        files.append((f"lib/{pkg}", _files(f"resource/lib/{pkg}/*")))
    files.append(("share/swarm_rl/config", _files("config/*.yaml")))
    files.append(("share/swarm_rl/launch", _files("launch_scripts/*.launch.py")))
    files.append(("share/swarm_rl/viz", _files("viz/*")))
    return [(dest, srcs) for dest, srcs in files if srcs]


class InstallWithInterpreter(install):
    """Also points the installed executables' ``#!`` line at the installing interpreter.

    They are data files (pip ignores install_scripts), so nothing else rewrites
    ``#!/usr/bin/env python3``, which picks whatever python3 is first on PATH:
    outside an activated venv, the system's, which has no rclpy (issue 24). pip
    rewrites its own console scripts the same way.
    """

    def run(self) -> None:
        super().run()
        for pkg in ROS_PACKAGES:
            for path in Path(self.install_data, "lib", pkg).glob("*"):
                text = path.read_bytes()
                if text.startswith(SHEBANG):
                    path.write_bytes(f"#!{sys.executable}\n".encode() + text[len(SHEBANG) :])


setup(
    name="swarm_rl",
    cmdclass={"install": InstallWithInterpreter},
    version="0.1.0",
    description="Modular reinforcement learning for cooperative robot swarms (ROS 2)",
    license="Apache-2.0",
    python_requires=">=3.10",
    packages=find_packages(
        include=[
            "swarm_contracts",
            "swarm_contracts.*",
            "sim_world",
            "sim_world.*",
            "swarm_rl",
            "swarm_rl.*",
            "swarm_harness",
            "swarm_harness.*",
        ]
    ),
    package_data={
        pkg: ["py.typed"] for pkg in ("swarm_contracts", "sim_world", "swarm_rl", "swarm_harness")
    },
    data_files=_data_files(),
    install_requires=["numpy", "pyyaml", "pymunk", "pydantic"],
    zip_safe=True,
    maintainer="swarm_rl maintainers",
    maintainer_email="maintainers@swarm-rl.example.org",
    tests_require=["pytest"],
)
