"""pendular.read_series on a dem run's series.csv."""
import numpy as np
import pytest

import pendular


def test_read_series_gives_one_float_field_per_column(tmp_path):
    (tmp_path / "series.csv").write_text("step,time,p\n0,0,1.5\n100,1e-05,nan\n")
    s = pendular.read_series(tmp_path)
    assert s.dtype.names == ("step", "time", "p")
    assert s["step"].tolist() == [0.0, 100.0]
    assert s["p"][0] == 1.5 and np.isnan(s["p"][1])


def test_read_series_names_the_line_of_a_ragged_row(tmp_path):
    (tmp_path / "series.csv").write_text("step,time\n0,0\n1\n")
    with pytest.raises(ValueError, match=r"series.csv:3: 1 values"):
        pendular.read_series(tmp_path / "series.csv")
