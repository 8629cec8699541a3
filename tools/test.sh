#!/usr/bin/env bash
# Run the test suite: lint, then pytest inside a private network namespace
# that holds only loopback, so DDS traffic of the ROS tests never reaches a
# network interface. Needs root (or unprivileged user namespaces).
#   tools/test.sh            the default suite (fast; excludes @slow)
#   tools/test.sh --all      everything, slow tests included (what CI runs)
#   tools/test.sh ARGS...    extra pytest arguments, e.g. -k council
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv=${SWARM_VENV:-$root/.venv}
cd "$root"

# Keep the installed copy (ament markers, ros2-run executables) in step with
# the sources; a no-op taking about a second when nothing changed.
bash "$root/tools/setup.sh" >/dev/null

"$venv/bin/ruff" check .
"$venv/bin/ruff" format --check .

args=()
if [[ ${1:-} == --all ]]; then
    shift
    args+=(-m "")
fi
args+=("$@")

in_namespace() {
    local cmd
    printf -v cmd '%q ' "$@"
    if [[ $(id -u) -eq 0 ]]; then
        unshare --net bash -c "ip link set lo up && exec $cmd"
    else
        unshare --user --map-root-user --net bash -c "ip link set lo up && exec $cmd"
    fi
}
in_namespace "$venv/bin/python" -m pytest "${args[@]}"
