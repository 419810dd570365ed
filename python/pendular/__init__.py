"""pendular: liquid bridges between spheres and the bridge tables, from Python.

The same libraries as the `bridgegen` and `dem` command-line tools: the exact Laplace-Young
solver, the HDF5 bridge tables and their interpolation. Every quantity is dimensionless with
the smaller radius R1 and the surface tension gamma (docs/physics.md): ratio r = R2/R1 in
[1, 1000], contact angle theta in degrees in [0, 80], suction s = u_c R1/gamma, gap d = D/R1
(negative: overlap).

Functions broadcast their array arguments against each other as numpy's ufuncs do, release the
GIL and run in parallel (threads=0: all cores). Results are dicts of numpy arrays under the
project's field names (delta1 ... mu_gamma_transverse, rupture_gap) plus "status", the CLIs'
status names ("ok", "no_bridge", ...); a quantity that does not exist at a point is NaN. Bad
values (NaN included) raise ValueError naming the parameter, the element and the allowed range,
and arguments of the wrong type TypeError naming the parameter, before any work.
"""
import csv
import math
import numbers
import os
import pathlib
import re
import shutil
import tempfile
import warnings
import weakref

import numpy as np

from . import _args, _core

__all__ = ["solve", "family", "rupture_gap", "generate_table", "Table", "read_series",
           "Simulation", "SceneError", "FIELDS"]

SceneError = _core.SceneError  #: a scene that dem refuses (a ValueError)

FIELDS = tuple(_core.field_names)  #: the bridge quantities, in the project's order


def _shaped(result, shape):
    out = {}
    for key, value in result.items():
        value = np.asarray(value).reshape(shape)
        out[key] = value[()] if shape == () else value
    return out


def solve(ratio, theta, suction, gap, *, threads=0, integrator="dop853", rel_tol=1e-12,
          abs_tol=1e-14):
    """The stable bridge at each (ratio, theta [deg], suction, gap): every field, "status",
    "reason" (why a solve failed), and the statistics "profiles", "steps", "force_drift"."""
    shape, flat = _args.real_arrays(ratio=ratio, theta=theta, suction=suction, gap=gap)
    options = _args.solver_options(integrator, rel_tol, abs_tol)
    return _shaped(_core.solve(*flat, _args.threads(threads), *options), shape)


def rupture_gap(ratio, theta, suction, *, threads=0, integrator="dop853", rel_tol=1e-12,
                abs_tol=1e-14):
    """d_rupt = D_rupt/R1, the largest gap with a bridge, at each (ratio, theta [deg],
    suction); NaN where the rupture search failed."""
    shape, flat = _args.real_arrays(ratio=ratio, theta=theta, suction=suction)
    options = _args.solver_options(integrator, rel_tol, abs_tol)
    out = _core.rupture_gap(*flat, _args.threads(threads), *options).reshape(shape)
    return out[()] if shape == () else out


def family(ratio, theta, suction, samples=200, *, integrator="dop853", rel_tol=1e-12,
           abs_tol=1e-14):
    """The delta1 family of one (ratio, theta [deg], suction): `samples` profiles over
    (0, delta1_max] plus the fold, with "gap", "dgap_ddelta1", "branch" ("stable", "unstable",
    "fold") and "status" (as `bridgegen family`)."""
    samples = _args.integer("samples", samples, *_args.FAMILY_SAMPLES)
    point = [_args.real(name, value) for name, value in
             (("ratio", ratio), ("theta", theta), ("suction", suction))]
    return _core.family(*point, samples, *_args.solver_options(integrator, rel_tol, abs_tol))


