"""One key per quantity (issues 14, 26): the robot's dt, arena and robot ids come from the arena's
announcement.

No DDS: the announcement is built here as the arena builds it
(`sim_world.ros.handshake`: the world settings as JSON).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from swarm_msgs.msg import Announce

from sim_world import World, load_world_config
from swarm_contracts.configio import with_overrides
from swarm_rl.config import load_robot_config
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.ros.announcer import arena_terms


def _announcement(world, robots: int = 6) -> Announce:
    settings = json.dumps(world.model_dump(mode="json"))  # as the arena sends it
    return Announce(role=Announce.ROLE_ARENA, run=5, node="/arena", settings=settings,
                    robot_ids=list(range(robots)))  # fmt: skip


@pytest.mark.parametrize("arena", ["arena1", "arena2", "arena3"])
def test_the_announced_terms_are_the_worlds_to_the_bit(arena: str) -> None:
    world = load_world_config(None, arena)
    terms = arena_terms(_announcement(world))
    expected = ArenaGeometry.from_arena(world.arena)
    assert terms.dt == world.dt and terms.geometry.side == expected.side
    assert terms.geometry.base_centres.tobytes() == expected.base_centres.tobytes()
    assert terms.geometry.base_radii.tobytes() == expected.base_radii.tobytes()


def test_the_arenas_overrides_reach_the_robot() -> None:
    # -p world.arena.bases on the arena alone: the robot heads for the arena's bases
    world = with_overrides(load_world_config(None, "arena1"), {
        "dt": 0.05, "arena.bases": [{"centre": [0.3, 0.3], "radius": 0.1},
                                    {"centre": [0.9, 0.9], "radius": 0.2}],
    })  # fmt: skip
    terms = arena_terms(_announcement(world))
    assert terms.dt == 0.05
    np.testing.assert_array_equal(terms.geometry.base_centres, [[0.3, 0.3], [0.9, 0.9]])
    np.testing.assert_array_equal(terms.geometry.base_radii, [0.1, 0.2])


@pytest.mark.parametrize("settings", ["", "{}", '{"dt": 0.1}', '{"dt": 0.1, "arena": {}}'])
def test_an_announcement_without_the_terms_is_a_clear_error(settings: str) -> None:
    msg = Announce(role=Announce.ROLE_ARENA, run=5, node="/arena", settings=settings)
    with pytest.raises(ValueError, match="the arena /arena announced no usable world settings"):
        arena_terms(msg)


def test_a_robot_the_arena_does_not_run_is_named() -> None:
    terms = arena_terms(_announcement(load_world_config(None, "arena1"), robots=2))
    assert terms.robots == (0, 1)
    assert terms.robot_error(1) == ""
    assert terms.robot_error(4) == "it runs robots 0-1, not robot 4"


def test_a_robot_told_its_arena_later_acts_as_one_built_with_it() -> None:
    # at another tick than world.yaml's: the robot's tick counts follow the arena's dt
    world_config = with_overrides(load_world_config(None, "arena2"), {"dt": 0.05})
    config = load_robot_config()
    terms = arena_terms(_announcement(world_config))
    geometry = terms.geometry
    seeds, ids = [4] * 6, list(range(6))
    known = RobotBatch(
        config, ArenaGeometry.from_arena(world_config.arena), seeds, ids, dt=world_config.dt
    )
    told = RobotBatch(config, None, seeds, ids, dt=None)
    world = World(world_config, 6)
    observation, _ = world.reset(seed=4)
    with pytest.raises(ValueError, match="the arena geometry is not known yet"):
        told.act(observation)
    told.geometry = geometry
    with pytest.raises(ValueError, match="the world's dt is not known yet"):
        told.act(observation)
    told.dt = terms.dt
    assert (
        told.dt == known.dt == 0.05
        and told.settings.action_ticks == known.settings.action_ticks == 30
    )
    for _ in range(300):
        command, again = known.act(observation), told.act(observation)
        for name in ("linear", "angular", "led"):
            assert getattr(command, name).tobytes() == getattr(again, name).tobytes()
        observation, _ = world.step(command)
