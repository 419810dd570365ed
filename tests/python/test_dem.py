"""pendular.Simulation against `dem run` on the same scene, run whole and in pieces."""
import gc
import pathlib
import re
import subprocess
import tempfile

import numpy as np
import pytest

import pendular

from conftest import BUILD

SOURCE = pathlib.Path(__file__).parents[1]
PACKING = SOURCE / "dem" / "small_packing.toml"
PREPARED = BUILD / "tests" / "dem" / "fixture" / "prep.state"


@pytest.fixture(scope="module")
def dem_exe():
    exe = BUILD / "dem" / "dem"
    if not exe.exists():
        pytest.skip(f"no dem at {exe}")
    return exe


def same_bits(a, b):
    assert a.dtype.names == b.dtype.names
    for name in a.dtype.names:
        assert np.array_equal(a[name], b[name], equal_nan=True), name


def test_a_scene_run_from_python_gives_the_series_of_dem_run(dem_exe, tmp_path):
    subprocess.run([str(dem_exe), "run", str(PACKING), "--output", str(tmp_path / "cli"), "-q",
                    "-j1"], check=True, capture_output=True)
    sim = pendular.Simulation(PACKING, workdir=tmp_path / "py", threads=1)
    assert sim.run() is True and sim.finished
    same_bits(sim.series(), pendular.read_series(tmp_path / "cli"))


def test_a_run_in_pieces_is_the_run_in_one_go(tmp_path):
    whole = pendular.Simulation(PACKING, workdir=tmp_path / "a")
    whole.run()
    pieces = pendular.Simulation(PACKING, workdir=tmp_path / "b")
    stages = 0
    while not pieces.finished:
        pieces.run_stage()
        stages += 1
        if not pieces.finished:
            pieces.run(steps=337)
    assert stages >= 1
    same_bits(whole.series(), pieces.series())
    assert np.array_equal(whole.positions, pieces.positions)


def test_state_arrays_are_read_only_copies_in_si_units(tmp_path):
    sim = pendular.Simulation(PACKING, workdir=tmp_path)
    sim.run(steps=10)
    x = sim.positions
    assert x.shape == (250, 3) and sim.radii.shape == (250,)
    assert not x.flags.writeable
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    assert 1e-6 < sim.radii.min() <= sim.radii.max() < 1e-4  # m
    assert sim.step == 10
    row = sim.series_row()
    assert row["step"] == 10.0 and "p" in row


WET = {
    "material": {"friction": 0.5},
    "sample": {"state": str(PREPARED)},
    # The schedule spans the suctions set below: the generated table covers them.
    "capillary": {"suction": [[0.0, 10e3], [1.0, 40e3]], "surface_tension": 0.073,
                  "contact_angle": 10.0},
    "output": {"series_every": 100, "progress_seconds": 0},
    "stage": [{"type": "compress", "name": "wet", "capillary": True, "stress": "contact",
               "pressure": 10e3, "max_strain_rate": 10.0, "max_steps": 100000}],
}


@pytest.fixture
def wet_sim(tmp_path):
    if not PREPARED.exists():
        pytest.skip("the dem test fixture (dem.prepare_small_packing) has not run")
    return pendular.Simulation(WET, workdir=tmp_path)


def test_bridges_and_saturation_follow_the_suction_set_between_runs(wet_sim):
    wet_sim.set_suction(10e3)
    wet_sim.run(steps=300)
    low = wet_sim.series_row()
    b = wet_sim.bridges()
    assert b["first"].size == low["n_bridges"] > 0
    assert np.all(b["first"] != b["second"]) and np.all(np.isfinite(b["volume"]))
    wet_sim.set_suction(40e3)
    wet_sim.run(steps=300)
    high = wet_sim.series_row()
    assert high["suction"] == 40e3 and low["suction"] == 10e3
    # Higher suction, smaller bridges (the Laplace pressure): less water at the same contacts.
    assert high["saturation"] < low["saturation"]


