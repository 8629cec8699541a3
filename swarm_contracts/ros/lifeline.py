"""A child process that stops when the process that started it dies (Linux parent-death signal).

A launcher (`swarm_rl.ros.processes.Group`, the network-namespace re-run of
`launch_scripts.swarm`) puts its own PID in the child's environment as
``SWARM_PARENT_PID``; the child calls `follow_parent` first thing, which asks
the kernel for a signal (SIGTERM: the clean stop) when its parent dies, with
``prctl(PR_SET_PDEATHSIG)`` through ctypes, as ``launch`` would want of its
children. A parent that died before the call (its PID no longer the
child's parent) gets the same answer at once. So a launcher killed with
SIGKILL leaves no orphans: every node stops as if told to, and a node that
cannot stop gives up after `swarm_contracts.ros.runtime.STOP_DEADLINE` seconds.

The kernel sends the signal when the *thread* that started the child ends:
start children from a thread that lives as long as they should (the main
thread). Nothing happens without the variable (a node started by hand or by
``ros2 launch``) or off Linux. This module does not import rclpy.
"""

from __future__ import annotations

import ctypes
import os
import signal

PARENT = "SWARM_PARENT_PID"
"""The environment variable naming the PID of the parent a child must not outlive."""
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def child_environment(env: dict[str, str]) -> dict[str, str]:
    """`env` for a child of this process that must stop when this process dies."""
    return env | {PARENT: str(os.getpid())}


def follow_parent(signum: int = signal.SIGTERM) -> bool:
    """Get `signum` when the parent named by ``SWARM_PARENT_PID`` dies; True if armed.

    The variable is taken out of the environment (this process's own
    children name their parent themselves).
    """
    parent = os.environ.pop(PARENT, "")
    if not parent.isdigit():
        return False
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):  # not Linux
        return False
    if prctl(_PR_SET_PDEATHSIG, int(signum), 0, 0, 0) != 0:
        return False
    if os.getppid() != int(parent):  # it died before we asked: the signal never comes
        os.kill(os.getpid(), signum)
    return True