def generate_table(path, thetas=(10.0,), *, preset="default", threads=0, progress=True,
                   ratio_max=None, ratio_nodes=None, suction_min=None, suction_max=None,
                   suction_offset=None, suction_nodes=None, gap_nodes=None, gap_min=None,
                   overlap_factor=None):
    """Generates a table file as `bridgegen table` does: the preset's resolution ("coarse",
    "default", "fine"), with any option given here replacing the preset's; a progress bar on
    stderr when `progress`. `path` is checked first: not a directory, in a writable directory
    that exists."""
    path = _args.path("path", path, "a table file")
    _args.output_file("path", path)
    if isinstance(thetas, numbers.Real) and not isinstance(thetas, (bool, np.bool_)):
        thetas = [thetas]
    elif isinstance(thetas, (str, bytes)) or not hasattr(thetas, "__iter__"):
        raise TypeError(f"thetas must be a contact angle or a list of them (degrees), not "
                        f"{type(thetas).__name__} ({thetas!r})")
    thetas = [_args.real(f"thetas[{k}]", t, "a contact angle in degrees")
              for k, t in enumerate(thetas)]
    if not isinstance(preset, str):
        raise TypeError(f"preset must be a str (coarse, default, fine), not "
                        f"{type(preset).__name__}")
    overrides = dict(ratio_max=ratio_max, suction_min=suction_min, suction_max=suction_max,
                     suction_offset=suction_offset, gap_min=gap_min, overlap_factor=overlap_factor)
    overrides = {k: None if v is None else _args.real(k, v) for k, v in overrides.items()}
    for name, nodes in (("ratio_nodes", ratio_nodes), ("suction_nodes", suction_nodes),
                        ("gap_nodes", gap_nodes)):
        overrides[name] = None if nodes is None else _args.integer(name, nodes,
                                                                   *_args.TABLE_NODES)
    _core.generate_table(path, thetas, preset, overrides, _args.threads(threads), bool(progress))


def _field_names(fields):
    if isinstance(fields, (str, bytes)) or not hasattr(fields, "__iter__"):
        raise TypeError(f"fields must be None or a list of quantity names (e.g. ['force']), "
                        f"not {type(fields).__name__}")
    names = list(fields)
    for k, name in enumerate(names):
        if not isinstance(name, str):
            raise TypeError(f"fields[{k}] must be a str (a name from pendular.FIELDS), "
                            f"not {type(name).__name__}")
    return names


class Table:
    """A bridge table file (`bridgegen table`, `dem tables`), validated on open.

    thetas: its contact angles (degrees); ranges: per angle, the (ratio, suction) rectangle it
    covers and its deepest gap."""

    def __init__(self, path):
        self._t = _core.Table(_args.path("path", path, "a table file"))

    @property
    def thetas(self):
        return list(self._t.thetas)

    @property
    def ranges(self):
        return list(self._t.ranges)

    @property
    def path(self):
        return self._t.path

    def query(self, ratio, theta, suction, gap, fields=None, *, threads=0):
        """Interpolated quantities and "status" ("ok", "no_bridge", "out_of_range",
        "gap_below_range", "failed_node"). A NaN or a value outside the solver's ranges
        (ratio [1, 1000], theta [0, 80], suction [0, 1e5], gap [-0.1, inf)) is a ValueError
        naming the parameter and element, as `bridgegen query` refuses it.

        `fields`: None (every quantity) or a non-empty list of names from FIELDS; the result
        holds those, and rupture_gap always (a property of the (ratio, suction) point, given
        wherever it is known, also beyond rupture)."""
        shape, flat = _args.real_arrays(ratio=ratio, theta=theta, suction=suction, gap=gap)
        names = None if fields is None else _field_names(fields)
        return _shaped(self._t.query(*flat, names, _args.threads(threads)), shape)

    def force(self, ratio, theta, suction, gap, *, threads=0):
        """The interpolated force F/(gamma R1) alone, through the fast batched path; NaN where
        query's status is not "ok". Refuses (ValueError) what query refuses."""
        shape, flat = _args.real_arrays(ratio=ratio, theta=theta, suction=suction, gap=gap)
        out = self._t.force(*flat, _args.threads(threads)).reshape(shape)
        return out[()] if shape == () else out

    def __repr__(self):
        return f"pendular.Table({self.path!r}, thetas={self.thetas})"


SERIES_HEADER_START = ("step", "time", "stage")  #: the first columns of every dem series