def test_a_suction_outside_the_table_is_refused_naming_the_range(wet_sim):
    with pytest.raises(ValueError, match=r"suction = 1e\+06 Pa .* allowed"):
        wet_sim.set_suction(1e6)
    with pytest.raises(ValueError, match="suction = -1 is out of range"):
        wet_sim.set_suction(-1.0)


@pytest.mark.parametrize("suction", ["1e4", None, True], ids=["string", "None", "bool"])
def test_set_suction_takes_a_real_number(tmp_path, suction):
    sim = pendular.Simulation(PACKING, workdir=tmp_path)
    with pytest.raises(TypeError, match="suction must be a suction in Pa, not"):
        sim.set_suction(suction)


def test_a_dry_scene_has_no_suction(tmp_path):
    sim = pendular.Simulation(PACKING, workdir=tmp_path)
    with pytest.raises(ValueError, match="dry"):
        sim.set_suction(1e3)


def test_a_bad_scene_is_a_scene_error_naming_the_key(tmp_path):
    with pytest.raises(pendular.SceneError, match="material.frictoin"):
        pendular.Simulation({"material": {"frictoin": 0.3},
                             "stage": [{"type": "save", "file": "x"}]}, workdir=tmp_path)
    with pytest.raises(ValueError, match="steps = 0"):
        pendular.Simulation(PACKING, workdir=tmp_path).run(steps=0)


@pytest.mark.parametrize("threads, error, message", [
    (-1, ValueError, r"threads = -1 is out of range; allowed \[0, 1024\]"),
    (5000, ValueError, r"threads = 5000 is out of range; allowed \[0, 1024\]"),
    (1.5, TypeError, r"threads must be an integer in \[0, 1024\].*not float"),
    (2.0, TypeError, r"threads must be an integer in \[0, 1024\].*not float"),
    ("2", TypeError, r"threads must be an integer in \[0, 1024\].*not str"),
    (True, TypeError, r"threads must be an integer in \[0, 1024\].*not a bool"),
], ids=["negative", "above_1024", "fractional", "integral_float", "string", "bool"])
def test_simulation_threads_outside_the_cli_range_are_refused(tmp_path, threads, error, message):
    with pytest.raises(error, match=message):
        pendular.Simulation(PACKING, workdir=tmp_path, threads=threads)


@pytest.mark.parametrize("steps, error, message", [
    (0, ValueError, r"steps = 0 is out of range; allowed \[1, 1000000000000\] or None"),
    (-5, ValueError, r"steps = -5 is out of range"),
    (10**13, ValueError, r"steps = 10000000000000 is out of range"),
    (1.9, TypeError, r"steps must be an integer in \[1, 1000000000000\] .*not float"),
    (2.0, TypeError, r"steps must be an integer .*not float"),
    (True, TypeError, r"steps must be an integer .*not a bool"),
    ("3", TypeError, r"steps must be an integer .*not str"),
], ids=["zero", "negative", "above_1e12", "fractional", "integral_float", "bool", "string"])
def test_run_refuses_a_step_count_that_is_not_a_positive_integer(tmp_path, steps, error, message):
    sim = pendular.Simulation(PACKING, workdir=tmp_path)
    with pytest.raises(error, match=message):
        sim.run(steps)
    assert sim.step == 0


def test_run_takes_numpy_integers_as_step_counts(tmp_path):
    sim = pendular.Simulation(PACKING, workdir=tmp_path)
    sim.run(np.int64(3))
    assert sim.step == 3


