"""SQLite results store: round trip, NULL for missing extremes, refusals, CSV export."""

import csv
import math
import sqlite3

import numpy as np
import pytest

from icerisk.campaign.store import ResultStore, export_csv, export_parquet
from icerisk.flight.backend import EXTREME_FIELDS, RunRecord

KEYS = ["icing.eta_final", "pilot.tau_s"]


def record(i, status="ok"):
    extremes = {"v_min_mps": 90.0 + i / 7, "alpha_max_deg": 12.5 - i / 3,
                "stall_exceeded": i % 2 == 0}
    return RunRecord(run_index=i, seed=1000 + i, status=status, reason="" if status == "ok"
                     else "why", wall_time_s=0.5,
                     draws={"icing.eta_final": 0.1 + i / 100, "pilot.tau_s": 0.2},
                     extremes=extremes if status == "ok" else {})


def test_round_trip_and_wal(tmp_path):
    path = tmp_path / "r.sqlite"
    with ResultStore(path, KEYS) as store:
        for i in (3, 0, 1):
            store.add(record(i))
        store.add(record(2, "trim_failed"))
        rows = store.rows()
        assert store.done_indices() == {0, 1, 2, 3}
        assert store.status_counts() == {"ok": 3, "trim_failed": 1}
    assert [r["run_index"] for r in rows] == [0, 1, 2, 3]
    assert rows[1]["v_min_mps"] == 90.0 + 1 / 7  # REAL keeps the double exactly
    assert rows[1]["draw.icing.eta_final"] == 0.11 and rows[0]["stall_exceeded"] == 1
    assert math.isnan(rows[2]["v_min_mps"]) and rows[2]["reason"] == "why"
    assert set(rows[0]) >= set(EXTREME_FIELDS)
    mode = sqlite3.connect(path).execute("PRAGMA journal_mode").fetchone()[0]
    assert mode == "wal"


def test_duplicates_and_foreign_tables_are_refused(tmp_path):
    path = tmp_path / "r.sqlite"
    with ResultStore(path, KEYS) as store:
        store.add(record(0))
        with pytest.raises(sqlite3.IntegrityError):
            store.add(record(0))
    with pytest.raises(ValueError, match=r"^.*r\.sqlite: the runs table has columns \[.*"
                                         r"'draw\.pilot\.tau_s'.*\], this campaign needs "
                                         r"\[[^\]]*\]$") as refused:
        ResultStore(path, ["icing.eta_final"])
    assert "'draw.pilot.tau_s'" not in str(refused.value).split("needs")[1]
    # the same campaign opens its own table again (a resume) and finds its runs
    with ResultStore(path, KEYS) as again:
        assert again.done_indices() == {0}


def test_existing_database_is_opened_read_only(tmp_path):
    from icerisk.campaign.store import open_existing

    with ResultStore(tmp_path / "r.sqlite", KEYS) as store:
        store.add(record(0))
        expected = store.column_names
    db, names = open_existing(tmp_path / "r.sqlite")
    try:
        assert names == expected
        with pytest.raises(sqlite3.OperationalError, match="readonly"):
            db.execute("DELETE FROM runs")
    finally:
        db.close()


def test_column_names_are_quoted_for_sql():
    from icerisk.campaign.store import _quote

    assert _quote("draw.icing.eta_final") == '"draw.icing.eta_final"'
    assert _quote('odd"name') == '"odd""name"'  # SQL doubles an embedded quote


