"""A campaign's runs as the report reads them: each run's series.csv (decimated into the report's
data files), the facts of its log (spheres, time step, compute time, bridge table), its wall
time from wall_seconds or the campaign script's output, the campaign's elapsed time, the
preparations' coordination numbers within detection distances (`dem coordination`), and the
checkout's commit; or all of it back from a report's committed data and provenance.json.
"""
import csv
import json
import pathlib
import re
import subprocess
import sys

from .paper import PACKINGS

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent  # the checkout, above scripts/
MAX_ROWS = 300  # rows of a run's data file at most
COLUMNS = (
    "step", "time", "stage", "eps1", "eps2", "eps3", "eps_v", "eps_norm", "sigma11", "sigma22",
    "sigma33", "p", "q", "p_cont", "q_cont", "porosity", "coordination", "coordination_walls",
    "coordination_inner", "n_contacts", "n_wall_contacts", "n_rattlers", "e_el", "lambda",
    "unbalanced", "inertial_number", "friction", "suction", "n_bridges", "saturation", "p_cap",
    "q_cap", "p_cont_eq5", "q_cont_eq5", "closure", "closure_lw", "cap_identity", "p_bish",
    "q_bish", "menisci_overlaps", "spheres_with_overlaps", "bridges_in_overlaps")



def read_series(path):
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    out = []
    for r in rows:
        if None in r.values():  # the partial last line of a running run
            continue
        out.append({k: float(v) for k, v in r.items() if k in COLUMNS and v not in ("", None)})
    return out


def decimate(rows, limit=MAX_ROWS):
    if len(rows) <= limit:
        return rows
    stride = (len(rows) - 1) / (limit - 1)
    keep = sorted({round(k * stride) for k in range(limit)} | {len(rows) - 1})
    return [rows[k] for k in keep]


def write_data(rows, path):
    """Writes the rows at 7 significant digits and returns them as written (what read_series
    gives back from the file)."""
    cols = [c for c in COLUMNS if rows and c in rows[0]]
    text = [[f"{r[c]:.7g}" for c in cols] for r in rows]
    with open(path, "w", newline="") as handle:
        w = csv.writer(handle, lineterminator="\n")
        w.writerow(cols)
        w.writerows(text)
    return [{c: float(v) for c, v in zip(cols, line)} for line in text]


def log_facts(log):
    """Spheres, compute seconds (the sum of dem's time split) and table lines of a run's log."""
    facts = {}
    if not log.exists():
        return facts
    text = log.read_text(errors="replace")
    m = re.search(r"\[dem\] (\d+) spheres, dt = ([0-9.e+-]+) s", text)
    if m:
        facts["spheres"] = int(m.group(1))
        facts["dt_s"] = float(m.group(2))
    seconds = 0.0
    for m in re.finditer(r"time split: neighbour search ([0-9.]+) s .*?forces ([0-9.]+) s, "
                         r"integration ([0-9.]+) s, output ([0-9.]+) s", text):
        seconds += sum(float(g) for g in m.groups())  # one line per start (resumed runs: several)
    if seconds:
        facts["compute_seconds"] = round(seconds, 1)
    m = re.search(r"\[dem\] capillary bridges: table (\S+) \((\w+)\), (r in [^,]+, s in [^,]+)", text)
    if m:
        facts["table"] = {"file": pathlib.Path(m.group(1)).name, "how": m.group(2),
                          "scene_range": m.group(3)}
    return facts


