"""Saving and loading a robot batch's learner state: a versioned ``.npz`` file.

Format ``swarm_rl.robot_state``, version 1: a NumPy ``.npz`` archive (zip,
no pickled objects) holding

- ``header``: a 0-d unicode array with a JSON object:
  ``format`` ("swarm_rl.robot_state"), ``version`` (1), ``method``,
  ``state`` (the state representation: "binary", "extended", or "full" for
  the 256-state learners, "none" for methods without a learner),
  ``action_space``, ``actions`` (A), ``robots`` (B rows), ``seeds`` and
  ``robot_ids`` (B each), ``runtime`` (whether the runtime arrays are
  present), ``ticks`` (control ticks run, the whole random state),
  ``learning``, ``arrays`` ({name: {"shape", "dtype"}} of every array) and
  ``config`` (the full robot configuration, for provenance);
- ``learner/<name>``: the learner's tables, first axis the B robots (CT-UCB1:
  values, counts, rate_min, rate_max; R-learning: values, rho; CT Q-learning:
  values; the fixed-point CT-UCB1: values, counts, scale, its bonus
  statistics and its PCG32's pcg_state and pcg_inc);
- ``runtime/<name>`` (optional): the foraging and stage state, to resume a
  run exactly where it stopped.

A file that is not such an archive, is damaged (zip CRC), has another format
or version, another method, state representation or action count, or
arrays of other shapes or types raises `LearnerStateError` naming the file
and what differs. Reads are bounded before anything is decompressed (issue
25: a 2 MB zip bomb once took 2.3 GB): at most `MAX_ENTRIES` members and
`MAX_BYTES` uncompressed in all. Loaded tables are checked too: every
floating-point learner array finite and within `VALUE_LIMIT`, every count
non-negative. Nothing is loaded partially: every check runs first.
"""

from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .robot import RobotBatch

FORMAT = "swarm_rl.robot_state"
VERSION = 1
MAX_ENTRIES = 256
"""Members an archive may hold (a batch's file has a few dozen)."""
MAX_BYTES = 1 << 30
"""Uncompressed bytes an archive may hold in all (720 robots' largest tables are ~10 MB)."""
VALUE_LIMIT = 1e12
"""Largest magnitude of a stored learner value. Rewards are seconds of stage time (or rates
of them), and 1e12 s is some 30,000 years: a value beyond it is damage, not learning."""
UNSEEN = {"rate_min": np.inf, "rate_max": -np.inf}
"""Learner arrays whose "nothing seen yet" is an infinity (CT-UCB1's range of rates)."""


class LearnerStateError(ValueError):
    """A learner state file cannot be used; the message says which file and why."""


def state_representation(batch: RobotBatch) -> str:
    """The state representation name stored in the header (the method's `state_name`)."""
    return batch.method.state_name or batch.config.method.state


def _describe(arrays: dict[str, np.ndarray]) -> dict:
    return {k: {"shape": list(v.shape), "dtype": v.dtype.str} for k, v in arrays.items()}


def save(batch: RobotBatch, path: str | os.PathLike[str], *, runtime: bool = True) -> None:
    """Write `batch`'s learner state (and runtime state, if `runtime`) to `path`."""
    path = Path(path)
    arrays = {f"learner/{k}": v for k, v in batch.learner_arrays().items()}
    if runtime:
        arrays.update({f"runtime/{k}": v for k, v in batch.runtime.items()})
    header = {
        "format": FORMAT,
        "version": VERSION,
        "method": batch.config.method.name,
        "state": state_representation(batch),
        "action_space": batch.method.action_space,
        "actions": batch.method.actions,
        "robots": batch.size,
        "seeds": batch.streams.seeds.tolist(),
        "robot_ids": batch.robot_ids.tolist(),
        "runtime": runtime,
        "ticks": batch.streams.ticks,
        "learning": batch.learning,
        "arrays": _describe(arrays),
        "config": batch.config.model_dump(mode="json"),
    }
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as handle:
        np.savez_compressed(handle, header=np.array(json.dumps(header)), **arrays)
    os.replace(tmp, path)


