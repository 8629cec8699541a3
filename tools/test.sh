#!/usr/bin/env bash
# Run the test suite: lint, then pytest inside a private network namespace
# that holds only loopback (and a private /dev/shm), so DDS traffic of the ROS tests never reaches a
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

# A private /dev/shm too (a mount namespace of its own): Fast DDS keeps its
# shared-memory segments and their lock files there, and another run's on the
# same machine made ROS tests flaky (seen while two suites ran side by side).
in_namespace() {
    local cmd
    printf -v cmd '%q ' "$@"
    local inner="mount -t tmpfs -o size=2g tmpfs /dev/shm && ip link set lo up && exec $cmd"
    if [[ $(id -u) -eq 0 ]]; then
        unshare --net --mount bash -c "$inner"
    else
        unshare --user --map-root-user --net --mount bash -c "$inner"
    fi
}
in_namespace "$venv/bin/python" -m pytest "${args[@]}"