# A scene dict of the wrong shape is a TypeError naming the key, not an error of the TOML text.
@pytest.mark.parametrize("scene, message", [
    ({"stage": {"type": "compress", "pressure": 1e4}},
     r"scene\['stage'\] must be a list of dicts, one per \[\[stage\]\] .*not dict"),
    ({"stage": ["compress"]}, r"scene\['stage'\]\[0\] must be a dict of the stage's keys, not str"),
    ({"material": 0.5}, r"scene\['material'\] must be a dict of the section's keys"),
    ({"material": {"friction": {0.5}}}, r"scene value material.friction = \{0.5\} is a set"),
    ({"material": {"friction": None}}, r"scene value material.friction = None is a NoneType"),
    ({"stage": [{"type": "save", "file": None}]}, r"scene value stage\[0\].file = None"),
    ({"material": {1: 0.5}}, r"scene key material.1 must be a str, not int"),
    ({3: {}}, r"scene key 3 must be a str, not int"),
    ([("material", {})], r"scene must be a dict of sections or a scene file path"),
], ids=["stage_as_a_dict", "stage_entry_not_a_dict", "section_not_a_dict", "set_value",
        "none_value", "none_in_a_stage", "integer_key", "integer_section", "list_of_pairs"])
def test_a_scene_dict_of_the_wrong_shape_names_the_key(tmp_path, scene, message):
    with pytest.raises(TypeError, match=message):
        pendular.Simulation(scene, workdir=tmp_path)


@pytest.mark.parametrize("key", ['a"b', "a\nb", "a b", "a\\b", "a\tb\x01"],
                         ids=["quote", "newline", "space", "backslash", "control_characters"])
def test_scene_keys_reach_dem_as_written(tmp_path, key):
    # The TOML text quotes and escapes them: dem reads the key as given and names it.
    with pytest.raises(pendular.SceneError, match="unknown key material." + re.escape(key) + ";"):
        pendular.Simulation({"material": {key: 1}, "stage": [{"type": "save", "file": "x"}]},
                            workdir=tmp_path)


@pytest.fixture
def private_tmp(tmp_path, monkeypatch):
    """tempfile's directory for this test alone: the temporary workdirs made are counted."""
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    return tmp_path


def keep(sim):
    pass


def close(sim):
    sim.close()


def leave_with_block(sim):
    with sim:
        sim.run(steps=2)


# (what ends the Simulation's use, whether the last reference is then dropped)
ENDS = [(keep, True), (close, False), (leave_with_block, False)]
END_IDS = ["garbage_collected", "closed", "with_block_left"]


@pytest.mark.parametrize("end, collect", ENDS, ids=END_IDS)
def test_the_temporary_workdir_is_removed_with_the_simulation(private_tmp, end, collect):
    sim = pendular.Simulation(PACKING)
    workdir = sim.workdir
    assert workdir.parent == private_tmp and workdir.is_dir()
    end(sim)
    if collect:
        del sim
        gc.collect()
    assert not workdir.exists() and list(private_tmp.iterdir()) == []


@pytest.mark.parametrize("end, collect", ENDS, ids=END_IDS)
def test_a_workdir_given_is_kept(tmp_path, end, collect):
    workdir = tmp_path / "mine"
    workdir.mkdir()
    (workdir / "notes.txt").write_text("keep")
    sim = pendular.Simulation(PACKING, workdir=workdir)
    end(sim)
    if collect:
        del sim
        gc.collect()
    assert (workdir / "notes.txt").read_text() == "keep"


def test_a_refused_scene_leaves_no_temporary_workdir(private_tmp):
    with pytest.raises(pendular.SceneError):
        pendular.Simulation({"material": {"frictoin": 0.3}, "stage": [{"type": "save",
                                                                       "file": "x"}]})
    assert list(private_tmp.iterdir()) == []


def test_a_closed_simulation_refuses_to_run(private_tmp):
    sim = pendular.Simulation(PACKING)
    sim.close()
    sim.close()  # a second close does nothing
    assert sim.closed
    with pytest.raises(ValueError, match="the Simulation is closed"):
        sim.run(steps=1)
    with pytest.raises(ValueError, match="the Simulation is closed"):
        sim.positions
