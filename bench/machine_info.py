"""What every benchmark prints beside its figures: the machine, the versions and the load.

Benchmarks run as scripts (``python bench/x.py``), so this folder is on their
path and they import this module by name.
"""

from __future__ import annotations

import os
import platform
import shlex
import sys
from pathlib import Path

import numpy
import pymunk


def machine() -> dict[str, str]:
    """CPU model, cores, Python, numpy and pymunk versions, and the load average now."""
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cores": str(os.cpu_count()),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "pymunk": pymunk.version,
        "load": ", ".join(f"{x:.2f}" for x in os.getloadavg()),
    }


def describe() -> str:
    """Two lines: the command line that ran, and `machine()` in words."""
    m = machine()
    return (
        f"command: python {shlex.join(sys.argv)}\n"
        f"machine: {m['cpu']}, {m['cores']} cores; Python {m['python']}, numpy {m['numpy']}, "
        f"pymunk {m['pymunk']}; load average {m['load']}"
    )