def read(path: str | os.PathLike[str]) -> tuple[dict, dict[str, np.ndarray]]:
    """The header and arrays of a state file, checked for format, version and consistency."""
    _check_bounds(path)
    try:
        with np.load(path, allow_pickle=False) as archive:
            data = {name: archive[name] for name in archive.files}
    except Exception as error:  # untrusted bytes: numpy's .npy parser raises many kinds
        kind = type(error).__name__
        message = f"{path}: not a readable learner state file ({kind}: {error})"
        raise LearnerStateError(message) from None
    if "header" not in data:
        raise LearnerStateError(f"{path}: no header: not a {FORMAT} file")
    try:
        header = json.loads(str(data.pop("header")))
    except json.JSONDecodeError as error:
        raise LearnerStateError(f"{path}: damaged header: {error}") from None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise LearnerStateError(f"{path}: not a {FORMAT} file")
    if header.get("version") != VERSION:
        raise LearnerStateError(
            f"{path}: format version {header.get('version')!r}, this code reads {VERSION}"
        )
    described = header.get("arrays", {})
    if set(described) != set(data):
        raise LearnerStateError(f"{path}: arrays {sorted(data)} differ from the header's list")
    for name, meta in described.items():
        arr = data[name]
        if list(arr.shape) != meta["shape"] or arr.dtype.str != meta["dtype"]:
            raise LearnerStateError(
                f"{path}: array {name} is {arr.dtype.str}{list(arr.shape)}, header says "
                f"{meta['dtype']}{meta['shape']}"
            )
    _check_values(path, data)
    return header, data


def _check_bounds(path: str | os.PathLike[str]) -> None:
    """LearnerStateError unless `path`'s zip directory promises a bounded read."""
    try:
        with zipfile.ZipFile(path) as archive:
            members = archive.infolist()
    except (OSError, zipfile.BadZipFile, ValueError, EOFError, NotImplementedError) as error:
        raise LearnerStateError(f"{path}: not a readable learner state file: {error}") from None
    if len(members) > MAX_ENTRIES:
        raise LearnerStateError(f"{path}: {len(members)} members, at most {MAX_ENTRIES} read")
    total = sum(member.file_size for member in members)
    if total > MAX_BYTES:  # zipfile stops decompressing a member at its declared size
        raise LearnerStateError(
            f"{path}: {total:,} bytes uncompressed, at most {MAX_BYTES:,} read (a zip bomb?)"
        )


def _check_values(path: object, data: dict[str, np.ndarray]) -> None:
    """LearnerStateError for a learner array with NaN, inf, huge values or negative counts."""
    for name, arr in data.items():
        if not name.startswith("learner/") or arr.size == 0:
            continue
        if arr.dtype.kind == "f":
            finite = np.isfinite(arr)
            if name[8:] in UNSEEN:
                finite |= arr == UNSEEN[name[8:]]
            if not finite.all():
                raise LearnerStateError(f"{path}: learner array {name[8:]} holds NaN or inf")
            biggest = np.abs(arr[np.isfinite(arr)]).max(initial=0.0)
            if biggest > VALUE_LIMIT:
                raise LearnerStateError(
                    f"{path}: learner array {name[8:]} holds {biggest:.3g}, beyond any "
                    f"value the model gives (|x| <= {VALUE_LIMIT:g})"
                )
        elif arr.dtype.kind == "i" and "count" in name and (arr < 0).any():
            raise LearnerStateError(f"{path}: learner array {name[8:]} holds negative counts")


def _check_compatible(batch: RobotBatch, header: dict, path: object) -> None:
    expected = {
        "method": batch.config.method.name,
        "state": state_representation(batch),
        "action_space": batch.method.action_space,
        "actions": batch.method.actions,
    }
    for key, want in expected.items():
        if header.get(key) != want:
            raise LearnerStateError(
                f"{path}: {key} is {header.get(key)!r} in the file, this robot batch has {want!r}"
            )


