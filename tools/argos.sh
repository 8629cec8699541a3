#!/usr/bin/env bash
# Build the argos world backend's extension (sim_world/argos/native/) against an
# ARGoS3 + Krembot install, so that world.backend: argos runs:
#
#   bash tools/argos.sh [--prefix DIR] [--jobs N]
#
# DIR (default: .argos/ at the checkout's root, ignored by git) must hold the
# Krembot fork of ARGoS3 (github:yiftachn/krembot_sim_fork) built and
# installed with its Krembot library: lib/argos3/, lib/Krembot/,
# include/argos3/, include/Krembot/. This script does not build ARGoS itself
# (no recipe for third-party code lives in this repository); the facts needed
# to build it are in ../shared/ARGOS-NOTES.md. It installs what the extension
# needs (cmake, g++, make, pkg-config with apt-get when missing; pybind11
# 3.1.0 from PyPI into DIR/pybind11, since Debian's 2.10 predates numpy 2 and
# builds 1-D arrays with a zero stride), builds the extension into DIR/build-ext and installs it as
# DIR/python/_native*.so, where sim_world/argos/native.py finds it (another
# prefix: set SWARM_ARGOS_PREFIX=DIR when running). Safe to re-run.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
prefix=$root/.argos
jobs=2
venv=${SWARM_VENV:-$root/.venv}
say() { printf '[argos] %s\n' "$*"; }
die() { printf '[argos] %s\n' "$*" >&2; exit 1; }

while [ $# -gt 0 ]; do
    case $1 in
        --prefix) prefix=${2:?--prefix needs a directory}; shift 2 ;;
        --jobs) jobs=${2:?--jobs needs a number}; shift 2 ;;
        -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
        *) die "unknown argument $1 (known: --prefix DIR, --jobs N)" ;;
    esac
done
prefix=$(realpath -m "$prefix")

for need in lib/argos3/libargos3core_simulator.so lib/Krembot/libKrembot.so \
            include/argos3/core/simulator/simulator.h include/Krembot/controller/krembot_controller.h; do
    [ -e "$prefix/$need" ] ||
        die "$prefix has no $need: install the Krembot fork of ARGoS3 there first (../shared/ARGOS-NOTES.md)"
done

# ---- tools the extension's build needs -----------------------------------------
missing=()
for tool in cmake make g++ pkg-config; do
    command -v "$tool" >/dev/null || missing+=("$tool")
done
if [ ${#missing[@]} -gt 0 ]; then
    packages=()
    for m in "${missing[@]}"; do
        case $m in g++) packages+=(g++) ;; *) packages+=("$m") ;; esac
    done
    say "installing ${packages[*]} with apt-get"
    sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${packages[@]}" >/dev/null
fi

python=$venv/bin/python
[ -x "$python" ] || python=$(command -v python3)
[ -n "$python" ] || die "no Python found (run tools/setup.sh first)"

pybind11_dir=$prefix/pybind11/pybind11/share/cmake/pybind11
if [ ! -e "$pybind11_dir/pybind11Config.cmake" ]; then
    say "installing pybind11 3.1.0 from PyPI into $prefix/pybind11"
    "$python" -m pip install -q --target "$prefix/pybind11" pybind11==3.1.0
fi

# ---- the extension -------------------------------------------------------------
build=$prefix/build-ext
mkdir -p "$build"
say "configuring against $prefix (Python: $python)"
cmake -S "$root/sim_world/argos/native" -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DARGOS_PREFIX="$prefix" -DCMAKE_INSTALL_PREFIX="$prefix" \
    -Dpybind11_DIR="$pybind11_dir" -DPython_EXECUTABLE="$python" -DPYBIND11_FINDPYTHON=ON >"$build/configure.log" 2>&1 ||
    die "cmake failed: see $build/configure.log"
say "building with make -j$jobs"
make -C "$build" -j"$jobs" >"$build/build.log" 2>&1 || die "build failed: see $build/build.log"
make -C "$build" install >>"$build/build.log" 2>&1 || die "install failed: see $build/build.log"

# ---- a check that ARGoS loads and steps a world ------------------------------
(cd "$root" && unset ARGOS_PLUGIN_PATH && SWARM_ARGOS_PREFIX=$prefix "$python" - <<'EOF'
import numpy as np

from sim_world import Command, load_world_config
from sim_world.config import with_world_overrides
from sim_world.argos.world import ArgosWorld

world = ArgosWorld(with_world_overrides(load_world_config(), {"backend": "argos"}), 4)
world.reset(seed=1)
for _ in range(10):
    world.step(Command(np.full(4, 0.1), np.zeros(4), np.ones(4, dtype=np.uint8)))
print(f"[argos] ok: ARGoS stepped 4 Krembots for {world.tick} ticks")
EOF
)
say "built $(ls "$prefix"/python/_native*.so)"
