"""pendular.Table and generate_table against the bridgegen CLI's table and query."""
import csv
import math
import subprocess

import numpy as np
import pytest

import pendular


def cli_query(bridgegen, table, tmp_path, points):
    src, dst = tmp_path / "q.csv", tmp_path / "qout.csv"
    with open(src, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["ratio", "theta", "suction", "gap"])
        w.writerows(points)
    subprocess.run([str(bridgegen), "query", "--table", str(table), "--input", str(src), "--output",
                    str(dst)], check=False, capture_output=True)
    with open(dst, newline="") as f:
        return list(csv.DictReader(f))


def test_table_knows_its_angles_and_ranges(small_table):
    t = pendular.Table(small_table)
    assert t.thetas == pytest.approx([0.0, 30.0], abs=1e-12)
    r = t.ranges[0]
    assert r["ratio"][0] == 1.0 and r["ratio"][1] == pytest.approx(2.0)
    assert r["suction"] == pytest.approx((1.0, 100.0))


def test_query_gives_the_cli_values_bit_for_bit(bridgegen, small_table, tmp_path):
    rng = np.random.default_rng(3)
    pts = [(float(a), th, float(s), float(d)) for a, s, d in
           zip(rng.uniform(1, 2, 40), rng.uniform(1, 100, 40), rng.uniform(-0.03, 0.4, 40))
           for th in (0.0,)]
    pts += [(1.5, 30.0, 10.0, 0.01), (3.0, 30.0, 10.0, 0.01), (1.5, 0.0, 10.0, 50.0)]
    rows = cli_query(bridgegen, small_table, tmp_path, pts)
    r = pendular.Table(small_table).query(*np.array(pts).T)
    assert list(r["status"]) == [row["status"] for row in rows]
    for k, row in enumerate(rows):
        for name in pendular.FIELDS:
            expected = float(row[name]) if row[name] != "" else math.nan
            assert (math.isnan(expected) and math.isnan(r[name][k])) or r[name][k] == expected


def test_force_path_gives_the_query_force_bit_for_bit(small_table):
    t = pendular.Table(small_table)
    rng = np.random.default_rng(5)
    n = 5000
    args = (rng.uniform(1, 2, n), 30.0, rng.uniform(1, 100, n), rng.uniform(-0.04, 0.5, n))
    f = t.force(*args, threads=2)
    q = t.query(*args, fields=["force"])
    assert np.array_equal(f, q["force"], equal_nan=True)
    assert np.array_equal(np.isnan(f), q["status"] != "ok")


def test_table_interpolates_the_exact_solution_within_its_accuracy(small_table):
    t = pendular.Table(small_table)
    q = t.query(1.3, 30.0, 20.0, 0.02)
    exact = pendular.solve(1.3, 30.0, 20.0, 0.02)
    assert q["status"] == "ok"
    assert q["force"] == pytest.approx(exact["force"], rel=1e-4)  # coarse preset
    assert q["volume"] == pytest.approx(exact["volume"], rel=1e-3)


def test_query_statuses_name_what_happened(small_table):
    t = pendular.Table(small_table)
    r = t.query([1.5, 5.0, 1.5], 0.0, 10.0, [50.0, 0.01, -0.09])
    assert list(r["status"]) == ["no_bridge", "out_of_range", "gap_below_range"]
    assert np.isfinite(r["rupture_gap"][0]) and math.isnan(r["force"][0])


def test_generate_table_writes_a_table_the_cli_reads(tmp_path, bridgegen):
    path = tmp_path / "gen.h5"
    pendular.generate_table(path, thetas=[10], preset="coarse", ratio_max=1.5, suction_min=5,
                            suction_max=50, progress=False, threads=2)
    info = subprocess.run([str(bridgegen), "info", str(path)], capture_output=True, text=True)
    assert info.returncode == 0, info.stderr
    t = pendular.Table(path)
    assert t.thetas == pytest.approx([10.0])
    q = t.query(1.2, 10, 20, 0.01)
    assert q["force"] == pytest.approx(pendular.solve(1.2, 10, 20, 0.01)["force"], rel=1e-4)