def _source_rows(batch: RobotBatch, header: dict, rows: np.ndarray | None, path: object):
    count = header["robots"]
    if rows is None:
        if count != batch.size:
            raise LearnerStateError(
                f"{path}: holds {count} robots, this batch has {batch.size}; pass rows= to pick"
            )
        return np.arange(count)
    rows = np.asarray(rows, dtype=np.int64).reshape(-1)
    if rows.shape != (batch.size,) or (rows < 0).any() or (rows >= count).any():
        raise LearnerStateError(
            f"{path}: rows must give, for each of this batch's {batch.size} robots, a row in "
            f"0..{count - 1} of the file; got {rows.tolist()}"
        )
    return rows


def load(
    batch: RobotBatch,
    path: str | os.PathLike[str],
    *,
    policy_only: bool = False,
    rows: np.ndarray | None = None,
) -> None:
    """Load `path` into `batch`.

    Full load (default): the learner and runtime state, to resume the same
    robots (same seeds and ids) exactly where the file was saved. The
    learning flag is the caller's (`batch.learning`), not the file's; the
    header records the one the file was saved with.

    ``policy_only=True``: only the learner tables; `rows` (B,) then says
    which file row each of this batch's robots takes (e.g. ``rows=[3]``
    puts robot 3's learned policy on a single robot). A learner's own random
    generator (the method's `generator_arrays`) is not policy: each robot
    keeps its own.
    """
    header, data = read(path)
    _check_compatible(batch, header, path)
    source = _source_rows(batch, header, rows, path)
    learner = batch.learner_arrays()
    for name, target in learner.items():
        key = f"learner/{name}"
        if key not in data:
            raise LearnerStateError(f"{path}: no learner array {name!r}")
        if data[key].shape[1:] != target.shape[1:] or data[key].dtype != target.dtype:
            raise LearnerStateError(
                f"{path}: learner array {name} is {data[key].dtype}{data[key].shape[1:]} per "
                f"robot, this batch has {target.dtype}{target.shape[1:]}"
            )
    if not policy_only:
        _check_resume(batch, header, data, rows, path)
    for name, target in learner.items():
        if not (policy_only and name in batch.method.generator_arrays):
            target[...] = data[f"learner/{name}"][source]
    if not policy_only:
        for name, target in batch.runtime.items():
            target[...] = data[f"runtime/{name}"]
        batch.streams.seek(header["ticks"])


def _check_resume(batch, header, data, rows, path) -> None:
    if not header.get("runtime"):
        raise LearnerStateError(f"{path}: holds no runtime state; load it with policy_only=True")
    if rows is not None:
        raise LearnerStateError(f"{path}: rows= applies only with policy_only=True")
    same = (
        header["seeds"] == batch.streams.seeds.tolist()
        and header["robot_ids"] == batch.robot_ids.tolist()
    )
    if not same:
        raise LearnerStateError(
            f"{path}: saved for other robots (seeds/ids differ); resume needs the same robots, "
            "or load with policy_only=True"
        )
    for name, target in batch.runtime.items():
        arr = data.get(f"runtime/{name}")
        if arr is None or arr.shape != target.shape or arr.dtype != target.dtype:
            raise LearnerStateError(f"{path}: runtime array {name!r} missing or of another shape")


def runtime_copy(batch: RobotBatch, *, tables: bool = False) -> RobotBatch:
    """A new batch of the same robots in the same runtime state as `batch`.

    The copy has `batch`'s configuration, seeds, ids and learning flag, its
    runtime arrays (foraging and stage book) and its random streams' position,
    so it acts exactly as `batch` would from here on as long as their tables
    agree. Its learner tables are fresh (untrained, as a new batch starts them),
    or with ``tables=True`` a copy of `batch`'s.
    """
    copy = type(batch)(
        batch.config, batch.geometry, batch.streams.seeds, batch.robot_ids,
        dt=batch.dt, learning=batch.learning,
    )  # fmt: skip
    for name, target in copy.runtime.items():
        target[...] = batch.runtime[name]
    if tables:
        for name, target in copy.learner_arrays().items():
            target[...] = batch.learner_arrays()[name]
    copy.streams.seek(batch.streams.ticks)
    return copy