def read_wall_seconds(run_dir):
    """A run's wall_seconds and its number of segments (wall_segments), or (None, 0)."""
    try:
        seconds = float((run_dir / "wall_seconds").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None, 0
    try:
        segments = len((run_dir / "wall_segments").read_text().split("\n")) - 1
    except OSError:
        segments = 0
    return seconds, segments


def campaign_log_times(paths):
    """Per run, the minutes between each "started HH:MM" and the next "finished HH:MM" of the
    campaign script's output lines; and the busy intervals (minutes). A start with no finish
    (a stopped script) counts nowhere. Clock times are taken in file order, a step back of
    more than 12 h being the next day."""
    runs, intervals = {}, []
    for path in paths:
        day, last, open_at = 0, None, {}
        for line in pathlib.Path(path).read_text(errors="replace").splitlines():
            m = re.match(r"\[campaign\] (\S+): (?:resumed, )?(started|finished) (\d\d):(\d\d)", line)
            if not m:
                continue
            t = int(m.group(3)) * 60 + int(m.group(4))
            if last is not None and t + day < last - 12 * 60:
                day += 24 * 60
            t += day
            last = t
            name = m.group(1)
            if m.group(2) == "started":
                open_at[name] = t
            elif name in open_at:
                start = open_at.pop(name)
                runs.setdefault(name, []).append(t - start)
                intervals.append((start, t))
    busy, end = 0, None
    for a, b in sorted(intervals):
        if end is None or a > end:
            busy += b - a
            end = b
        elif b > end:
            busy += b - end
            end = b
    return runs, busy


def campaign_wall(runs_dir):
    """The starts of the campaign script in RUNS_DIR/logs/campaign_wall, one [start, end, jobs,
    exit] per line (epoch seconds); None without the file."""
    try:
        lines = (runs_dir / "logs" / "campaign_wall").read_text().split("\n")
    except OSError:
        return None
    return [[int(float(x)) for x in line.split()[:4]] for line in lines if len(line.split()) >= 4]


# Preparations whose final state goes into the detection-distance table (Tables 2-4).
COORDINATION_STATES = tuple(
    f"{p}{k}" for p in PACKINGS for k in ("", "_wet")) + (
    "dense_T4", "dense_A_wetnear", "dense_A_suction", "loose_A_suction")
DETECTION_EPS = (0.0, 1e-3, 5e-3, 1e-2, 2e-2)


def coordination(dem, state):
    """`dem coordination --json` of a state file, or None (with a note) when it fails."""
    eps = ",".join(f"{e:g}" for e in DETECTION_EPS)
    try:
        out = subprocess.run([str(dem), "coordination", "--json", "--eps", eps, str(state)],
                             capture_output=True, text=True, check=True).stdout
        return json.loads(out)
    except (OSError, subprocess.CalledProcessError, json.JSONDecodeError) as e:
        print(f"paper_report.py: no coordination of {state}: {e}", file=sys.stderr)
        return None


def shown(path):
    """A runs directory as provenance names it: relative to the checkout, or its last two parts."""
    path = pathlib.Path(path).resolve()
    try:
        return str(path.relative_to(ROOT))
    except ValueError:
        return str(pathlib.Path(*path.parts[-2:]))


def load_runs(runs_dirs, out_dir, from_data, campaign_logs=(), dem=None):
    """Every run's decimated rows, by name; writes the data files unless redrawing from them."""
    data_dir = out_dir / "data"
    runs, facts = {}, {}
    if from_data:
        for path in sorted(data_dir.glob("*.csv")):
            runs[path.stem] = read_series(path)
        prov = json.loads((out_dir / "provenance.json").read_text())
        return runs, prov.get("runs", {}), prov
    data_dir.mkdir(parents=True, exist_ok=True)
    for stale in data_dir.glob("*.csv"):
        stale.unlink()
    # The script's own copy of its output lines, then the ones given.
    campaign_logs = [d / "logs" / "campaign.log" for d in runs_dirs
                     if (d / "logs" / "campaign.log").is_file()] + list(campaign_logs)
    log_minutes, busy_minutes = campaign_log_times(campaign_logs)
    prov = {"runs_dirs": [shown(d) for d in runs_dirs], "coordination": {}}
    for runs_dir in runs_dirs:
        for series in sorted(runs_dir.glob("*/series.csv")):
            name = series.parent.name
            if name in runs:
                continue
            rows = read_series(series)
            if not rows:
                continue
            finished = (series.parent / "final.state").exists()
            f = log_facts(runs_dir / "logs" / f"{name}.log")
            scene = name
            if not f:  # preparations log under their scene name
                scene = f"prepare_{name}"
                f = log_facts(runs_dir / "logs" / f"{scene}.log")
            wall, segments = read_wall_seconds(series.parent)
            if wall is not None:
                f["wall_seconds"] = round(wall)
                f["wall_source"] = "wall_seconds"
                f["wall_segments"] = segments
            elif scene in log_minutes:
                f["wall_seconds"] = 60 * sum(log_minutes[scene])
                f["wall_source"] = "campaign log (minutes)"
            f["finished"] = finished
            f["rows"] = len(rows)
            f["steps"] = int(rows[-1]["step"])
            f["runs_dir"] = shown(runs_dir)
            facts[name] = f
            # The report uses its rows as the data file holds them (decimated, 7 significant
            # digits), so that --from-data redraws the same README.
            runs[name] = write_data(decimate(rows), data_dir / f"{name}.csv")
    starts = []
    for runs_dir in runs_dirs:
        starts += campaign_wall(runs_dir) or []
    if starts:
        # Each start of the campaign script: [start, end, jobs, exit], epoch seconds.
        prov["campaign_starts"] = starts
        prov["elapsed_seconds"] = sum(end - start for start, end, *_ in starts)
        prov["elapsed_source"] = f"logs/campaign_wall ({len(starts)} starts of the campaign script)"
    elif campaign_logs:
        prov["elapsed_seconds"] = 60 * busy_minutes
        prov["elapsed_source"] = ("the campaign script's output (the minutes during which at "
                                  "least one of its runs was running): "
                                  + ", ".join(pathlib.Path(c).name for c in campaign_logs))
    if dem is not None:
        for name in COORDINATION_STATES:
            for runs_dir in runs_dirs:
                state = runs_dir / name / "prepared.state"
                if state.exists():
                    c = coordination(dem, state)
                    if c:
                        c.pop("state", None)
                        prov["coordination"][name] = c
                    break
    return runs, facts, prov


def git_commit():
    try:
        return subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short=12", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def write_provenance(out_dir, prov, facts, commit=None):
    """Completes the provenance with the commit (default: this checkout's), the bridge tables the
    runs used, each run's facts and the time totals, and writes OUT_DIR/provenance.json."""
    tables = sorted({f["table"]["file"]: f["table"] for f in facts.values() if "table" in f}.values(),
                    key=lambda t: t["file"])
    prov.update({"commit": commit or git_commit(), "tables": tables, "runs": facts})
    prov["compute_seconds_total"] = round(sum(f.get("compute_seconds", 0) for f in facts.values()))
    walls = [f["wall_seconds"] for f in facts.values() if "wall_seconds" in f]
    prov["wall_seconds_total"] = round(sum(walls))
    prov["runs_with_wall_seconds"] = len(walls)
    (out_dir / "provenance.json").write_text(json.dumps(prov, indent=1, sort_keys=True) + "\n")
