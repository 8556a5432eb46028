# SPDX-License-Identifier: MIT
"""A results folder as one table: settings as columns, old files (settings only in metadata) too."""

import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq
import pytest

import ussr.results
from ussr.experiments.trial import TrialSpec, run_trial


def _trials(tmp_path):
    folder = tmp_path / "res" / "trials"
    folder.mkdir(parents=True)
    for seed, strategy in ((1, "accelerated"), (2, "random")):
        spec = TrialSpec("demo", "two-wheeler", strategy=strategy, seed=seed, minutes=0.5, tags=(("c", "x1"),))
        pq.write_table(run_trial(spec), folder / f"{spec.key}.parquet")
    return folder


def test_trial_tables_carry_their_settings_so_a_folder_is_one_dataset(tmp_path):
    folder = _trials(tmp_path)
    table = ds.dataset(folder, format="parquet").to_table()  # plain pyarrow, no ussr code
    assert set(table.column("strategy").to_pylist()) == {"accelerated", "random"}
    assert set(table.column("seed").to_pylist()) == {1, 2}
    assert set(table.column("tag_c").to_pylist()) == {"x1"}
    assert set(table.column("reward_mode").to_pylist()) == {"radio"}
    assert table.column("reward").type == pa.float64()  # the reward itself keeps its name


def test_load_reads_old_files_whose_settings_are_only_metadata(tmp_path):
    folder = _trials(tmp_path)
    for f in folder.glob("*.parquet"):  # an old-style file: the setting columns dropped
        t = pq.read_table(f)
        keep = [n for n in t.column_names if n in ("iteration", "time", "reward", "module", "action")]
        pq.write_table(t.select(keep).replace_schema_metadata(t.schema.metadata), f)
    t = ussr.results.load(folder.parent)
    assert set(zip(t.column("seed").to_pylist(), t.column("strategy").to_pylist())) == {(1, "accelerated"),
                                                                                         (2, "random")}
    df = ussr.results.load_pandas(folder.parent)
    means = df[df.module == -1].groupby("strategy").reward.mean()
    assert set(means.index) == {"accelerated", "random"} and (means > 0).all()


def test_load_names_the_bad_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no trial files"):
        ussr.results.load(tmp_path)
    (tmp_path / "broken.parquet").write_bytes(b"not parquet")
    with pytest.raises(ValueError, match="broken.parquet: not a readable Parquet file"):
        ussr.results.load(tmp_path)
    pq.write_table(pa.table({"x": [1]}), tmp_path / "broken.parquet")
    with pytest.raises(ValueError, match="broken.parquet: not a ussr trial file"):
        ussr.results.load(tmp_path)