@pytest.mark.parametrize("call, error, message", [
    (lambda t: t.query(1.5, 45.0, 10.0, 0.01), ValueError, r"theta = 45 is not in the table"),
    (lambda t: t.query(1.5, 0.0, 10.0, 0.01, fields=["forse"]), ValueError,
     r"fields\[0\] = 'forse' is not a quantity; allowed: delta1,"),
    (lambda t: t.force(1.5, 0.0, 10.0, 0.01, threads=5000), ValueError, "threads = 5000"),
], ids=["theta_not_in_the_table", "unknown_field", "threads_above_1024"])
def test_bad_table_calls_raise_naming_the_parameter(small_table, call, error, message):
    with pytest.raises(error, match=message):
        call(pendular.Table(small_table))


def test_a_missing_table_file_is_an_error_naming_it(tmp_path):
    with pytest.raises(RuntimeError, match="nothing.h5"):
        pendular.Table(tmp_path / "nothing.h5")


def test_generate_table_rejects_bad_options(tmp_path):
    with pytest.raises(ValueError, match="ratio_max"):
        pendular.generate_table(tmp_path / "x.h5", ratio_max=0.5, progress=False)
    with pytest.raises(ValueError, match="preset"):
        pendular.generate_table(tmp_path / "x.h5", preset="huge", progress=False)


# (ratio, theta, suction, gap): bridges, and beyond rupture (no_bridge) where only d_rupt exists.
QUERY_POINTS = np.array([(1.5, 30.0, 25.0, 0.01), (1.2, 30.0, 5.0, 0.05), (1.5, 0.0, 10.0, 50.0),
                         (1.8, 0.0, 80.0, -0.02)]).T


@pytest.mark.parametrize("fields", [["force"], ["volume", "delta1"], ["rupture_gap"],
                                    ["mu_gamma_axial", "force"]],
                         ids=["force_alone", "two_fields", "rupture_gap_alone", "tensor_and_force"])
def test_query_of_some_fields_returns_them_and_the_true_rupture_gap(small_table, fields):
    t = pendular.Table(small_table)
    every = t.query(*QUERY_POINTS)
    some = t.query(*QUERY_POINTS, fields=fields)
    assert set(some) == set(fields) | {"rupture_gap", "status"}
    assert np.array_equal(some["status"], every["status"])
    assert np.all(np.isfinite(some["rupture_gap"]))
    for name in set(fields) | {"rupture_gap"}:
        assert np.array_equal(some[name], every[name], equal_nan=True), name


@pytest.mark.parametrize("fields, error, message", [
    ([], ValueError, r"fields = \[\] names no quantity; allowed: None .* a non-empty list"),
    ((), ValueError, r"fields = \[\] names no quantity"),
    ("force", TypeError, "fields must be None or a list of quantity names"),
    (["force", 3], TypeError, r"fields\[1\] must be a str"),
    (["force", "all"], ValueError, r"fields\[1\] = 'all' is not a quantity"),
], ids=["empty_list", "empty_tuple", "a_bare_string", "a_number_in_the_list", "all_is_not_a_name"])
def test_query_refuses_fields_that_name_no_quantity(small_table, fields, error, message):
    with pytest.raises(error, match=message):
        pendular.Table(small_table).query(1.5, 30.0, 25.0, 0.01, fields=fields)


def query_force(t, *args):
    return t.query(*args, fields=["force"])


def batched_force(t, *args):
    return t.force(*args)


