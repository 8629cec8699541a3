"""The handshake's bookkeeping (`sim_world.ros.roster`), without DDS."""

from __future__ import annotations

from swarm_msgs.msg import Announce

from sim_world.ros.roster import Roster

RUN = 0xABC


def _controller(robot: int, sender: int, run: int = RUN, **given) -> Announce:
    fields = dict(
        role=Announce.ROLE_CONTROLLER,
        protocol=Announce.PROTOCOL_VERSION,
        robot_ids=[robot],
        sender=sender,
        run=run,
        node=f"/robot_{robot}/controller",
    )
    return Announce(**(fields | given))  # fmt: skip


def test_only_announcements_of_the_run_count_and_two_senders_for_one_robot_are_named() -> None:
    roster = Roster(robots=2, run=RUN)
    assert roster.offer(_controller(0, 5, run=0), Announce.ROLE_CONTROLLER) == ("", None)
    assert roster.missing() == [0, 1]
    roster.offer(_controller(0, 5), Announce.ROLE_CONTROLLER)
    roster.offer(_controller(1, 6), Announce.ROLE_CONTROLLER)
    assert roster.missing() == [] and roster.duplicate_error() == ""
    roster.offer(_controller(1, 7), Announce.ROLE_CONTROLLER)
    error = roster.duplicate_error()
    assert error.startswith("more than one controller announced itself for robots 1 (")
    assert "sender 6" in error and "sender 7" in error


def test_bad_announcements_are_refused_whatever_their_run() -> None:
    roster = Roster(robots=2, run=RUN)
    cases = {
        "speaks handshake protocol 9, this arena 1": _controller(0, 5, run=1, protocol=9),
        "announced sender 0": _controller(0, 0),
        "announced itself as recorder on the controllers' topic":
            _controller(0, 8, role=Announce.ROLE_RECORDER),
        "announced robots 4; this world has robots 0-1": _controller(4, 9),
    }  # fmt: skip
    for expected, msg in cases.items():
        problem, member = roster.offer(msg, Announce.ROLE_CONTROLLER)
        assert expected in problem and member is None, problem
    assert roster.missing() == [0, 1] and 5 in roster.refused and 9 in roster.refused


def test_a_recorder_that_leaves_is_withdrawn() -> None:
    roster = Roster(robots=1, run=RUN)
    recorder = Announce(role=Announce.ROLE_RECORDER, protocol=Announce.PROTOCOL_VERSION,
                        sender=3, run=RUN, node="/recorder")  # fmt: skip
    roster.offer(recorder, Announce.ROLE_RECORDER)
    assert list(roster.recorders) == [3]
    recorder.leaving = True
    roster.offer(recorder, Announce.ROLE_RECORDER)
    assert roster.recorders == {} and list(roster.left) == [3]


def test_only_a_controller_announced_for_the_robot_may_drive_it() -> None:
    from sim_world.ros.roster import REFUSED, UNANNOUNCED

    roster = Roster(robots=2, run=RUN)
    roster.offer(_controller(0, 5), Announce.ROLE_CONTROLLER)
    roster.offer(_controller(1, 0), Announce.ROLE_CONTROLLER)  # sender 0: refused
    roster.offer(_controller(1, 9, protocol=9), Announce.ROLE_CONTROLLER)
    assert roster.standing(0, 5) == ""
    assert roster.standing(1, 5) == UNANNOUNCED  # announced, but for another robot
    assert roster.standing(0, 77) == UNANNOUNCED  # never announced (issue 25: a stray command)
    assert roster.standing(0, 9) == REFUSED
    roster.offer(_controller(0, 6, run=0), Announce.ROLE_CONTROLLER)  # not yet of this run
    assert roster.standing(0, 6) == UNANNOUNCED


def test_forged_announcements_are_logged_throttled_and_remembered_bounded(caplog) -> None:
    # issue 25: every forged announcement of a new sender was logged
    from sim_world.ros import roster as roster_module
    from sim_world.ros.handshake import ArenaHandshake

    h = object.__new__(ArenaHandshake)
    h.problems, h.started, h.run, h.refusals = [], True, RUN, 0
    h.roster = Roster(robots=1, run=RUN)
    with caplog.at_level("ERROR", logger="arena"):
        for sender in range(1, 2001):
            h._take(_controller(0, sender, protocol=9), Announce.ROLE_CONTROLLER)
    refused = [r for r in caplog.records if "refused" in r.getMessage()]
    assert [r.getMessage().split("(")[-1] for r in refused] == [
        "1 refused so far)", "10 refused so far)", "100 refused so far)", "1000 refused so far)"
    ]  # fmt: skip
    assert len(h.roster.refused) == roster_module.REFUSED_KEPT
