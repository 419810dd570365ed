"""pendular.solve, rupture_gap and family against the bridgegen CLI and the solver's identities."""
import csv
import math
import subprocess

import numpy as np
import pytest

import pendular

POINTS = [  # (ratio, theta deg, suction, gap): bridges, no bridge, overlap, catenoid
    (1.0, 0.0, 10.0, 0.01), (2.0, 10.0, 25.0, 0.02), (1.5, 30.0, 100.0, -0.01),
    (3.0, 60.0, 1.0, 0.2), (1.0, 10.0, 25.0, 5.0), (1.2, 5.0, 0.0, 0.05)]


def cli_solve(bridgegen, tmp_path, points):
    src, dst = tmp_path / "points.csv", tmp_path / "out.csv"
    with open(src, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["ratio", "theta", "suction", "gap"])
        w.writerows(points)
    subprocess.run([str(bridgegen), "solve", "--input", str(src), "--output", str(dst),
                    "--threads", "2"], check=False, capture_output=True)
    with open(dst, newline="") as f:
        return list(csv.DictReader(f))


def test_solve_gives_the_cli_values_bit_for_bit(bridgegen, tmp_path):
    rows = cli_solve(bridgegen, tmp_path, POINTS)
    r = pendular.solve(*np.array(POINTS).T, threads=2)
    for k, row in enumerate(rows):
        assert r["status"][k] == row["status"]
        for name in pendular.FIELDS:
            expected = float(row[name]) if row[name] != "" else math.nan
            got = r[name][k]
            assert (math.isnan(expected) and math.isnan(got)) or got == expected, (k, name)


def test_solve_reports_no_bridge_beyond_rupture_with_its_rupture_gap():
    r = pendular.solve(1.0, 10.0, 25.0, 5.0)
    assert r["status"] == "no_bridge"
    assert math.isnan(r["force"])
    assert r["rupture_gap"] == pytest.approx(pendular.rupture_gap(1.0, 10.0, 25.0), rel=1e-12)


def test_rupture_gap_is_the_family_fold():
    f = pendular.family(1.2, 10.0, 25.0, samples=60)
    fold = np.flatnonzero(f["branch"] == "fold")
    assert fold.size == 1
    d_rupt = pendular.rupture_gap(1.2, 10.0, 25.0)
    assert f["gap"][fold[0]] == pytest.approx(d_rupt, rel=1e-12)
    # The fold is the largest gap of the family; the stable branch lies above it in delta1.
    assert np.nanmax(f["gap"]) == pytest.approx(d_rupt, rel=1e-12)
    stable = f["branch"] == "stable"
    assert np.all(f["delta1"][stable] > f["delta1"][fold[0]])


def test_force_satisfies_the_first_integral_at_the_contact_line():
    # F = 2 pi y cos(phi) + pi s y^2 at sphere 1's contact line, y = sin(delta1),
    # phi = delta1 + theta - pi/2 (docs/physics.md).
    r = pendular.solve(1.0, 20.0, 10.0, 0.05)
    d1, th = r["delta1"], math.radians(20.0)
    y = math.sin(d1)
    expected = 2 * math.pi * y * math.cos(d1 + th - math.pi / 2) + math.pi * 10.0 * y * y
    assert r["force"] == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("shape_a, shape_b", [((), ()), ((3,), ()), ((2, 1), (1, 3)), ((4,), (4,))])
def test_solve_broadcasts_like_a_ufunc(shape_a, shape_b):
    gap = np.full(shape_a, 0.02)
    suction = np.full(shape_b, 25.0)
    r = pendular.solve(1.0, 10, suction, gap)
    expected = np.broadcast_shapes(shape_a, shape_b)
    assert np.shape(r["force"]) == expected
    assert np.shape(r["status"]) == expected
    assert np.all(np.asarray(r["force"]) == pendular.solve(1.0, 10.0, 25.0, 0.02)["force"])


