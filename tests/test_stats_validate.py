"""Values outside physical ranges are refused with their row and column (validate_extremes)."""

import csv

import numpy as np
import pytest

from icerisk.cli.main import main
from icerisk.stats import analysis
from icerisk.stats.describe import SampleError, validate_extremes


def _columns(n=40):
    rng = np.random.default_rng(0)
    return {"v_min_mps": rng.uniform(90, 110, n), "alpha_max_deg": rng.uniform(5, 12, n)}


@pytest.mark.parametrize("column,value,message", [
    ("v_min_mps", 1e300, "value 1e+300 is outside its physical range; 'v_min_mps' must be > 0"),
    ("v_min_mps", -95.0, "'v_min_mps' must be > 0 and <= 400 (m/s)"),
    ("v_min_mps", 0.0, "'v_min_mps' must be > 0"),
    ("alpha_max_deg", 181.0, "'alpha_max_deg' must be >= -180 and <= 180 (deg)"),
    ("alpha_max_deg", -180.5, "'alpha_max_deg' must be >= -180"),
    ("alpha_max_deg", np.nan, "column 'alpha_max_deg': is not a number (missing or NaN)"),
])
def test_out_of_range_value_is_refused_with_row_and_column(column, value, message):
    cols = _columns()
    cols[column][6] = value
    with pytest.raises(SampleError) as info:
        validate_extremes(cols, "runs.csv")
    text = str(info.value)
    assert text.startswith("runs.csv: row 7, column") and message in text, text


def test_limits_are_checked_and_edges_accepted():
    cols = _columns()
    cols["alpha_max_deg"][0], cols["v_min_mps"][0] = 180.0, 400.0  # inclusive upper ends
    cols["v_c_mps"] = np.full(40, 80.0)
    cols["alpha_c_deg"] = np.full(40, 14.0)
    validate_extremes(cols, "x")
    cols["alpha_c_deg"][39] = 95.0
    with pytest.raises(SampleError, match="line 41, column 'alpha_c_deg'"):
        validate_extremes(cols, "x", rows=range(2, 42), row_name="line")
    with pytest.raises(SampleError, match="column 'alpha_max_deg' is missing"):
        validate_extremes({"v_min_mps": [1.0]}, "x")


def test_analysis_refuses_an_overflowing_speed_before_any_fit():
    cols = _columns(60)
    cols["v_min_mps"][10] = 1e300  # once ran with overflow warnings and gave level A
    with pytest.raises(SampleError, match="row 11, column 'v_min_mps'"):
        analysis.analyze(cols["v_min_mps"], cols["alpha_max_deg"], 80.0, 14.0)


def test_analyze_command_names_the_csv_line(tmp_path, capsys):
    cols = _columns()
    cols["v_min_mps"][4] = 1e300
    path = tmp_path / "runs.csv"
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        w.writerows(zip(*cols.values(), strict=True))
    rc = main(["analyze", str(path), "--out", str(tmp_path / "out"), "--v-c-mps", "80",
               "--alpha-c-deg", "14"])
    err = capsys.readouterr().err
    # the CSV reader (icerisk.results) names the file, column and line (header is line 1)
    assert rc == 2 and "runs.csv: column 'v_min_mps', row 6: 1e+300 is outside" in err, err
    assert not (tmp_path / "out").exists()
