"""The committed results stores read with pandas, as results/README.md shows."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq

STORE = Path(__file__).resolve().parents[2] / "results" / "readings" / "results.parquet"


def test_the_documented_pandas_recipe_runs() -> None:
    runs = pd.read_parquet(STORE)
    assert len(runs) == pq.read_metadata(STORE).num_rows > 0
    defaults = runs[runs.reading == "defaults"]
    table = defaults.groupby(["arena", "method", "robots"])[["pucks", "fresh_pucks"]].mean()
    assert table.loc[("arena1", "modular", 28), "pucks"] > 0
    # learners have a fresh-table arm, fixed methods none
    assert table.loc[("arena1", "modular", 28), "fresh_pucks"] > 0
    assert pd.isna(table.loc[("arena1", "dynamic_window", 28), "fresh_pucks"])
    windows = runs.explode("curve")
    assert len(windows) >= len(runs)