def test_csv_export_has_one_row_per_run(tmp_path):
    path = tmp_path / "r.sqlite"
    with ResultStore(path, KEYS) as store:
        for i in range(5):
            store.add(record(i))
        names = store.column_names
    assert export_csv(path, tmp_path / "out.csv") == 5
    with open(tmp_path / "out.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0]) == names and [int(r["run_index"]) for r in rows] == list(range(5))
    assert float(rows[4]["v_min_mps"]) == 90.0 + 4 / 7 and rows[4]["nz_min_g"] == ""


def test_parquet_export(tmp_path):
    """The Parquet file holds exactly the database's rows (pyarrow: the 'parquet'/'test' extra)."""
    pq = pytest.importorskip("pyarrow.parquet")
    path = tmp_path / "r.sqlite"
    with ResultStore(path, KEYS) as store:
        for i in range(4):
            store.add(record(i))
        store.add(record(4, "trim_failed"))
        expected = store.rows()
        names = store.column_names
    assert export_parquet(path, tmp_path / "out.parquet") == 5
    table = pq.read_table(tmp_path / "out.parquet")
    assert table.column_names == names
    rows = table.to_pylist()
    assert [r["run_index"] for r in rows] == list(range(5))
    for got, want in zip(rows, expected, strict=True):
        for name in names:  # exact: the same doubles; NULL extremes stay missing (None)
            if isinstance(want[name], float) and math.isnan(want[name]):
                assert got[name] is None, name
            else:
                assert got[name] == want[name], name


def test_parquet_without_pyarrow_says_so(tmp_path, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_pyarrow(name, *args, **kwargs):
        if name.startswith("pyarrow"):
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pyarrow)
    with pytest.raises(RuntimeError,
                       match=r"^--parquet needs pyarrow \(pip install 'icerisk\[parquet\]'\)$"):
        export_parquet(tmp_path / "r.sqlite", tmp_path / "out.parquet")


def test_read_ok_extremes_reads_ok_runs_in_order(tmp_path):
    from icerisk.campaign.store import DATABASE, read_ok_extremes

    with ResultStore(tmp_path / DATABASE, KEYS) as store:
        for i in (4, 1, 0):
            store.add(record(i))
        store.add(record(2, "non_finite"))
        limited = record(3)
        limited.extremes.update(v_c_mps=80.0, alpha_c_deg=float("nan"))
        store.add(limited)
    data = read_ok_extremes(tmp_path)
    with ResultStore(tmp_path / DATABASE, KEYS) as store:
        both = record(5)
        both.extremes.update(v_c_mps=81.0, alpha_c_deg=14.5)
        store.add(both)
    assert read_ok_extremes(tmp_path)["alpha_c_deg"][-1] == 14.5  # recorded once: kept
    # runs 0, 1, 3, 4 (run 2 failed), by index; v_c recorded for one run only is kept (NaN
    # elsewhere), alpha_c NULL for every run is left out
    assert data["v_min_mps"] == [90.0, 90.0 + 1 / 7, 90.0 + 3 / 7, 90.0 + 4 / 7]
    assert data["alpha_max_deg"] == [12.5, 12.5 - 1 / 3, 12.5 - 1.0, 12.5 - 4 / 3]
    assert [math.isnan(v) for v in data["v_c_mps"]] == [True, True, False, True]
    assert data["v_c_mps"][2] == 80.0 and set(data) == {"v_min_mps", "alpha_max_deg", "v_c_mps"}


def test_read_columns_reads_every_run_in_order_with_its_types(tmp_path):
    from icerisk.campaign.store import DATABASE, read_columns

    with ResultStore(tmp_path / DATABASE, KEYS) as store:
        for i in (3, 0):
            store.add(record(i))
        store.add(record(1, "ground_impact"))
    cols = read_columns(tmp_path)
    assert cols["run_index"].tolist() == [0, 1, 3] and cols["run_index"].dtype == np.int64
    assert cols["seed"].tolist() == [1000, 1001, 1003]
    assert cols["status"].tolist() == ["ok", "ground_impact", "ok"]
    assert cols["reason"].tolist() == ["", "why", ""]
    assert cols["draw.icing.eta_final"].tolist() == [0.1, 0.11, 0.13]
    # the ground impact has no extremes: NULL read as NaN, the others as stored
    v = cols["v_min_mps"]
    assert v[0] == 90.0 and math.isnan(v[1]) and v[2] == 90.0 + 3 / 7
    # flags are 0/1 integers (0 for a run without extremes)
    assert cols["stall_exceeded"].tolist() == [1, 0, 0]
    assert cols["stall_exceeded"].dtype == np.int64
    with pytest.raises(ValueError, match="no results.sqlite"):
        read_columns(tmp_path / "empty")


def test_missing_databases_and_columns_are_named(tmp_path):
    from icerisk.campaign.store import DATABASE, open_existing, read_ok_extremes

    with pytest.raises(ValueError, match=r"^.+: no results\.sqlite \(not a campaign folder\)$"):
        read_ok_extremes(tmp_path)
    with pytest.raises(FileNotFoundError, match=r"^.+absent\.sqlite: no results database$"):
        open_existing(tmp_path / "absent.sqlite")
    sqlite3.connect(tmp_path / "empty.sqlite").close()
    with pytest.raises(ValueError,
                       match=r"empty\.sqlite: no runs table \(not a campaign results database\)$"):
        open_existing(tmp_path / "empty.sqlite")
    db = sqlite3.connect(tmp_path / DATABASE)
    db.execute("CREATE TABLE runs (run_index INTEGER, status TEXT, v_min_mps REAL)")
    db.close()
    with pytest.raises(ValueError,
                       match=r"^.+results\.sqlite: table 'runs' has no column 'alpha_max_deg'$"):
        read_ok_extremes(tmp_path)


def test_record_that_does_not_fit_the_table_is_refused(tmp_path):
    with ResultStore(tmp_path / "r.sqlite", ["icing.eta_final"]) as store:
        with pytest.raises(ValueError, match=r"record of run 0 does not match the table "
                                             r"\(columns differing: \['draw.pilot.tau_s'\]\)"):
            store.add(record(0))
        assert store.done_indices() == set()
