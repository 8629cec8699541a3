"""``python -m swarm_rl.experiments``: see `swarm_rl.experiments.cli`."""

import sys

from swarm_rl.experiments.cli import main

sys.exit(main())
