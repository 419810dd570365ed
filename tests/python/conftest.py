"""Shared fixtures: the CLI binaries and a small table, from the build that CTest runs."""
import os
import pathlib
import subprocess

import pytest

BUILD = pathlib.Path(os.environ.get("PENDULAR_BUILD_DIR", pathlib.Path(__file__).parents[2] / "build"))


@pytest.fixture(scope="session")
def bridgegen():
    exe = BUILD / "bridgegen" / "bridgegen"
    if not exe.exists():
        pytest.skip(f"no bridgegen at {exe}")
    return exe


@pytest.fixture(scope="session")
def small_table(tmp_path_factory, bridgegen):
    """A coarse two-angle table written by the CLI (the reference for Table)."""
    path = tmp_path_factory.mktemp("table") / "small.h5"
    subprocess.run([str(bridgegen), "table", "--output", str(path), "--preset", "coarse",
                    "--theta", "0,30", "--ratio-max", "2", "--suction-min", "1",
                    "--suction-max", "100", "--threads", "2"], check=True, capture_output=True)
    return path