def test_integer_and_list_inputs_are_converted_to_float64():
    a = pendular.solve([1, 2], 10, 25, 0.02)
    b = pendular.solve(np.array([1.0, 2.0]), 10.0, 25.0, 0.02)
    assert a["force"].dtype == np.float64
    assert np.array_equal(a["force"], b["force"])


def test_results_do_not_depend_on_the_thread_count():
    gaps = np.linspace(-0.02, 0.3, 24)
    one = pendular.solve(1.5, 10.0, 30.0, gaps, threads=1)
    two = pendular.solve(1.5, 10.0, 30.0, gaps, threads=2)
    for name in pendular.FIELDS:
        assert np.array_equal(one[name], two[name], equal_nan=True), name


@pytest.mark.parametrize("kwargs, message", [
    (dict(ratio=0.5), "ratio = 0.5"),
    (dict(ratio=2000.0), "[1, 1000]"),
    (dict(theta=85.0), "theta"),
    (dict(suction=1e6), "suction"),
    (dict(gap=-0.5), "gap = -0.5"),
    (dict(gap=math.nan), "gap"),
    (dict(threads=-1), "threads = -1"),
    (dict(integrator="rk4"), "integrator"),
    (dict(rel_tol=0.1), "rel_tol"),
])
def test_bad_values_raise_value_error_naming_the_parameter(kwargs, message):
    args = dict(ratio=1.0, theta=10.0, suction=25.0, gap=0.02)
    options = {k: kwargs.pop(k) for k in list(kwargs) if k in ("threads", "integrator", "rel_tol")}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        pendular.solve(**args, **options)


def test_a_bad_element_of_an_array_is_named_with_its_index():
    with pytest.raises(ValueError, match=r"ratio\[2\] = 0.9"):
        pendular.solve([1.0, 1.5, 0.9], 10.0, 25.0, 0.02)


@pytest.mark.parametrize("call", [
    lambda threads: pendular.solve(1.0, 10.0, 25.0, 0.02, threads=threads),
    lambda threads: pendular.rupture_gap(1.0, 10.0, 25.0, threads=threads),
], ids=["solve", "rupture_gap"])
@pytest.mark.parametrize("threads, error, message", [
    (1025, ValueError, r"threads = 1025 is out of range; allowed \[0, 1024\]"),
    (True, TypeError, r"threads must be an integer .* not a bool"),
    (1.0, TypeError, r"threads must be an integer .* not float"),
], ids=["above_1024", "bool", "float"])
def test_threads_must_be_an_integer_in_the_cli_range(call, threads, error, message):
    with pytest.raises(error, match=message):
        call(threads)


@pytest.mark.parametrize("samples, error, message", [
    (1, ValueError, r"samples = 1 is out of range; allowed \[2, 1000000\]"),
    (2000000, ValueError, r"samples = 2000000 is out of range"),
    (2.5, TypeError, r"samples must be an integer in \[2, 1000000\], not float"),
    (60.0, TypeError, r"samples must be an integer .*not float"),
    (True, TypeError, r"samples must be an integer .*not a bool"),
    ("60", TypeError, r"samples must be an integer .*not str"),
], ids=["one", "above_1e6", "fractional", "integral_float", "bool", "string"])
def test_family_refuses_a_sample_count_that_is_not_an_integer_in_range(samples, error, message):
    with pytest.raises(error, match=message):
        pendular.family(1.0, 10.0, 25.0, samples=samples)


