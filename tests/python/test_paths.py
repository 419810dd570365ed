"""Every path parameter takes str, bytes and os.PathLike; any other type is a TypeError and an
empty path a ValueError, both naming the parameter, before any work is done."""
import os
import pathlib

import pytest

import pendular

PACKING = pathlib.Path(__file__).parents[1] / "dem" / "small_packing.toml"


def generate(path):
    pendular.generate_table(path, thetas=[10], preset="coarse", ratio_max=1.2, suction_min=5,
                            suction_max=10, progress=False, threads=1)


# (call, parameter name, the path kind the message names)
PATH_PARAMETERS = [
    (lambda p: pendular.Table(p), "path", "a table file"),
    (generate, "path", "a table file"),
    (lambda p: pendular.read_series(p), "path", "a run directory or series.csv"),
    (lambda p: pendular.Simulation(PACKING, workdir=p), "workdir", "a directory"),
]
PATH_IDS = ["Table", "generate_table", "read_series", "Simulation_workdir"]


@pytest.mark.parametrize("call, name, what", PATH_PARAMETERS, ids=PATH_IDS)
@pytest.mark.parametrize("value", [5, 1.5, ["a.h5"]], ids=["int", "float", "list"])
def test_a_path_of_another_type_is_a_type_error_naming_the_parameter(tmp_path, monkeypatch, call,
                                                                     name, what, value):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(TypeError, match=f"{name} must be {what} path \\(str, bytes or "
                                        f"os.PathLike\\), not {type(value).__name__}"):
        call(value)
    assert os.listdir(tmp_path) == []  # nothing written under str(value)


@pytest.mark.parametrize("call, name, what", PATH_PARAMETERS[:3], ids=PATH_IDS[:3])
@pytest.mark.parametrize("value", [None, ""], ids=["None", "empty"])
def test_none_and_an_empty_path_are_refused_before_any_work(tmp_path, monkeypatch, call, name,
                                                            what, value):
    monkeypatch.chdir(tmp_path)
    error = TypeError if value is None else ValueError
    with pytest.raises(error, match=f"{name} = '' is empty" if value == "" else f"{name} must be"):
        call(value)
    assert os.listdir(tmp_path) == []  # neither ./None nor a lock file


def test_simulation_scene_of_another_type_is_a_type_error():
    with pytest.raises(TypeError, match="scene must be a dict of sections or a scene file path"):
        pendular.Simulation(5)
    with pytest.raises(ValueError, match="scene = '' is empty"):
        pendular.Simulation("")


@pytest.mark.parametrize("kind", [str, os.fsencode, pathlib.Path],
                         ids=["str", "bytes", "PathLike"])
def test_tables_and_scenes_open_from_every_path_type(tmp_path, kind):
    path = tmp_path / "t.h5"
    generate(kind(str(path)))
    assert pendular.Table(kind(str(path))).path == str(path)
    sim = pendular.Simulation(kind(str(PACKING)), workdir=kind(str(tmp_path / "run")))
    assert sim.stage_count >= 1
