"""Point the ROS wheels' exported rosidl_generator_py CMake files at this venv.

The `ros-*` wheels on PyPI were built on a manylinux host, and their
`export_*__rosidl_generator_pyExport.cmake` files name that host's Python and
numpy include folders (`/opt/python/cp311-cp311/...`). CMake refuses a
non-existent INTERFACE_INCLUDE_DIRECTORIES entry, so building an interface
package against the wheels fails until those entries name this interpreter's
include folder and numpy's. Idempotent: a file that already points here is
left alone. Run by tools/setup.sh after every (re)install of the wheels.
"""

from __future__ import annotations

import re
import sys
import sysconfig
from pathlib import Path

import numpy

_PROPERTY = re.compile(r'INTERFACE_INCLUDE_DIRECTORIES "([^"]*)"')


def rewrite(text: str, includes: str) -> str:
    """Replace every include-directory list that names a foreign Python."""

    def fix(match: re.Match[str]) -> str:
        entries = match.group(1).split(";")
        if not any("/include/python" in e or "numpy" in e for e in entries):
            return match.group(0)
        return f'INTERFACE_INCLUDE_DIRECTORIES "{includes}"'

    return _PROPERTY.sub(fix, text)


def main(prefix: str) -> int:
    """Fix every exported generator_py CMake file under `prefix`/share."""
    includes = f"{sysconfig.get_paths()['include']};{numpy.get_include()}"
    changed = 0
    for path in sorted(Path(prefix, "share").glob("*/cmake/*rosidl_generator_py*.cmake")):
        text = path.read_text()
        new = rewrite(text, includes)
        if new != text:
            path.write_text(new)
            changed += 1
    print(f"rosidl_generator_py CMake files rewritten: {changed}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else sys.prefix))
