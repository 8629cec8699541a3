"""Saving and loading learner state: move a policy, reject bad files (resume exactly, for
every method: test_robot_methods_conformance.py)."""

from __future__ import annotations

import json
import zipfile

import numpy as np
import pytest

from swarm_contracts.configio import with_overrides
from swarm_rl.config import RobotConfig
from swarm_rl.persistence import LearnerStateError, read
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.testing import DT, clear_observation, sense

GEOMETRY = ArenaGeometry(1.2247, [[0.3, 0.3], [0.9, 0.9]], [0.15, 0.15])
ROBOTS = 3


def observation(tick: int):
    """A scripted, command-independent sensor sequence with frequent collisions."""
    obs = clear_observation(ROBOTS, tick)
    rng = np.random.default_rng(tick)
    obs.pose[:, 0] = 0.2 + 0.05 * np.arange(ROBOTS)
    obs.pose[:, 2] = rng.uniform(-np.pi, np.pi, ROBOTS)
    obs.carrying[:] = (tick // 50 + np.arange(ROBOTS)) % 2 == 1
    for row in range(ROBOTS):
        if rng.random() < 0.3:
            sense(obs, row, int(rng.integers(8)), 0.03, heading=rng.uniform(-3, 3), led=2)
        if rng.random() < 0.1:
            sense(obs, row, int(rng.integers(8)), 0.01, kind=2)
    return obs


def drive(batch: RobotBatch, ticks: range) -> list[np.ndarray]:
    out = []
    for tick in ticks:
        cmd = batch.act(observation(tick))
        out.append(np.concatenate([cmd.linear, cmd.angular, cmd.led.astype(float)]))
    return out


def make(method: str = "modular", **over) -> RobotBatch:
    config = with_overrides(RobotConfig(), {"method.name": method, **over})
    return RobotBatch(config, GEOMETRY, [5] * ROBOTS, np.arange(ROBOTS), dt=DT)


def test_policy_moves_to_another_robot(tmp_path):
    trained = make()
    drive(trained, range(0, 500))
    path = tmp_path / "policy.npz"
    trained.save(path, runtime=False)
    single = RobotBatch(trained.config, GEOMETRY, [9], [0], learning=False, dt=DT)
    single.load(path, policy_only=True, rows=[2])
    for name, arr in single.learner_arrays().items():
        assert np.array_equal(arr[0], trained.learner_arrays()[name][2])
    with pytest.raises(LearnerStateError, match="no runtime state"):
        make().load(path)


def test_header_describes_the_file(tmp_path):
    batch = make(**{"method.state": "extended"})
    batch.save(tmp_path / "s.npz")
    header, arrays = read(tmp_path / "s.npz")
    assert header["format"] == "swarm_rl.robot_state" and header["version"] == 1
    assert (header["method"], header["state"], header["actions"]) == ("modular", "extended", 8)
    assert header["arrays"]["learner/values"]["shape"] == [ROBOTS, 8, 9, 8]
    assert arrays["learner/values"].shape == (ROBOTS, 8, 9, 8)


def test_other_method_is_an_error(tmp_path):
    make("r_learning").save(tmp_path / "r.npz")
    with pytest.raises(LearnerStateError, match="method is 'r_learning' in the file"):
        make("q_learning_ct").load(tmp_path / "r.npz")


def test_other_state_size_is_an_error(tmp_path):
    make().save(tmp_path / "b.npz")
    with pytest.raises(LearnerStateError, match="state is 'binary' in the file"):
        make(**{"method.state": "extended"}).load(tmp_path / "b.npz")


def test_other_batch_size_is_an_error(tmp_path):
    make().save(tmp_path / "b.npz")
    single = RobotBatch(RobotConfig(), GEOMETRY, [5], [0], dt=DT)
    with pytest.raises(LearnerStateError, match="holds 3 robots, this batch has 1"):
        single.load(tmp_path / "b.npz", policy_only=True)


def test_other_robots_cannot_resume(tmp_path):
    make().save(tmp_path / "b.npz")
    other = RobotBatch(RobotConfig(), GEOMETRY, [6] * ROBOTS, np.arange(ROBOTS), dt=DT)
    with pytest.raises(LearnerStateError, match="seeds/ids differ"):
        other.load(tmp_path / "b.npz")


def test_corrupt_files_are_errors(tmp_path):
    good = tmp_path / "good.npz"
    make().save(good)
    data = bytearray(good.read_bytes())
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(data[: len(data) // 2])
    garbage = tmp_path / "garbage.npz"
    garbage.write_bytes(b"not a zip at all")
    for path in (truncated, garbage, tmp_path / "missing.npz"):
        with pytest.raises(LearnerStateError, match="not a readable learner state file"):
            make().load(path)


def test_damaged_member_is_detected(tmp_path):
    # store a member uncompressed, then flip a byte of its payload: the zip CRC catches it
    batch = make()
    arrays = {f"learner/{k}": v for k, v in batch.learner_arrays().items()}
    header = {"format": "swarm_rl.robot_state", "version": 1}
    path = tmp_path / "flip.npz"
    np.savez(path, header=np.array(json.dumps(header)), **arrays)
    data = bytearray(path.read_bytes())
    with zipfile.ZipFile(path) as archive:
        info = archive.getinfo("learner/values.npy")
    data[info.header_offset + 200] ^= 0xFF
    path.write_bytes(bytes(data))
    with pytest.raises(LearnerStateError):
        make().load(path)


def test_wrong_version_and_format_are_errors(tmp_path):
    for header, message in (
        ({"format": "other"}, "not a swarm_rl.robot_state file"),
        ({"format": "swarm_rl.robot_state", "version": 99}, "format version 99"),
    ):
        path = tmp_path / "h.npz"
        np.savez(path, header=np.array(json.dumps(header)))
        with pytest.raises(LearnerStateError, match=message):
            make().load(path)


def test_every_flipped_byte_is_a_one_line_error(tmp_path):
    # issue 25: a byte-flipped file printed a traceback (numpy's header parser,
    # zipfile's version check); now every damaged byte is a LearnerStateError
    good = tmp_path / "good.npz"
    make().save(good)
    data = good.read_bytes()
    path = tmp_path / "flipped.npz"
    for where in range(0, len(data), 7):
        damaged = bytearray(data)
        damaged[where] ^= 0xFF
        path.write_bytes(bytes(damaged))
        try:
            read(path)
        except LearnerStateError as error:
            assert str(error).startswith(str(path)) and "\n" not in str(error)


def test_a_zip_bomb_is_refused_before_it_is_decompressed(tmp_path, monkeypatch):
    from swarm_rl import persistence

    monkeypatch.setattr(persistence, "MAX_BYTES", 4 << 20)  # the same rule at a test's size
    path = tmp_path / "bomb.npz"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("header.npy", b"\0" * (8 << 20))  # 8 MB of zeros: about 8 KB on disk
    assert path.stat().st_size < 64 << 10
    with pytest.raises(LearnerStateError, match="zip bomb"):
        read(path)
    with zipfile.ZipFile(path, "w") as archive:
        for i in range(persistence.MAX_ENTRIES + 1):
            archive.writestr(f"m{i}.npy", b"")
    with pytest.raises(LearnerStateError, match="members"):
        read(path)


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("values", np.nan, "NaN or inf"),
        ("values", np.inf, "NaN or inf"),
        ("values", 1e308, "beyond any value"),
        ("rate_min", -np.inf, "NaN or inf"),  # its 'nothing seen' is +inf, never -inf
        ("counts", -3, "negative counts"),
    ],
)
def test_tables_with_impossible_values_are_refused(tmp_path, name, value, message):
    batch = make()
    batch.learner_arrays()[name].flat[0] = value
    path = tmp_path / "bad.npz"
    batch.save(path)
    with pytest.raises(LearnerStateError, match=message):
        make().load(path, policy_only=True)
    make().save(path)  # a fresh batch's tables (rate_min +inf, rate_max -inf) load
    make().load(path, policy_only=True)
