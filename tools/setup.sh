#!/usr/bin/env bash
# One-command set-up on a fresh Debian 12 machine (Python 3.11):
#   1. system packages the build needs (python3-venv, headers, a C/C++
#      compiler; gcc-avr, avr-libc, simavr and libsimavr-dev for firmware/),
#      installed with apt-get only when missing;
#   2. a virtual environment (.venv, or $SWARM_VENV) with the exact versions
#      of requirements.lock: ROS 2 Kilted wheels, pymunk, numpy, ...;
#   3. the interface package msg_defs/ (swarm_msgs) generated and built into
#      that venv;
#   4. this project installed into it, with its ament index
#      markers and ros2-run executables;
#   5. the robot core's compiled kernels (swarm_rl/kernels.py, draws.py,
#      fixedpoint/kernels.py) built
#      into their caches, for the installed copy and this checkout, so that
#      no controller or sweep compiles them (several seconds) on its first tick.
# Each step remembers a hash of its inputs and is skipped when they did not
# change, so a second run takes seconds. Safe to re-run at any time.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv=${SWARM_VENV:-$root/.venv}
python=${PYTHON:-python3}
stamps=$venv/.swarm-setup
say() { printf '[setup] %s\n' "$*"; }

# ---- 1. system prerequisites -------------------------------------------------
missing=()
command -v "$python" >/dev/null || missing+=(python3)
if command -v "$python" >/dev/null; then
    "$python" -c 'import sys; sys.exit(sys.version_info[:2] < (3, 10))' ||
        { echo "[setup] $python is $("$python" --version); Python >= 3.10 is needed" >&2; exit 1; }
    "$python" -c 'import ensurepip, venv' 2>/dev/null || missing+=(python3-venv)
    "$python" -c 'import os, sysconfig, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' ||
        missing+=(python3-dev)
fi
command -v ip >/dev/null || missing+=(iproute2)   # tools/test.sh: loopback-only namespace
for tool in cc c++ make; do
    command -v "$tool" >/dev/null || { missing+=(build-essential); break; }
