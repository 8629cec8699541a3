"""``python -m swarm_harness.experiments``: see `swarm_harness.experiments.cli`."""

import sys

from swarm_harness.experiments.cli import main

sys.exit(main())
