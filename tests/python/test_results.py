# SPDX-License-Identifier: MIT
"""A results folder as one table: settings as columns, old files (settings only in metadata) too."""

import json

import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq
import pytest

import ussr.results
from ussr.learning.trial import TrialSpec, run_trial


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
    with pytest.warns(ussr.results.ResultsWarning):  # no manifest, so no checksums
        t = ussr.results.load(folder.parent)
    assert set(zip(t.column("seed").to_pylist(), t.column("strategy").to_pylist())) == {
        (1, "accelerated"),
        (2, "random"),
    }
    with pytest.warns(ussr.results.ResultsWarning):
        df = ussr.results.load_pandas(folder.parent)
    means = df[df.module == -1].groupby("strategy").reward.mean()
    assert set(means.index) == {"accelerated", "random"} and (means > 0).all()


@pytest.mark.filterwarnings("ignore::ussr.learning.store.ResultsWarning")  # no manifest here
def test_load_names_the_bad_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no trial files"):
        ussr.results.load(tmp_path)
    (tmp_path / "broken.parquet").write_bytes(b"not parquet")
    with pytest.raises(ValueError, match="broken.parquet: not a readable Parquet file"):
        ussr.results.load(tmp_path)
    pq.write_table(pa.table({"x": [1]}), tmp_path / "broken.parquet")
    with pytest.raises(ValueError, match="broken.parquet: not a ussr trial file"):
        ussr.results.load(tmp_path)


def _silently_corrupt(path):
    """Flip one byte in the middle of a Parquet file so that it still reads, with other values."""
    data, good = path.read_bytes(), pq.read_table(path)
    for i in range(len(data) // 2, len(data)):
        b = bytearray(data)
        b[i] ^= 0x01
        path.write_bytes(b)
        try:
            if not pq.read_table(path).equals(good):
                return
        except (OSError, pa.ArrowException):
            pass
    raise AssertionError("no silent corruption found")


def test_a_trial_file_that_does_not_match_its_checksum_is_an_error_naming_it(tmp_path):
    from ussr import sweeps
    from ussr.learning import report

    specs = [TrialSpec("sum", "two-wheeler", seed=s, minutes=0.1, period=1.5) for s in (1, 2)]
    paths, failed = sweeps.run(specs, tmp_path, workers=1, progress=False)
    assert not failed and len(paths) == 2
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert sorted(manifest["checksums"]) == [f"trials/{s.key}.parquet" for s in specs]
    assert ussr.results.load(tmp_path).num_rows > 0  # checked, no warning (warnings are errors here)
    _silently_corrupt(paths[1])
    with pytest.raises(ussr.results.ResultsError, match=f"{paths[1].name}: corrupt: its SHA-256"):
        ussr.results.load(tmp_path)
    with pytest.raises(ussr.results.ResultsError, match=f"{paths[1].name}: corrupt"):
        report.load_trial(paths[1])  # what the experiments' reports read
    report.load_trial(paths[0])
    (tmp_path / "trials" / "extra.parquet").write_bytes(paths[0].read_bytes())
    with pytest.raises(ussr.results.ResultsError, match="extra.parquet: no checksum for it"):
        ussr.results.load(tmp_path / "trials")


def test_a_directory_without_checksums_loads_with_a_warning(tmp_path):
    folder = _trials(tmp_path)  # trial files written by hand: no manifest
    with pytest.warns(ussr.results.ResultsWarning, match="no checksums"):
        assert ussr.results.load(folder.parent).num_rows > 0