done
# firmware/ (issue 16): the ATmega328P build and its simavr runner
command -v avr-gcc >/dev/null || missing+=(gcc-avr)
command -v avr-size >/dev/null || missing+=(binutils-avr)
[[ -f /usr/lib/avr/include/avr/io.h ]] || missing+=(avr-libc)
command -v simavr >/dev/null || missing+=(simavr)
[[ -f /usr/include/simavr/sim_avr.h ]] || missing+=(libsimavr-dev)
if ((${#missing[@]})); then
    if [[ $(id -u) -eq 0 ]] && command -v apt-get >/dev/null; then
        say "installing system packages: ${missing[*]}"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
    else
        echo "[setup] missing system packages: ${missing[*]}" >&2
        echo "[setup] install them (e.g. sudo apt-get install ${missing[*]}) and re-run" >&2
        exit 1
    fi
fi

# ---- 2. the venv and its pinned packages -------------------------------------
if [[ ! -x $venv/bin/python ]]; then
    say "creating $venv"
    "$python" -m venv "$venv"
fi
mkdir -p "$stamps"
vpy=$venv/bin/python
export PATH=$venv/bin:$PATH

digest() { cat "$@" | sha256sum | cut -d' ' -f1; }
fresh() { [[ -f $stamps/$1 && $(cat "$stamps/$1") == "$2" ]]; }

req_hash=$(digest "$root/requirements.lock" "$root/tools/fix_rosidl_cmake.py")
if fresh requirements "$req_hash"; then
    say "python packages up to date"
else
    say "installing python packages from requirements.lock"
    "$vpy" -m pip install --quiet --disable-pip-version-check -r "$root/requirements.lock" \
        2> >(grep -v "^WARNING: Location 'file:" >&2)
    "$vpy" "$root/tools/fix_rosidl_cmake.py" "$venv"
    echo "$req_hash" > "$stamps/requirements"
fi

# ---- 3. the interface packages ----------------------------------------------
# build_interfaces NAME SOURCE_DIR: generate and build an ament_cmake
# interface package into the venv.
build_interfaces() {
    local name=$1 src=$2 build=$root/build/$1 log=$root/build/$1.log
    rm -rf "$build"
    mkdir -p "$build"
    if ! AMENT_PREFIX_PATH=$venv cmake -S "$src" -B "$build" \
        -DCMAKE_PREFIX_PATH="$venv" -DCMAKE_INSTALL_PREFIX="$venv" \
        -DPython3_EXECUTABLE="$vpy" -DBUILD_TESTING=OFF >"$log" 2>&1 ||
       ! AMENT_PREFIX_PATH=$venv cmake --build "$build" -j "$(nproc)" >>"$log" 2>&1 ||
       ! cmake --install "$build" >>"$log" 2>&1; then
        tail -n 40 "$log" >&2
        echo "[setup] building $name failed; full log: $log" >&2
        exit 1
    fi
    "$vpy" -c "import $name.msg"
}
# tf2_msgs has no wheel: the vendored stand-in (TFMessage only), unless the
# real one is there. Rebuilt with the ROS wheels it builds against.
tf_hash=$(digest <(grep '^ros-' "$root/requirements.lock") "$root/tools/fix_rosidl_cmake.py" \
    "$root"/vendor/tf2_msgs/package.xml "$root"/vendor/tf2_msgs/CMakeLists.txt \
    "$root"/vendor/tf2_msgs/msg/*.msg)
if "$vpy" -c 'import tf2_msgs.msg' 2>/dev/null &&
   { [[ ! -f $stamps/tf2_msgs ]] || fresh tf2_msgs "$tf_hash"; }; then
    say "interface package tf2_msgs up to date"   # the real one, or the stand-in built here
else
    say "building interface package tf2_msgs (vendor/tf2_msgs: TFMessage)"
    build_interfaces tf2_msgs "$root/vendor/tf2_msgs"
    echo "$tf_hash" > "$stamps/tf2_msgs"
fi
# Rebuilt when the messages or the ROS wheels they build against change.
msg_hash=$(digest <(grep '^ros-' "$root/requirements.lock") "$root/tools/fix_rosidl_cmake.py" \
    "$root"/msg_defs/package.xml "$root"/msg_defs/CMakeLists.txt "$root"/msg_defs/msg/*.msg)
if fresh interfaces "$msg_hash" && "$vpy" -c 'import swarm_msgs.msg' 2>/dev/null; then
    say "interface package swarm_msgs up to date"
else
    say "building interface package swarm_msgs (msg_defs/)"
    build_interfaces swarm_msgs "$root/msg_defs"
    echo "$msg_hash" > "$stamps/interfaces"
fi

# ---- 4. the project ----------------------------------------------------------
# A regular (not editable) install: setuptools' editable mode skips data_files,
# which carry the ament index markers and the ros2-run executables.
# tools/test.sh re-runs this script, so the installed copy follows the sources.
project_files() {
    local paths=() path
    for path in setup.py setup.cfg package.xml resource config launch_scripts swarm_contracts sim_world swarm_rl swarm_harness; do
        [[ -e $root/$path ]] && paths+=("$path")
    done
    (cd "$root" && find "${paths[@]}" -type f ! -name '*.pyc' ! -path '*/__pycache__/*' | sort)
}
proj_hash=$( { cat "$stamps/requirements"; project_files | (cd "$root" && xargs sha256sum); } |
    sha256sum | cut -d' ' -f1)
if fresh project "$proj_hash"; then
    say "project up to date"
else
    say "installing the project"
    "$vpy" -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation \
        --force-reinstall "$root" 2> >(grep -v "^WARNING: Location 'file:" >&2)
    rm -rf "$root/build/lib" "$root/build/bdist."* "$root"/*.egg-info
    echo "$proj_hash" > "$stamps/project"
fi
# ros2cli and ament_index_python find the venv's packages through AMENT_PREFIX_PATH,
# which the wheels' activation does not set (issue 24): the activate script sets it.
if ! grep -q "swarm_rl: AMENT_PREFIX_PATH" "$venv/bin/activate"; then
    cat >> "$venv/bin/activate" <<'ACTIVATE'
# swarm_rl: AMENT_PREFIX_PATH names this venv, so ros2cli and ament_index find its packages
case ":${AMENT_PREFIX_PATH:-}:" in
    *":$VIRTUAL_ENV:"*) ;;
    *) export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;;
esac
ACTIVATE
fi
# ---- 5. the compiled robot core's caches -------------------------------------
# numba keys a cache on its source file's path and time stamp: the installed copy
# (new after every install) and this checkout each have their own. The fixed-point
# kernel inlines kernels.py's functions, which its own file's stamp does not see: its
# cache in the checkout is dropped whenever one of the watched files changes.
warm_hash=$(digest "$stamps/project" "$root"/swarm_rl/{kernels,draws,fixedpoint/kernels}.py \
    "$stamps/requirements")
if fresh kernels "$warm_hash"; then
    say "compiled robot core up to date"
else
    say "compiling the robot core's kernels (swarm_rl/kernels.py, draws.py, fixedpoint/kernels.py)"
    rm -f "$root"/swarm_rl/fixedpoint/__pycache__/kernels.*.nb[ci]
    warm='from swarm_rl import compiled; compiled.warm_up("compiled", fixed=True)'
    # the installed copy: outside the checkout, whatever PYTHONPATH the caller has
    (cd / && env -u PYTHONPATH "$vpy" -c "$warm")
    (cd "$root" && PYTHONPATH=$root "$vpy" -c "$warm")
    echo "$warm_hash" > "$stamps/kernels"
fi
say "done: activate with 'source ${venv/#$root\//}/bin/activate'; run the tests with tools/test.sh"
