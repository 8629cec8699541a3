"""A worker process holding one ARGoS world: ``python -m sim_world.argos.worker``.

It reads pickled requests on stdin and writes pickled answers on stdout
(`sim_world.argos.engine.serve`); ARGoS's own output goes to stderr.
"""

import os
import sys

from sim_world.argos.engine import serve

if __name__ == "__main__":
    # stdout carries the answers: anything else printed there would corrupt them
    answers = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())
    serve(sys.stdin.buffer, answers)
