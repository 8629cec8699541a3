"""How many robots an arena can hold: the start-up check of robot counts and ids.

Apart from `sim_world.placement` (which re-exports both names) because it
needs no compiled kernel: a controller checks its robot ids with it at
start-up without loading numba.
"""

from __future__ import annotations

import math

from sim_world.config import WorldConfig

__all__ = ["PlacementError", "check_fits"]

_HEX_DENSITY = math.pi / (2.0 * math.sqrt(3.0))  # densest packing of equal discs


class PlacementError(ValueError):
    """The requested robots or pucks do not fit the arena."""


def check_fits(config: WorldConfig, robots: int) -> None:
    """Raise `PlacementError` if `robots` robots cannot fit the arena even packed.

    The bound is the densest packing of discs of radius r + clearance / 2 in
    the square their centres may use; random placement fills less than it.
    """
    if robots < 1:
        raise PlacementError(f"robots must be at least 1 (got {robots})")
    side, radius, gap = config.arena.side, config.body_radius, config.start_clearance
    spacing = 2.0 * radius + gap
    bound = int(_HEX_DENSITY * (side - gap) ** 2 / (math.pi * (spacing / 2.0) ** 2))
    if robots > bound:
        raise PlacementError(
            f"{robots} robots of radius {radius} m with {gap} m clearance cannot fit "
            f"arena {config.name} (side {side} m): at most {bound} even when packed"
        )