# Inputs that are not real numbers are refused naming the parameter, never converted (not "1.5"
# parsed, True as 1, None as NaN).
@pytest.mark.parametrize("kwargs, error, message", [
    (dict(ratio="1.5"), TypeError, r"ratio must be a real number or an array of them, not str"),
    (dict(theta=None), TypeError, r"theta must be a real number or an array of them, not NoneType"),
    (dict(suction=True), TypeError, r"suction must be a real number .*not bool"),
    (dict(gap=[0.01, "x"]), TypeError, r"gap must be a real number or an array of them, not an "
                                       r"array of <U"),
    (dict(gap=[0.01, None]), TypeError, r"gap must be .* not an array of object"),
    (dict(ratio=1 + 2j), TypeError, r"ratio must be a real number .*not complex"),
    (dict(ratio=[1.0, 1.5], gap=[0.01, 0.02, 0.03]), ValueError,
     r"the inputs do not broadcast together: ratio \(2,\), theta \(\), suction \(\), gap \(3,\)"),
    (dict(integrator=None), TypeError, r"integrator must be a str \(dop853 or cvodes\)"),
    (dict(rel_tol="1e-9"), TypeError, r"rel_tol must be a real number, not str"),
], ids=["string_ratio", "none_theta", "bool_suction", "string_in_gap_array", "none_in_gap_array",
        "complex_ratio", "shapes_that_do_not_broadcast", "none_integrator", "string_rel_tol"])
def test_inputs_of_the_wrong_type_are_refused_naming_the_parameter(kwargs, error, message):
    args = dict(ratio=1.0, theta=10.0, suction=25.0, gap=0.02)
    options = {k: kwargs.pop(k) for k in list(kwargs) if k in ("integrator", "rel_tol")}
    args.update(kwargs)
    with pytest.raises(error, match=message):
        pendular.solve(**args, **options)


@pytest.mark.parametrize("kwargs, message", [
    (dict(ratio="1.0"), r"ratio must be a real number, not str"),
    (dict(suction=None), r"suction must be a real number, not NoneType"),
    (dict(theta=[10.0]), r"theta must be a real number, not list"),
], ids=["string_ratio", "none_suction", "list_theta"])
def test_family_takes_one_point_of_real_numbers(kwargs, message):
    args = dict(ratio=1.0, theta=10.0, suction=25.0)
    args.update(kwargs)
    with pytest.raises(TypeError, match=message):
        pendular.family(**args, samples=10)


# family solves at an imposed suction: s in [0, 1e5], as `bridgegen family` refuses.
@pytest.mark.parametrize("suction", [-5.0, math.nan, 2e5], ids=["negative", "nan", "above_1e5"])
def test_family_refuses_a_suction_outside_the_imposed_range(suction):
    with pytest.raises(ValueError, match=r"suction = .* is outside the allowed range \[0, 1e5\]"):
        pendular.family(1.0, 10.0, suction, samples=10)


# The Python checks take their bounds from the C++ that enforces them (pendular._core): the
# core, called past the Python layer, refuses just beyond each bound and quotes the same range.
@pytest.mark.parametrize("core_call", [
    lambda threads: pendular._core.solve(np.ones(1), np.full(1, 10.0), np.full(1, 25.0),
                                         np.full(1, 0.02), threads, "dop853", 1e-12, 1e-14),
    lambda threads: pendular._core.rupture_gap(np.ones(1), np.full(1, 10.0), np.full(1, 25.0),
                                               threads, "dop853", 1e-12, 1e-14),
], ids=["solve", "rupture_gap"])
def test_the_threads_bound_is_the_cores(core_call):
    top = pendular._core.threads_max
    assert pendular._args.threads(top) == top
    message = rf"threads = {top + 1} is out of range; allowed \[0, {top}\]"
    with pytest.raises(ValueError, match=message):
        pendular._args.threads(top + 1)  # the Python layer alone: its message is the core's
    with pytest.raises(ValueError, match=message):
        core_call(top + 1)


def test_the_family_sample_bounds_are_the_cores():
    low, high = pendular._core.family_samples
    core = lambda samples: pendular._core.family(1.0, 10.0, 25.0, samples, "dop853", 1e-12, 1e-14)
    assert len(pendular.family(1.0, 10.0, 25.0, samples=low)["gap"]) == len(core(low)["gap"])
    for beyond in (low - 1, high + 1):
        with pytest.raises(ValueError, match=rf"samples = {beyond} is out of range; allowed "
                                             rf"\[{low}, {high}\]"):
            pendular.family(1.0, 10.0, 25.0, samples=beyond)
        with pytest.raises(ValueError, match=rf"samples = {beyond} is out of range"):
            core(beyond)
