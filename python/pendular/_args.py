"""Checks of the Python-level arguments, before any work: a wrong type is a TypeError and a bad
value a ValueError, each naming the parameter and what is allowed."""
import numbers
import operator
import os

import numpy as np

from . import _core

THREADS_MAX = _core.threads_max  #: the CLIs' bound on -j/--threads (pendular::kMaxThreads)
TABLE_NODES = _core.table_nodes  #: (min, max) nodes of a table axis (bridge::TableOptions)
FAMILY_SAMPLES = _core.family_samples  #: (min, max) samples of a family (bridge::BridgeSolver)


def integer(name, value, low, high=None, note=""):
    """`value` as an int in [low, high] (high None: no bound). bool and float are refused, also
    2.0: a count is never rounded."""
    allowed = f"[{low}, {'inf)' if high is None else f'{high}]'}{note}"
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be an integer in {allowed}, not a bool ({value!r})")
    try:
        number = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer in {allowed}, not {type(value).__name__} "
                        f"({value!r})") from None
    if number < low or (high is not None and number > high):
        raise ValueError(f"{name} = {number} is out of range; allowed {allowed}")
    return number


def real(name, value, what="a real number"):
    """`value` as a float: any real number (int, float, numpy's), never a bool or a string."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be {what}, not {type(value).__name__} ({value!r})")
    return float(value)


def real_arrays(**named):
    """The named inputs as float64 arrays broadcast against each other (numpy's rules), flat and
    contiguous, and the broadcast shape. A value that is not real numbers (a string, None, a
    bool, a complex number) is a TypeError naming it; shapes that do not broadcast are a
    ValueError naming every input and its shape."""
    arrays = {}
    for name, value in named.items():
        a = np.asarray(value)
        if a.dtype.kind not in "iuf":
            what = type(value).__name__ if a.ndim == 0 else f"an array of {a.dtype}"
            raise TypeError(f"{name} must be a real number or an array of them, not {what}")
        arrays[name] = a.astype(np.float64, copy=False)
    try:
        broadcast = np.broadcast_arrays(*arrays.values())
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in arrays.items())
        raise ValueError(f"the inputs do not broadcast together: {shapes}") from None
    return broadcast[0].shape, [np.ascontiguousarray(a).reshape(-1) for a in broadcast]


def solver_options(integrator, rel_tol, abs_tol):
    """The solver options' types; their values are checked by the solver (ValueError)."""
    if not isinstance(integrator, str):
        raise TypeError(f"integrator must be a str (dop853 or cvodes), not "
                        f"{type(integrator).__name__}")
    return integrator, real("rel_tol", rel_tol), real("abs_tol", abs_tol)


def threads(value, note=" (0: all cores)"):
    return integer("threads", value, 0, THREADS_MAX, note)


def path(name, value, what="a file"):
    """`value` (str, bytes or os.PathLike) as a str path; never str() of another object."""
    if not isinstance(value, (str, bytes, os.PathLike)):
        raise TypeError(f"{name} must be {what} path (str, bytes or os.PathLike), not "
                        f"{type(value).__name__} ({value!r})")
    text = os.fsdecode(os.fspath(value))
    if text == "":
        raise ValueError(f"{name} = '' is empty; allowed: {what} path")
    if "\0" in text:
        raise ValueError(f"{name} = {text!r} holds a NUL character; allowed: {what} path")
    return text


def output_file(name, path):
    """Refuses, before any work, an output file that could not be written at the end: `path`
    (a str) a directory, or in a directory that does not exist or is not writable (the file is
    written beside itself and renamed into place). The checks `dem tables -o` makes."""
    if os.path.isdir(path):
        raise ValueError(f"{name} = '{path}' is a directory; name the file, e.g. "
                         f"'{os.path.join(path, 'bridge_table.h5')}'")
    parent = os.path.dirname(path) or "."
    if os.path.exists(parent) and not os.path.isdir(parent):
        raise ValueError(f"{name} = '{path}': '{parent}' is not a directory")
    if not os.path.isdir(parent):
        raise ValueError(f"{name} = '{path}': its directory '{parent}' does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"{name} = '{path}': its directory '{parent}' is not writable")
