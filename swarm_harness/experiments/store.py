"""The results store: one row per finished run, in Parquet, safe to interrupt.

Layout of a results directory::

    results.parquet      the compacted results (one row per run)
    parts/<task>.parquet one file per finished work item, written atomically
                         (to a temporary name, then renamed), so a sweep killed
                         at any moment leaves only whole files behind

Reading takes the union of both, one row per run id. `compact` folds the
parts into results.parquet (sorted by run id, so the file is reproducible)
and removes them.

Every file is checked as it is read (issue 25): one that is not Parquet, is
truncated or damaged, lacks a column every store has had, or holds values no
run can produce raises `StoreError`, one line naming the file and what is
wrong, before anything of the store is written.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from swarm_contracts.configio import ConfigError

__all__ = ["ARMS", "SCHEMA", "ResultStore", "StoreError", "arm_value", "long_rows"]


class StoreError(ConfigError):
    """A results file that cannot be read as one: the message names it and says why."""


_ARM = (
    ("completed", pa.int64()),
    ("total_c_s", pa.float64()),
    ("total_p_s", pa.float64()),
    ("c_fraction", pa.float64()),
    ("mean_reward", pa.float64()),
)
"""The stage statistics of an evaluation arm (see SCHEMA)."""
ARMS = ("learned", "fresh", "oracle")
"""The evaluation arms of a learning run: the learned tables (unprefixed columns),
fresh tables (``fresh_``) and the oracle bound (``oracle_``)."""
FRESH_COLUMNS = ("fresh_pucks", "fresh_stages", *(f"fresh_{name}" for name, _ in _ARM))
"""The control arm's columns: null for non-learning methods and in older stores."""
ORACLE_COLUMNS = ("oracle_pucks", "oracle_stages", *(f"oracle_{name}" for name, _ in _ARM))
"""The oracle arm's columns: null for non-learning methods and in stores before issue 23."""


def _arm_columns(prefix: str) -> list[tuple[str, pa.DataType]]:
    return [
        (f"{prefix}_{name}", kind)
        for name, kind in (("pucks", pa.int64()), ("stages", pa.int64()), *_ARM)
    ]


SCHEMA = pa.schema(
    [
        ("run_id", pa.string()),
        ("arena", pa.string()),
        ("robots", pa.int32()),
        ("method", pa.string()),
        ("reward", pa.string()),
        ("actions", pa.string()),
        ("seed", pa.int64()),
        ("learning_hours", pa.float64()),
        ("evaluation_minutes", pa.float64()),
        ("curve_window_minutes", pa.float64()),
        ("world", pa.string()),
        ("robot", pa.string()),
        ("reading", pa.string()),
        ("pucks", pa.int64()),
        ("pucks_learning", pa.int64()),
        ("stages", pa.int64()),
        ("mean_c_s", pa.float64()),
        ("mean_p_s", pa.float64()),
        *_ARM,
        *_arm_columns("fresh"),
        *_arm_columns("oracle"),
        ("learning_stages", pa.int64()),
        ("learner_states", pa.int64()),
        ("learner_bytes", pa.int64()),
        ("curve", pa.list_(pa.int32())),
        ("wall_seconds", pa.float64()),
        ("code_version", pa.string()),
        ("config_hash", pa.string()),
    ]
)
"""Columns of a results row.

pucks: delivered during the evaluation phase (the paper's metric).
pucks_learning: delivered during the learning phase.
reading: the (first) reading of the experiment that asked for the run.
stages, mean_c_s, mean_p_s: collision stages begun in the evaluation phase
(all robots), their mean collision time C and productive time P in seconds
(NaN when no stage completed); completed: stages completed (C and P known);
total_c_s, total_p_s: their summed C and P, s; c_fraction: C / (C + P);
mean_reward: mean reward per completed stage. fresh_*: the same for the
evaluation of learning methods run again with fresh (untrained) tables from
the same world and robot state (null for non-learning methods). oracle_*: the
same for the oracle arm, every asked learner voting dynamic window's choice
(`swarm_harness.experiments.oracle`; null for non-learning methods and in
stores made before it existed). A row holds its run's three arms side by
side; `arm_value` reads a column of one arm, and `long_rows` gives one row
per (run, arm) with an ``arm`` key.
learning_stages: stages in the learning phase (the warm-up for non-learners).
learner_states / learner_bytes: stored states and bytes of learner state per
robot. curve: pucks delivered per learning-curve window of the learning phase
(whole windows only; the warm-up's for non-learning methods). wall_seconds: the
batch's wall time divided by its runs (differs between identical runs).
code_version: the code that made the row (git commit, or the package version);
config_hash: a hash of the run's resolved world and robot configurations.
Stores written before a column existed read it as null.
"""

LATER_COLUMNS = (
    "reading", "completed", "total_c_s", "total_p_s", "c_fraction", "mean_reward",
    *FRESH_COLUMNS, *ORACLE_COLUMNS, "code_version", "config_hash",
)  # fmt: skip
"""Columns added after the first stores were written: those read them as null."""
REQUIRED_COLUMNS = tuple(name for name in SCHEMA.names if name not in LATER_COLUMNS)
"""Columns every results file has had: a file without one is damaged or foreign."""
PROVENANCE_COLUMNS = ("wall_seconds", "code_version")
RESULT_COLUMNS = tuple(name for name in SCHEMA.names if name not in PROVENANCE_COLUMNS)
"""Columns that are a deterministic function of the run's settings."""


