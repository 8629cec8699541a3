"""How long a controller's robot core takes per tick, as the controller logs it at exit."""

from __future__ import annotations

import logging

log = logging.getLogger("controller")


class Thinking:
    """How long the robot core's `act` took, in CPU time of the thread, over the ticks it ran."""

    def __init__(self) -> None:
        self.ticks, self.seconds = 0, 0.0

    def add(self, seconds: float) -> None:
        """Count one tick that took `seconds`."""
        self.ticks += 1
        self.seconds += seconds

    def report(self, who: str) -> None:
        """Log the mean (the benchmarks read this line from the controllers' logs)."""
        if self.ticks:
            mean = self.seconds / self.ticks * 1e6
            log.info("%s: thinking took %.1f us CPU per tick over %d ticks", who, mean, self.ticks)
