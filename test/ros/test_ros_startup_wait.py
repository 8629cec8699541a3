"""The arena's start-up wait, driven without DDS: its timeout counts wall time without progress.

`ArenaHandshake.wait` is run over a stand-in roster whose controllers
arrive at set (fake) wall times, and an executor whose `spin_once` moves
that clock on. A swarm that keeps arriving is waited for past the timeout;
one that stops arriving is given up on `timeout` s after the last arrival,
naming the robot still missing.
"""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from sim_world.ros import handshake
from sim_world.ros.handshake import ArenaHandshake, StartupError
from swarm_contracts.ros.runtime import StopFlag


class _Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def monotonic(self) -> float:
        return self.now

    def spin_once(self, timeout_sec: float) -> None:
        self.now += 0.5


def _handshake(clock: _Clock, arrivals: list[float]) -> ArenaHandshake:
    """Robot i's controller is announced and matched from wall time arrivals[i] on."""
    robots = len(arrivals)
    h = object.__new__(ArenaHandshake)
    h.problems, h.required, h.started = [], 0, False
    h.node = SimpleNamespace(
        robots=robots,
        settings=SimpleNamespace(wait_for_controllers=True),
        events_pub=SimpleNamespace(get_subscription_count=lambda: 0),
    )
    h.roster = SimpleNamespace(
        recorders={},
        duplicate_error=lambda: None,
        missing=lambda: [i for i in range(robots) if clock.now < arrivals[i]],
    )
    h.unmatched = lambda: []
    return h


def test_a_swarm_that_keeps_arriving_is_waited_for_past_the_timeout(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    clock = _Clock()
    monkeypatch.setattr(handshake.time, "monotonic", clock.monotonic)
    h = _handshake(clock, [3.0, 6.0, 9.0, 12.0])  # one every 3 s, the last after 12 s
    h.wait(clock, StopFlag(), timeout=4.0)
    assert h.started
    assert clock.now == pytest.approx(12.0)


def test_a_swarm_that_stops_arriving_is_named_a_timeout_after_the_last_arrival(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    clock = _Clock()
    monkeypatch.setattr(handshake.time, "monotonic", clock.monotonic)
    h = _handshake(clock, [3.0, 6.0, float("inf")])  # robot 2's controller never comes
    with pytest.raises(StartupError, match=r"robots 2: none announced itself") as raised:
        h.wait(clock, StopFlag(), timeout=4.0)
    assert "after 4 s without progress (arena.startup_timeout)" in str(raised.value)
    assert not h.started
    assert 10.0 <= clock.now <= 10.5  # 4 s after robot 1 arrived at 6 s


def test_nothing_arriving_at_all_is_named_after_the_timeout(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    clock = _Clock()
    monkeypatch.setattr(handshake.time, "monotonic", clock.monotonic)
    h = _handshake(clock, [float("inf")] * 2)
    with pytest.raises(StartupError, match=r"robots 0, 1: none announced itself"):
        h.wait(clock, StopFlag(), timeout=4.0)
    assert 4.0 <= clock.now <= 4.5


def test_a_missing_recorder_is_named_not_taken_for_unmatched_controllers(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # issue 25: with arena.recorders 1 and no recorder, every robot's observation had
    # one reader of two, and the arena named the controllers "not matched"
    clock = _Clock()
    monkeypatch.setattr(handshake.time, "monotonic", clock.monotonic)
    h = _handshake(clock, [0.0, 0.0])
    h.required, h.roster.recorders = 1, {}
    h.roster.controllers = {0: {5: object()}, 1: {6: object()}}
    h.node.obs_pubs = [SimpleNamespace(get_subscription_count=lambda: 1)] * 2
    h.node.command_subs = [SimpleNamespace(get_publisher_count=lambda: 1)] * 2
    h.unmatched = ArenaHandshake.unmatched.__get__(h)
    with pytest.raises(StartupError) as error:
        h.wait(clock, StopFlag(), timeout=4.0)
    assert str(error.value).startswith("no recorder announced itself on /swarm/recorder")
    assert "controller" not in str(error.value)