def read_series(path):
    """A dem run's time series as a numpy structured array, one float64 field per column
    ('nan' where undefined).

    `path`: a run directory (its series.csv is read) or a series file written by dem, under any
    name; its header must start with step,time,stage. A last line without its newline is a row
    that a running dem is writing or that an interrupted run cut off: it is dropped, with a
    warning (warnings.warn, RuntimeWarning). Any other malformed line is a ValueError naming
    the file and the line."""
    path = pathlib.Path(_args.path("path", path, "a run directory or series.csv"))
    file = path / "series.csv" if path.is_dir() else path
    try:
        text = file.read_bytes().decode("utf-8")
    except UnicodeDecodeError as e:
        raise ValueError(f"{file}: not a dem series (not UTF-8 text: {e.reason} at byte "
                         f"{e.start})") from None
    lines = text.split("\n")
    tail = lines.pop()  # "" when the file ends with its newline, as dem ends every line
    if tail and not lines:
        raise ValueError(f"{file}:1: the header has no newline: a cut-off file, not a dem series")
    if not lines:
        raise ValueError(f"{file}: empty file, not a dem series")
    if tail:
        warnings.warn(f"{file}:{len(lines) + 1}: dropped the last line, which has no newline "
                      f"(a row being written by a running dem, or cut off by an interrupted run)",
                      RuntimeWarning, stacklevel=2)
    rows = csv.reader(lines)
    names = next(rows)
    if tuple(names[:3]) != SERIES_HEADER_START:
        raise ValueError(f"{file}:1: not a dem series: the header starts "
                         f"{','.join(names[:3])!r}, a dem series.csv starts "
                         f"{','.join(SERIES_HEADER_START)!r}")
    for k, name in enumerate(names):
        if name in names[:k]:
            raise ValueError(f"{file}:1: column '{name}' appears twice")
    values = []
    for line, row in enumerate(rows, start=2):
        if len(row) != len(names):
            raise ValueError(f"{file}:{line}: {len(row)} values, the header has {len(names)}")
        try:
            values.append(tuple(map(float, row)))
        except ValueError:
            k = next(k for k, v in enumerate(row) if not _is_number(v))
            raise ValueError(f"{file}:{line}: column '{names[k]}': {row[k]!r} is not a "
                             f"number") from None
    return np.array(values, dtype=[(n, np.float64) for n in names])


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
_TOML_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\t": "\\t", "\r": "\\r"}


def _toml_string(text):
    return '"' + "".join(_TOML_ESCAPES.get(c) or (f"\\u{ord(c):04x}" if ord(c) < 0x20 or
                                                  ord(c) == 0x7F else c) for c in text) + '"'


def _toml_key(where, key):
    if not isinstance(key, str):
        raise TypeError(f"scene key {where}{key!r} must be a str, not {type(key).__name__}")
    return key if _BARE_KEY.fullmatch(key) else _toml_string(key)


def _toml_value(where, value):
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return "inf" if v == math.inf else "-inf" if v == -math.inf else "nan" if v != v else repr(v)
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(f"{where}[{k}]", v) for k, v in enumerate(value)) + "]"
    raise TypeError(f"scene value {where} = {value!r} is a {type(value).__name__}; allowed: "
                    f"numbers, booleans, strings and lists of them")


def scene_text(scene):
    """The TOML text of a scene given as a dict: {"material": {...}, "sample": {...}, ...,
    "stage": [{...}, ...]}; a nested dict is a sub-table ([capillary.generate]). A wrong type
    anywhere is a TypeError naming its key."""
    if not isinstance(scene, dict):
        raise TypeError(f"scene must be a dict of sections, not {type(scene).__name__}")
    lines = []

    def table(name, body):
        lines.append(f"[{name}]")
        for k, v in body.items():
            if not isinstance(v, dict):
                lines.append(f"{_toml_key(name + '.', k)} = {_toml_value(f'{name}.{k}', v)}")
        for k, v in body.items():
            if isinstance(v, dict):
                table(f"{name}.{_toml_key(name + '.', k)}", v)

    for name, body in scene.items():
        _toml_key("", name)
        if name == "stage":
            if not isinstance(body, (list, tuple)):
                raise TypeError(f"scene['stage'] must be a list of dicts, one per [[stage]] in "
                                f"protocol order, not {type(body).__name__}")
            for n, st in enumerate(body):
                if not isinstance(st, dict):
                    raise TypeError(f"scene['stage'][{n}] must be a dict of the stage's keys, "
                                    f"not {type(st).__name__}")
                lines.append("[[stage]]")
                where = f"stage[{n}]."
                lines.extend(f"{_toml_key(where, k)} = {_toml_value(where + str(k), v)}"
                             for k, v in st.items())
        elif isinstance(body, dict):
            table(_toml_key("", name), body)
        else:
            raise TypeError(f"scene[{name!r}] must be a dict of the section's keys (and "
                            f"scene['stage'] a list of dicts), not {type(body).__name__}")
    return "\n".join(lines) + "\n"