# What `bridgegen query` refuses (the solver's ranges, NaN, a gap below -0.1): a ValueError
# naming the parameter and the allowed range, from query and from the force path alike.
@pytest.mark.parametrize("lookup", [query_force, batched_force], ids=["query", "force"])
@pytest.mark.parametrize("point, message", [
    ((math.nan, 30.0, 25.0, 0.01), r"ratio = nan is outside the allowed range \[1, 1000\]"),
    ((0.5, 30.0, 25.0, 0.01), r"ratio = 0.5 is outside the allowed range \[1, 1000\]"),
    ((1.5, math.nan, 25.0, 0.01), r"theta = nan is outside the allowed range \[0, 80\]"),
    ((1.5, 30.0, math.nan, 0.01), r"suction = nan is outside the allowed range \[0, 1e5\]"),
    ((1.5, 30.0, 2e5, 0.01), r"suction = 200000 is outside the allowed range \[0, 1e5\]"),
    ((1.5, 30.0, 25.0, math.nan), r"gap = nan is outside the allowed range \[-0.1, inf\)"),
    ((1.5, 30.0, 25.0, math.inf), r"gap = inf is outside the allowed range \[-0.1, inf\)"),
    ((1.5, 30.0, 25.0, -0.5), r"gap = -0.5 is outside the allowed range \[-0.1, inf\)"),
    (([1.5, 1.2, math.nan], 30.0, 25.0, 0.01), r"ratio\[2\] = nan is outside the allowed range"),
    ((1.5, 30.0, 25.0, [0.01, -0.2]), r"gap\[1\] = -0.2 is outside the allowed range"),
    ((1.5, 30.0, 25.0, [0.01] * 9000 + [math.nan] + [0.01] * 999),
     r"gap\[9000\] = nan is outside the allowed range"),
], ids=["ratio_nan", "ratio_below_1", "theta_nan", "suction_nan", "suction_above_1e5", "gap_nan",
        "gap_inf", "gap_below_minus_0.1", "array_names_the_index", "gap_array_names_the_index",
        "a_later_chunk_names_the_index"])
def test_lookups_refuse_what_bridgegen_query_refuses(small_table, lookup, point, message):
    with pytest.raises(ValueError, match=message):
        lookup(pendular.Table(small_table), *point)


# Valid points the table does not cover keep their status; the force path gives NaN there.
@pytest.mark.parametrize("point, status", [
    ((1.5, 0.0, 10.0, 50.0), "no_bridge"),
    ((3.0, 30.0, 25.0, 0.01), "out_of_range"),
    ((1.5, 30.0, 500.0, 0.01), "out_of_range"),
    ((1.5, 0.0, 10.0, -0.09), "gap_below_range"),
], ids=["beyond_rupture", "ratio_above_the_table", "suction_above_the_table",
        "gap_deeper_than_the_table"])
def test_valid_points_outside_the_table_keep_their_status(small_table, point, status):
    t = pendular.Table(small_table)
    assert t.query(*point)["status"] == status
    assert math.isnan(t.force(*point))


def small_generation(path):
    pendular.generate_table(path, thetas=[10], preset="coarse", ratio_max=1.2, suction_min=5,
                            suction_max=10, progress=True, threads=1)


# An output that cannot be written is refused before the solving (no progress bar printed).
@pytest.mark.parametrize("target, message", [
    (lambda d: d, r"path = '.*' is a directory; name the file, e.g. '.*/bridge_table.h5'"),
    (lambda d: d / "missing" / "t.h5",
     r"path = '.*t.h5': its directory '.*missing' does not exist"),
    (lambda d: d / "plain_file" / "t.h5", r"'.*plain_file' is not a directory"),
], ids=["a_directory", "a_missing_directory", "a_file_as_directory"])
def test_generate_table_checks_its_output_before_solving(tmp_path, capfd, target, message):
    (tmp_path / "plain_file").write_text("")
    with pytest.raises(ValueError, match=message):
        small_generation(target(tmp_path))
    assert capfd.readouterr().err == ""


def test_generate_table_refuses_a_directory_it_cannot_write(tmp_path, capfd, monkeypatch):
    # The tests run as root, for whom every directory is writable: os.access says no here.
    real_access = pendular._args.os.access
    monkeypatch.setattr(pendular._args.os, "access",
                        lambda p, mode: False if p == str(tmp_path) else real_access(p, mode))
    with pytest.raises(ValueError, match=r"its directory '.*' is not writable"):
        small_generation(tmp_path / "t.h5")
    assert capfd.readouterr().err == ""