def arm_value(row: dict, arm: str, column: str = "pucks") -> object:
    """`column` of `arm` (learned, fresh, oracle) in a store row; None where the arm was
    not run (a non-learning method, or a store made before the arm existed)."""
    if arm not in ARMS:
        raise ValueError(f"arm must be one of {ARMS}, got {arm!r}")
    return row.get(column if arm == "learned" else f"{arm}_{column}")


def long_rows(rows: Sequence[dict]) -> list[dict]:
    """One dict per (run, arm that was run): the run's settings, ``arm``, and that arm's
    evaluation columns unprefixed (pucks, stages, completed, ..., mean_reward)."""
    names = ("pucks", "stages", *(name for name, _ in _ARM))
    prefixed = {f"{arm}_{name}" for arm in ARMS[1:] for name in names}
    out = []
    for row in rows:
        base = {k: v for k, v in row.items() if k not in prefixed and k not in names}
        for arm in ARMS:
            if arm_value(row, arm) is not None:
                out.append({**base, "arm": arm, **{n: arm_value(row, arm, n) for n in names}})
    return out


class ResultStore:
    """The results of one sweep, in directory `root`."""

    def __init__(self, root: str | os.PathLike[str]) -> None:
        self.root = Path(root)
        self.parts = self.root / "parts"
        self.main = self.root / "results.parquet"

    def append(self, rows: Sequence[dict], name: str) -> Path:
        """Write `rows` (dicts with every SCHEMA column) as part `name`, atomically."""
        missing = [i for i, row in enumerate(rows) if not row.get("run_id")]
        if missing or not rows:
            raise ValueError(f"part {name}: rows {missing or 'none'} have no run_id")
        self.parts.mkdir(parents=True, exist_ok=True)
        table = pa.Table.from_pylist(list(rows), schema=SCHEMA)
        final = self.parts / f"{name}.parquet"
        temporary = self.parts / f".{name}.parquet.tmp"
        pq.write_table(table, temporary)
        os.replace(temporary, final)
        return final

    def _files(self) -> list[Path]:
        if self.root.exists() and not self.root.is_dir():
            raise StoreError(f"{self.root}: not a results directory (a file)")
        for path, want in ((self.main, "a file"), (self.parts, "a directory")):
            if path.exists() and path.is_dir() != (path == self.parts):
                raise StoreError(f"{path}: a results store has {want} here")
        files = [self.main] if self.main.exists() else []
        if self.parts.exists():
            files += sorted(self.parts.glob("*.parquet"))
        return files

    def _read(self, path: Path, columns: list[str] | None = None) -> pa.Table:
        """`path`'s rows (all SCHEMA columns, or `columns`), checked (see the module docstring)."""
        try:
            names = pq.read_schema(path).names
            missing = [name for name in REQUIRED_COLUMNS if name not in names]
            if missing:
                raise StoreError(f"{path}: lacks the column(s) {', '.join(missing)}: "
                                 "not a results file of this project, or damaged")  # fmt: skip
            table = pq.read_table(path, schema=SCHEMA, columns=columns)
        except StoreError:
            raise
        except (OSError, pa.ArrowException) as error:  # not Parquet, truncated, bad bytes
            raise StoreError(f"{path}: not a readable results file: {error}") from None
        _check_values(path, table)
        return table

    def table(self) -> pa.Table:
        """Every finished run, one row per run id, sorted by run id."""
        tables = [self._read(path) for path in self._files()]
        if not tables:
            return SCHEMA.empty_table()
        table = pa.concat_tables(tables)
        # A run finished twice (two sweeps into one directory) is kept once: the
        # rows are equal except for the wall time.
        ids = table.column("run_id").to_pylist()
        first: dict[str, int] = {}
        for index, run_id in enumerate(ids):
            first.setdefault(run_id, index)
        order = sorted(first.values(), key=lambda i: ids[i])
        return table.take(pa.array(order, pa.int64()))

    def finished(self) -> set[str]:
        """Ids of the finished runs."""
        ids: set[str] = set()
        for path in self._files():
            ids.update(self._read(path, ["run_id"]).column(0).to_pylist())
        return ids

    def versions(self) -> set[str | None]:
        """The code versions of the stored rows (None: a row without one, e.g. an old store)."""
        found: set[str | None] = set()
        for path in self._files():
            found.update(self._read(path, ["code_version"]).column(0).to_pylist())
        return found

    def rows(self) -> list[dict]:
        """Every finished run as a dict per row."""
        return self.table().to_pylist()

    def compact(self) -> int:
        """Fold the parts into results.parquet; returns the number of rows."""
        table = self.table()
        if table.num_rows == 0:
            return 0
        self.root.mkdir(parents=True, exist_ok=True)
        temporary = self.root / ".results.parquet.tmp"
        pq.write_table(table, temporary)
        os.replace(temporary, self.main)
        for path in sorted(self.parts.glob("*.parquet")) if self.parts.exists() else ():
            path.unlink()
        return table.num_rows


_AT_LEAST = {"robots": 1, "seed": 0, "pucks": 0, "pucks_learning": 0, "stages": 0}
"""Columns whose values no run makes smaller (a null is an older store's, or a
non-learning method's)."""


def _check_values(path: Path, table: pa.Table) -> None:
    """StoreError for a row no run can produce: no run id, or a count out of range."""
    names = set(table.column_names)
    if "run_id" in names and table.column("run_id").null_count:
        raise StoreError(f"{path}: {table.column('run_id').null_count} row(s) without a run id")
    for name, low in _AT_LEAST.items():
        if name in names and table.num_rows:
            smallest = pc.min(table.column(name)).as_py()
            if smallest is not None and smallest < low:
                raise StoreError(f"{path}: column {name} holds {smallest}, below {low}")
