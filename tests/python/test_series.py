"""pendular.read_series on a dem run's series.csv."""
import warnings

import numpy as np
import pytest

import pendular

HEADER = "step,time,stage,p\n"
ROWS = "0,0,0,1.5\n100,1e-05,0,nan\n"


@pytest.mark.parametrize("where", [lambda d: d, lambda d: d / "series.csv"],
                         ids=["run_directory", "series_file"])
def test_read_series_gives_one_float_field_per_column(tmp_path, where):
    (tmp_path / "series.csv").write_text(HEADER + ROWS)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a complete file gives no warning
        s = pendular.read_series(where(tmp_path))
    assert s.dtype.names == ("step", "time", "stage", "p")
    assert s["step"].tolist() == [0.0, 100.0]
    assert s["p"][0] == 1.5 and np.isnan(s["p"][1])


def test_a_series_file_under_another_name_is_read(tmp_path):
    (tmp_path / "copy.csv").write_text(HEADER + ROWS)
    assert pendular.read_series(tmp_path / "copy.csv").size == 2


def test_a_header_without_rows_gives_an_empty_array(tmp_path):
    (tmp_path / "series.csv").write_text(HEADER)
    s = pendular.read_series(tmp_path)
    assert s.size == 0 and s.dtype.names == ("step", "time", "stage", "p")


# A last line without its newline: a row being written, or cut off by an interrupted run.
@pytest.mark.parametrize("tail", ["200,2e-05", "200,2e-05,0,3.2", "2", "200,2e-05,0,3.25e"],
                         ids=["fewer_fields", "all_fields", "one_character", "cut_in_a_number"])
def test_an_unterminated_last_line_is_dropped_with_a_warning(tmp_path, tail):
    (tmp_path / "series.csv").write_text(HEADER + ROWS + tail)
    with pytest.warns(RuntimeWarning, match=r"series.csv:4: dropped the last line, which has no "
                                            r"newline"):
        s = pendular.read_series(tmp_path)
    assert s["step"].tolist() == [0.0, 100.0]


@pytest.mark.parametrize("text, message", [
    (HEADER + "0,0,0\n100,0,0,1\n", r"series.csv:2: 3 values, the header has 4"),
    (HEADER + ROWS + "200,2e-05\n", r"series.csv:4: 2 values, the header has 4"),
    (HEADER + "0,0,0,1\n\n100,0,0,1\n", r"series.csv:3: 0 values, the header has 4"),
    (HEADER + "0,0,0,1\n100,0,0,abc\n", r"series.csv:3: column 'p': 'abc' is not a number"),
    (HEADER + "0,0,0,\n", r"series.csv:2: column 'p': '' is not a number"),
    (HEADER + ROWS + "2x0,2e-05,0,1", None),  # the unterminated tail is dropped, not parsed
    ("a,b\n1,2\n", r"series.csv:1: not a dem series: the header starts 'a,b', a dem series.csv "
                   r"starts 'step,time,stage'"),
    ("step,time,stage,p,p\n", r"series.csv:1: column 'p' appears twice"),
    ("step,time,sta", r"series.csv:1: the header has no newline"),
    ("", r"series.csv: empty file, not a dem series"),
    (b"step,time,stage\n\xff\n", r"series.csv: not a dem series \(not UTF-8 text"),
], ids=["short_row_inside", "short_row_terminated_at_the_end", "empty_line_inside",
        "word_in_a_cell", "empty_cell", "bad_unterminated_tail_is_dropped", "another_csv",
        "duplicate_column", "cut_off_header", "empty_file", "binary_file"])
def test_a_malformed_series_names_the_file_and_line(tmp_path, text, message):
    file = tmp_path / "series.csv"
    file.write_bytes(text if isinstance(text, bytes) else text.encode())
    if message is None:
        with pytest.warns(RuntimeWarning, match="dropped the last line"):
            assert pendular.read_series(tmp_path).size == 2
        return
    with pytest.raises(ValueError, match=message):
        pendular.read_series(file)


def test_a_missing_series_names_the_path(tmp_path):
    with pytest.raises(FileNotFoundError, match="series.csv"):
        pendular.read_series(tmp_path)