# Options of the wrong type are refused naming the option, before any solving.
@pytest.mark.parametrize("options, error, message", [
    (dict(ratio_nodes=4.7), TypeError, r"ratio_nodes must be an integer in \[4, 4096\], not float"),
    (dict(gap_nodes=True), TypeError, r"gap_nodes must be an integer .* not a bool"),
    (dict(suction_nodes="8"), TypeError, r"suction_nodes must be an integer .* not str"),
    (dict(suction_nodes=2), ValueError, r"suction_nodes = 2 is out of range; allowed \[4, 4096\]"),
    (dict(ratio_nodes=2**40), ValueError, r"ratio_nodes = 1099511627776 is out of range"),
    (dict(ratio_max="2"), TypeError, r"ratio_max must be a real number, not str"),
    (dict(gap_min=[-0.05]), TypeError, r"gap_min must be a real number, not list"),
    (dict(overlap_factor=False), TypeError, r"overlap_factor must be a real number, not bool"),
    (dict(thetas=None), TypeError, r"thetas must be a contact angle or a list of them"),
    (dict(thetas="10"), TypeError, r"thetas must be a contact angle or a list of them"),
    (dict(thetas=[10, "30"]), TypeError,
     r"thetas\[1\] must be a contact angle in degrees, not str"),
    (dict(thetas=[10, math.nan]), ValueError, r"theta = nan is outside the allowed range"),
    (dict(preset=None), TypeError, r"preset must be a str \(coarse, default, fine\)"),
], ids=["fractional_nodes", "bool_nodes", "string_nodes", "too_few_nodes", "nodes_beyond_int",
        "string_ratio_max", "list_gap_min", "bool_overlap_factor", "no_thetas", "string_thetas",
        "string_in_thetas", "nan_theta", "no_preset"])
def test_generate_table_names_an_option_of_the_wrong_type(tmp_path, capfd, options, error, message):
    args = dict(thetas=[10], preset="coarse", ratio_max=1.2, suction_min=5, suction_max=10,
                progress=True, threads=1)
    args.update(options)
    with pytest.raises(error, match=message):
        pendular.generate_table(tmp_path / "t.h5", **args)
    assert capfd.readouterr().err == "" and not (tmp_path / "t.h5").exists()


def test_generate_table_takes_a_single_angle_and_numpy_numbers(tmp_path):
    path = tmp_path / "t.h5"
    pendular.generate_table(path, thetas=np.float64(10), preset="coarse", ratio_max=np.float32(1.2),
                            ratio_nodes=np.int64(6), suction_min=5, suction_max=10, progress=False,
                            threads=1)
    t = pendular.Table(path)
    assert t.thetas == pytest.approx([10.0])
    assert t.ranges[0]["ratio"][1] == pytest.approx(1.2, rel=1e-6)


@pytest.mark.parametrize("lookup", [query_force, batched_force], ids=["query", "force"])
def test_lookup_inputs_that_are_not_numbers_are_refused(small_table, lookup):
    with pytest.raises(TypeError, match=r"ratio must be a real number or an array of them"):
        lookup(pendular.Table(small_table), "1.5", 30.0, 25.0, 0.01)


# The node bounds of generate_table are TableOptions' (pendular._core.table_nodes): the C++
# core, called past the Python checks, refuses just beyond them quoting the same range.
@pytest.mark.parametrize("axis", ["ratio_nodes", "suction_nodes", "gap_nodes"])
def test_the_table_node_bounds_are_the_cores(tmp_path, axis):
    low, high = pendular._core.table_nodes
    overrides = dict(ratio_max=1.2, suction_min=5.0, suction_max=10.0)
    for beyond in (low - 1, high + 1):
        with pytest.raises(ValueError, match=rf"{axis} = {beyond} is out of range; allowed "
                                             rf"\[{low}, {high}\]"):
            pendular.generate_table(tmp_path / "t.h5", thetas=[10], preset="coarse",
                                    progress=False, threads=1, **overrides, **{axis: beyond})
        with pytest.raises(ValueError, match=rf"{axis} = {beyond} is outside the allowed range "
                                             rf"\[{low}, {high}\]"):
            pendular._core.generate_table(str(tmp_path / "t.h5"), [10.0], "coarse",
                                          {**overrides, axis: beyond}, 1, False)
    assert not (tmp_path / "t.h5").exists()