class Simulation:
    """A dem scene (a TOML file, or a dict of its sections) run from Python, as `dem run` runs it,
    in pieces: `run(steps)`, `run_stage()`, `run()` to the end; the state is read between pieces
    and the suction can be changed (`set_suction`). No files are written but a generated table
    and `save` stages, in `workdir`: by default a temporary directory, removed with everything
    in it by `close()`, at the end of a `with` block, when the Simulation is garbage-collected
    or at interpreter exit; a `workdir` given is never removed.

    positions, velocities, forces (n, 3) and radii (n,) are read-only copies of the state when
    read (SI units); `bridges()` the bridges of the current state; `series_row()` the current
    values of every series column; `series()` the rows written so far (every
    output.series_every steps and at each stage end), as `read_series` gives a series.csv."""

    def __init__(self, scene, *, workdir=None, threads=1, progress=False):
        self._s = None
        self._remove_workdir = None
        # dem's -j range; 0 is dem's automatic count (at most one thread per 2,500 spheres).
        threads = _args.threads(threads, " (0: automatic)")
        if isinstance(scene, dict):
            text, source = scene_text(scene), "<dict>"
        elif isinstance(scene, (str, bytes, os.PathLike)):
            path = pathlib.Path(_args.path("scene", scene, "a scene file"))
            text, source = path.read_text(), str(path)
        else:
            raise TypeError(f"scene must be a dict of sections or a scene file path (str, bytes "
                            f"or os.PathLike), not {type(scene).__name__}")
        if workdir is None:
            workdir = tempfile.mkdtemp(prefix="pendular-dem-")
            # Holds no reference to self, so it runs when self is collected (or at exit).
            self._remove_workdir = weakref.finalize(self, shutil.rmtree, workdir,
                                                    ignore_errors=True)
        else:
            workdir = _args.path("workdir", workdir, "a directory")
        self.workdir = pathlib.Path(workdir)
        try:
            self._s = _core.Simulation(text, source, workdir, threads, bool(progress))
        except BaseException:
            self.close()
            raise

    def close(self):
        """Frees the engine and removes the temporary workdir (not a workdir given); the
        Simulation cannot be used afterwards. Calling it again does nothing."""
        self._s = None
        if self._remove_workdir is not None:
            self._remove_workdir()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def closed(self):
        return self._s is None

    @property
    def _engine(self):
        if self._s is None:
            raise ValueError("the Simulation is closed")
        return self._s

    def run(self, steps=None):
        """Runs `steps` steps of the protocol (None: every remaining stage; else an integer in
        [1, 1e12], as `dem run --stop-after`). Returns True when every stage run so far met its
        end criterion."""
        if steps is not None:
            steps = _args.integer("steps", steps, 1, 10**12, " or None (every remaining stage)")
        return self._engine.run(-1 if steps is None else steps, False)

    def run_stage(self):
        """Runs to the end of the current stage."""
        return self._engine.run(-1, True)

    def set_suction(self, suction):
        """Holds u_c = `suction` (Pa) from now on (the scene's table must cover it)."""
        self._engine.set_suction(_args.real("suction", suction, "a suction in Pa"))

    def series_row(self):
        return self._engine.series_row()

    def series(self):
        names, values = self._engine.series()
        return np.rec.fromarrays(values.T, names=names) if len(values) else \
            np.zeros(0, dtype=[(n, np.float64) for n in names])

    def bridges(self):
        return self._engine.bridges()

    finished = property(lambda self: self._engine.finished)
    stage = property(lambda self: self._engine.stage)
    stage_count = property(lambda self: self._engine.stage_count)
    step = property(lambda self: self._engine.step)
    time = property(lambda self: self._engine.time)
    positions = property(lambda self: self._engine.positions)
    velocities = property(lambda self: self._engine.velocities)
    forces = property(lambda self: self._engine.forces)
    radii = property(lambda self: self._engine.radii)
