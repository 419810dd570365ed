#!/usr/bin/python3
"""The paper campaign's report: tables and figures beside the paper's, from the series files.

    scripts/paper_report.py RUNS_DIR [RUNS_DIR ...] OUT_DIR [--title TEXT] [--commit HASH]
        [--campaign-log FILE ...] [--dem PATH]

Each RUNS_DIR is a campaign's output (runs/paper or runs/paper5k: one directory per run with its
series.csv, and logs/); several are merged (a run in two of them: the first one's). Writes
OUT_DIR/README.md, its figures (PNG), OUT_DIR/data/RUN.csv (each run's series decimated to at
most 300 rows, the report's columns, 7 significant digits) and OUT_DIR/provenance.json (commit,
table slices and their generation options, each run's steps, wall and compute time, the
preparations' coordination numbers within detection distances). Runs that are missing are
listed as such; the report covers what exists. `--from-data OUT_DIR` redraws the report from its
committed data alone.

Wall time: a run's wall_seconds (scripts/dem_paper_campaign.sh), else its start and finish in a
campaign script's output (each RUNS_DIR's logs/campaign.log and the files given with
--campaign-log; minutes), else none (its compute time, the sum of dem's time split, is always
given). The campaign's elapsed time: the sum of the lines of
each RUNS_DIR's logs/campaign_wall, else the time during which at least one run of the
--campaign-log files was running.

z_c within a detection distance: `dem coordination --json` (default: this checkout's
build/dem/dem) on each preparation's prepared.state.
"""
import argparse
import csv
import json
import math
import pathlib
import re
import statistics
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
MAX_ROWS = 300
PACKINGS = ("dense_A", "dense_B", "loose_A", "loose_B")
RATIOS = ("R0", "R0.2", "R1", "R5")
COLUMNS = (
    "step", "time", "stage", "eps1", "eps2", "eps3", "eps_v", "eps_norm", "sigma11", "sigma22",
    "sigma33", "p", "q", "p_cont", "q_cont", "porosity", "coordination", "coordination_walls",
    "coordination_inner", "n_contacts", "n_wall_contacts", "n_rattlers", "e_el", "lambda",
    "unbalanced", "inertial_number", "friction", "suction", "n_bridges", "saturation", "p_cap",
    "q_cap", "p_cont_eq5", "q_cont_eq5", "closure", "closure_lw", "cap_identity", "p_bish",
    "q_bish", "menisci_overlaps", "spheres_with_overlaps", "bridges_in_overlaps")

# The paper's Tables 2-4: initial p (kPa), u_c (kPa), S_w (%), n, z_c.
PAPER_TABLES = {
    "dense_A": dict(p=11.1, n=0.375, z=6.41), "dense_A_wet": dict(p=2, uc=25, sw=7.18, n=0.380, z=6.21),
    "dense_B": dict(p=20.6, n=0.370, z=6.62), "dense_B_wet": dict(p=10, uc=125, sw=0.85, n=0.373, z=6.52),
    "loose_A": dict(p=8.1, n=0.442, z=4.96), "loose_A_wet": dict(p=2, uc=25, sw=4.17, n=0.441, z=4.84),
    "loose_B": dict(p=17.3, n=0.436, z=5.17), "loose_B_wet": dict(p=10, uc=125, sw=0.50, n=0.438, z=5.12),
    "dense_T4": dict(p=11.5, n=0.375, z=6.41),
}
PHI = {"dense": 31.0, "loose": 21.0}  # degrees, the paper's dry Mohr-Coulomb angles (c = 0)
STRAINS = (0.01, 0.02, 0.03)


# --- reading -------------------------------------------------------------------------------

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
    cols = [c for c in COLUMNS if rows and c in rows[0]]
    with open(path, "w", newline="") as handle:
        w = csv.writer(handle, lineterminator="\n")
        w.writerow(cols)
        for r in rows:
            w.writerow([f"{r[c]:.7g}" for c in cols])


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
    """Seconds of the lines of RUNS_DIR/logs/campaign_wall (one per start of the script), and
    how many lines; (None, 0) without the file."""
    try:
        lines = (runs_dir / "logs" / "campaign_wall").read_text().split("\n")
    except OSError:
        return None, 0
    total, count = 0.0, 0
    for line in lines:
        parts = line.split()
        if len(parts) >= 2:
            total += float(parts[1]) - float(parts[0])
            count += 1
    return total, count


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
            runs[name] = decimate(rows)
            write_data(runs[name], data_dir / f"{name}.csv")
    elapsed, starts = 0.0, 0
    for runs_dir in runs_dirs:
        seconds, count = campaign_wall(runs_dir)
        if seconds is not None:
            elapsed += seconds
            starts += count
    if starts:
        prov["elapsed_seconds"] = round(elapsed)
        prov["elapsed_source"] = f"logs/campaign_wall ({starts} starts of the campaign script)"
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


# --- helpers -------------------------------------------------------------------------------

def loading(rows):
    """Rows of the loading (the last stage), strains from its start."""
    last = max(r["stage"] for r in rows)
    return [r for r in rows if r["stage"] == last]


def at(rows, strain, col):
    for a, b in zip(rows, rows[1:]):
        if a["eps_norm"] <= strain <= b["eps_norm"] and b["eps_norm"] > a["eps_norm"]:
            t = (strain - a["eps_norm"]) / (b["eps_norm"] - a["eps_norm"])
            return a[col] + t * (b[col] - a[col])
    return None


def col(rows, name, scale=1.0):
    return [scale * r.get(name, math.nan) for r in rows]


def rel(ours, paper):
    return (ours - paper) / paper if paper else math.nan


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{v:.{digits}g}"


def pct(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{100 * v:+.1f} %"


def duration(seconds):
    return f"{seconds / 3600:.2f} h ({seconds:.0f} s)"


def sin_phi_compression(eta):
    return 3 * eta / (6 + eta)


def sin_phi_extension(eta):
    return 3 * eta / (6 - eta) if eta < 6 else 1.0


def smooth(values, width=7):
    out = []
    for k in range(len(values)):
        w = [v for v in values[max(0, k - width // 2):k + width // 2 + 1] if not math.isnan(v)]
        out.append(statistics.median(w) if w else math.nan)
    return out


# --- the report ------------------------------------------------------------------------------

class Report:
    def __init__(self, runs, facts, out_dir, title, prov=None):
        self.runs, self.facts, self.out, self.title = runs, facts, out_dir, title
        self.prov = prov or {}
        self.md = []
        self.missing = set()

    def run(self, name):
        rows = self.runs.get(name)
        if rows is None:
            self.missing.add(name)
        return rows

    def add(self, text=""):
        self.md.append(text)

    def figure(self, fig, name, caption):
        fig.tight_layout()
        fig.savefig(self.out / name, dpi=100)
        plt.close(fig)
        self.add(f"![{caption}]({name})")
        self.add("")

    def spheres(self, name):
        return self.facts.get(name, {}).get("spheres")

    # Tables 2-4
    def initial_tables(self):
        self.add("## Initial states (Tables 2, 3 and 4)")
        self.add("")
        self.add("Initial state: the first row of the R = 1 test of each packing (the state its "
                 "four tests start from). z_c: this project's convention (spheres with at least "
                 "two contacts, rattlers excluded, Eq. 12) and Yade's `avgNumInteractions` "
                 "convention (wall contacts counted, walls as bodies: `coordination_walls`). "
                 "Relative differences to the paper in brackets.")
        self.add("")
        self.add("| packing | | p (kPa) | u_c (kPa) | S_w (%) | n | z_c | z_c, Yade's count | "
                 "spheres with overlapping menisci |")
        self.add("|---|---|---|---|---|---|---|---|---|")
        for name in PACKINGS + ("dense_T4",):
            for wet in (False, True):
                if name == "dense_T4" and wet:
                    continue
                key = f"{name}_wet" if wet else name
                test = f"{key}_R1"
                rows = self.run(test)
                paper = PAPER_TABLES[key]
                if not rows:
                    self.add(f"| {name} | {'wet' if wet else 'dry'} | not run | | | | | | |")
                    continue
                r = loading(rows)[0]
                p = r["p"] / 1e3
                cells = [f"{p:.3g} ({pct(rel(p, paper['p']))})"]
                if wet:
                    cells.append(f"{r['suction'] / 1e3:g}")
                    sw = 100 * r["saturation"]
                    cells.append(f"{sw:.3g} ({pct(rel(sw, paper['sw']))})")
                else:
                    cells += ["–", "–"]
                cells.append(f"{r['porosity']:.4f} ({pct(rel(r['porosity'], paper['n']))})")
                cells.append(f"{r['coordination']:.3f} ({pct(rel(r['coordination'], paper['z']))})")
                zw = r.get("coordination_walls", math.nan)
                cells.append(f"{zw:.3f} ({pct(rel(zw, paper['z']))})")
                n = self.spheres(test)
                if wet and "spheres_with_overlaps" in r and n:
                    cells.append(f"{100 * r['spheres_with_overlaps'] / n:.1f} % "
                                 f"({int(r['menisci_overlaps'])} cap pairs)")
                else:
                    cells.append("–")
                paper_cells = (f"paper: {paper['p']:g}, {paper.get('uc', '–')}, "
                               f"{paper.get('sw', '–')}, {paper['n']}, {paper['z']}")
                self.add(f"| {name} | {'wet' if wet else 'dry'} | " + " | ".join(cells) + " |")
                self.add(f"| | *paper* | *{paper['p']:g}* | *{paper.get('uc', '–')}* | "
                         f"*{paper.get('sw', '–')}* | *{paper['n']}* | *{paper['z']}* | | |")
        self.add("")
        self.zc_verdict()

    def zc_verdict(self):
        """Which z_c convention comes closest to the paper's dry values, in words."""
        errs = {"this project's": [], "Yade's": []}
        for name in PACKINGS + ("dense_T4",):
            rows = self.runs.get(f"{name}_R1")
            if not rows:
                continue
            r, z = loading(rows)[0], PAPER_TABLES[name]["z"]
            errs["this project's"].append(abs(rel(r["coordination"], z)))
            errs["Yade's"].append(abs(rel(r.get("coordination_walls", math.nan), z)))
        if not errs["Yade's"]:
            return
        means = {k: statistics.mean(v) for k, v in errs.items()}
        best = min(means, key=means.get)
        verdict = ("reproduces the paper's dry z_c within 2 %" if means[best] <= 0.02
                   else "does not reproduce the paper's dry z_c")
        ours, yade = means["this project's"], means["Yade's"]
        self.add(f"Mean relative difference of the dry z_c to the paper's: {ours:.1%} "
                 f"in this project's convention, {yade:.1%} in Yade's. The closest, "
                 f"{best} convention, {verdict}.")
        self.add("")
        self.detection()

    def detection(self):
        """z_c of each preparation's final state counting the pairs within eps D_mean."""
        coord = self.prov.get("coordination") or {}
        if not coord:
            return
        self.add("### z_c within a detection distance")
        self.add("")
        self.add("z_c of each preparation's final state (`prepared.state`, the state its tests "
                 "start from; `dem coordination`) counting as contacts the sphere pairs whose "
                 "surface gap is below ε D_mean (ε = 0: the overlapping pairs), in this project's "
                 "convention / Yade's (sphere-wall pairs within the same gap counted), and "
                 "counting the pairs joined by a bridge (contacts or not) with the wall contacts.")
        self.add("")
        eps = DETECTION_EPS
        self.add("| packing | paper z_c | " + " | ".join(f"ε = {e:g}" for e in eps)
                 + " | bridged pairs |")
        self.add("|---|---|" + "---|" * len(eps) + "---|")
        for name in COORDINATION_STATES:
            c = coord.get(name)
            if not c:
                continue
            paper = PAPER_TABLES.get(name, {}).get("z")
            rows = {round(r["eps"], 12): r for r in c["within"]}
            cells = []
            for e in eps:
                r = rows.get(round(e, 12))
                cells.append(f"{r['z']:.2f} / {r['z_walls']:.2f}" if r else "–")
            b = c["bridged"]
            self.add(f"| {name} | {paper if paper else '–'} | " + " | ".join(cells)
                     + f" | {b['z']:.2f} / {b['z_walls']:.2f} |")
        self.add("")
        self.add(self.detection_verdict(coord))
        self.add("")

    @staticmethod
    def matching_eps(rows, key, target):
        """The ε at which z_c (key) reaches `target`, linear between the tabulated ε; None
        outside them."""
        pts = sorted((r["eps"], r[key]) for r in rows)
        for (e0, z0), (e1, z1) in zip(pts, pts[1:]):
            if (z0 - target) * (z1 - target) <= 0 and z1 != z0:
                return e0 + (target - z0) / (z1 - z0) * (e1 - e0)
        return None

    def detection_verdict(self, coord):
        """A table of the ε at which each packing reaches the paper's z_c, per convention, and
        the best single ε of the grid; then the verdict in words."""
        lines = ["The ε at which each packing's z_c reaches the paper's (linear between the "
                 f"tabulated ε; –: not within ε ≤ {DETECTION_EPS[-1]:g}), and the single ε of the "
                 "table closest to the paper's z_c for all of them, with the largest relative "
                 "difference there:", "",
                 "| state | convention | " + " | ".join(PACKINGS) + " | dense_T4 | best single ε "
                 "| largest difference |", "|---|---|" + "---|" * (len(PACKINGS) + 3)]
        explained = []
        for wet in (False, True):
            for key, conv in (("z", "this project's"), ("z_walls", "Yade's")):
                names = [f"{p}_wet" if wet else p for p in PACKINGS] + ([] if wet else ["dense_T4"])
                cells, errs_by_eps = [], {e: [] for e in DETECTION_EPS}
                for n in names:
                    if n not in coord:
                        cells.append("–")
                        continue
                    e = self.matching_eps(coord[n]["within"], key, PAPER_TABLES[n]["z"])
                    cells.append("–" if e is None else f"{e:.2g}")
                    for r in coord[n]["within"]:
                        for g in DETECTION_EPS:
                            if abs(r["eps"] - g) < 1e-12:
                                errs_by_eps[g].append(abs(rel(r[key], PAPER_TABLES[n]["z"])))
                if wet:
                    cells.append("")
                scored = [(max(v), e) for e, v in errs_by_eps.items() if v]
                if not scored:
                    continue
                err, best = min(scored)
                if err <= 0.02:
                    explained.append(f"{'wet' if wet else 'dry'} in {conv} convention")
                lines.append(f"| {'wet' if wet else 'dry'} | {conv} | " + " | ".join(cells)
                             + f" | {best:g} | {err:.1%} |")
        lines.append("")
        if explained:
            lines.append("One detection distance reproduces the paper's z_c within 2 % for: "
                         + ", ".join(explained) + ".")
        else:
            lines.append("No single detection distance of the table reproduces the paper's z_c "
                         "within 2 % for all packings in either convention: the ε that matches "
                         "differs from packing to packing.")
        lines.append("z_c depends on the density too: where n differs from the paper's (the table "
                     "above), a matching ε does not by itself identify the paper's counting.")
        return "\n".join(lines)

    # Fig. 2
    def dilatancy(self):
        self.add("## Fig. 2: the imposed loading paths")
        self.add("")
        self.add("*Paper:* Fig. 2 shows the dilatancy rates of the four paths R ∈ {0, 0.2, 1, 5} "
                 "(Eq. 14): dε1 + 2R dε3 = 0, R = 0 meaning dε1 = 0.")
        self.add("")
        fig, ax = plt.subplots(figsize=(5.5, 4))
        deviations = []
        for rname, c in zip(RATIOS, ("C0", "C1", "C2", "C3")):
            rows = self.run(f"dense_A_{rname}")
            if not rows:
                continue
            rows = loading(rows)
            ax.plot(col(rows, "eps_norm", 100), col(rows, "eps_v", 100), c, label=f"R = {rname[1:]}")
            r = float(rname[1:])
            e = [x["eps_norm"] for x in rows]
            if r == 0:
                ev = [math.sqrt(2) * x for x in e]
            else:
                ev = [(1 - 1 / r) / math.sqrt(1 + 1 / (2 * r * r)) * x for x in e]
            ax.plot([100 * x for x in e], [100 * x for x in ev], "k:", lw=0.8)
            deviations += [abs(x["eps_v"] - y) for x, y in zip(rows, ev)]
        ax.set_xlabel("||ε|| (%)")
        ax.set_ylabel("ε_v (%), compression positive")
        ax.set_title("dense A, dry (dotted: Eq. 14)")
        if ax.lines:
            ax.legend()
        ax.grid(alpha=0.3)
        self.figure(fig, "fig2_paths.png", "volumetric strain against strain norm, four paths")
        if deviations:
            self.add(f"Largest difference between the measured ε_v and Eq. 14's line: "
                     f"{max(deviations):.2g} (absolute strain) over the four paths.")
            self.add("")

    # Figs 3-6
    def contact_stress(self, density, figs):
        self.add(f"## Figs. {figs}: contact stress, dry against wet ({density} packings)")
        self.add("")
        if density == "dense":
            self.add("*Paper:* \"virtually unique behaviours are observed along the contractant or "
                     "isochoric loading paths R ∈ {0; 1; 5}\"; along R = 0.2 a unique behaviour in "
                     "the early stage only, the wet packing then keeping its bearing capacity; all "
                     "responses bounded by the dry Mohr-Coulomb line c = 0, φ = 31°.")
        else:
            self.add("*Paper:* less agreement than for dense packings: a unique relation for R = 0 "
                     "only, approximated along R = 5; along R = 1 agreement only while p_cont stays "
                     "constant (the dry packing then liquefies, the wet one dilates); along "
                     "R = 0.2 the wet stresses do not vanish; the dry limit φ = 21° also bounds "
                     "the wet contact stresses.")
        self.add("")
        fig, ax = plt.subplots(2, 4, figsize=(16, 7), sharex=True)
        table = []
        for j, rname in enumerate(RATIOS):
            for pack, c in ((f"{density}_A", "C0"), (f"{density}_B", "C3")):
                dry, wet = self.run(f"{pack}_{rname}"), self.run(f"{pack}_wet_{rname}")
                for rows, style, label in ((dry, "-", "dry"), (wet, "--", "wet")):
                    if not rows:
                        continue
                    rows = loading(rows)
                    x = col(rows, "eps_norm", 100)
                    ax[0, j].plot(x, col(rows, "p_cont", 1e-3), c + style,
                                  label=f"{pack[-1]} {label}")
                    ax[1, j].plot(x, col(rows, "q_cont", 1e-3), c + style)
                if dry and wet:
                    d, w = loading(dry), loading(wet)
                    for s in STRAINS:
                        pd, pw = at(d, s, "p_cont"), at(w, s, "p_cont")
                        qd, qw = at(d, s, "q_cont"), at(w, s, "q_cont")
                        if None in (pd, pw, qd, qw):
                            continue
                        table.append((pack, rname, s, pd, pw, qd, qw))
            ax[0, j].set_title(f"R = {rname[1:]}")
            ax[1, j].set_xlabel("||ε|| (%)")
        ax[0, 0].set_ylabel("p_cont (kPa)")
        ax[1, 0].set_ylabel("q_cont (kPa)")
        if ax[0, 0].lines:
            ax[0, 0].legend(fontsize=8)
        for a in ax.flat:
            a.grid(alpha=0.3)
        self.figure(fig, f"fig_{density}_contact_stress.png",
                    f"{density}: p_cont and q_cont against ||ε||, dry solid, wet dashed")
        if table:
            self.add("| packing | path | ||ε|| | p_cont dry | p_cont wet | wet/dry | q_cont dry "
                     "| q_cont wet | wet/dry |")
            self.add("|---|---|---|---|---|---|---|---|---|")
            for pack, rname, s, pd, pw, qd, qw in table:
                self.add(f"| {pack} | {rname} | {100 * s:g} % | {pd / 1e3:.3g} | {pw / 1e3:.3g} | "
                         f"{fmt(pw / pd if abs(pd) > 100 else math.nan)} | {qd / 1e3:.3g} | "
                         f"{qw / 1e3:.3g} | {fmt(qw / qd if abs(qd) > 100 else math.nan)} |")
            self.add("")
            self.add("Stresses in kPa; a ratio is not given where the dry stress has vanished "
                     "(below 0.1 kPa).")
            self.add("")
        self.pq_plane(density)

    def pq_plane(self, density):
        fig, ax = plt.subplots(figsize=(6.5, 5))
        etas_c, etas_e = [], []
        pmax = 0.0
        for pack, c in ((f"{density}_A", "C0"), (f"{density}_B", "C3")):
            for rname in RATIOS:
                for wet, style in ((False, "-"), (True, "--")):
                    rows = self.runs.get(f"{pack}{'_wet' if wet else ''}_{rname}")
                    if not rows:
                        continue
                    rows = loading(rows)
                    p, q = col(rows, "p_cont", 1e-3), col(rows, "q_cont", 1e-3)
                    ax.plot(p, q, c + style, lw=0.8)
                    pmax = max(pmax, max(p))
                    for pi, qi in zip(p, q):
                        if pi > 0.3:  # kPa: ratios of vanishing stresses are noise
                            (etas_c if qi >= 0 else etas_e).append(abs(qi) / pi)
        phi = PHI[density]
        s = math.sin(math.radians(phi))
        xs = [0, 1.05 * pmax]
        ax.plot(xs, [6 * s / (3 - s) * x for x in xs], "k-", lw=1, label=f"φ = {phi:g}° (paper, dry)")
        ax.plot(xs, [-6 * s / (3 + s) * x for x in xs], "k-", lw=1)
        fitted = None
        if etas_c:
            sc = min(1.0, sin_phi_compression(max(etas_c)))
            se = min(1.0, sin_phi_extension(max(etas_e))) if etas_e else sc
            fitted = (math.degrees(math.asin(sc)), math.degrees(math.asin(se)))
            sf = math.sin(math.radians(fitted[0]))
            ax.plot(xs, [6 * sf / (3 - sf) * x for x in xs], "k:", lw=1,
                    label=f"φ = {fitted[0]:.1f}° (fitted, compression)")
            sf = math.sin(math.radians(fitted[1]))
            ax.plot(xs, [-6 * sf / (3 + sf) * x for x in xs], "k-.", lw=1,
                    label=f"φ = {fitted[1]:.1f}° (fitted, extension)")
        ax.set_xlabel("p_cont (kPa)")
        ax.set_ylabel("q_cont (kPa)")
        ax.set_title(f"{density}: contact stress paths (A blue, B red; wet dashed)")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        self.figure(fig, f"fig_{density}_pq.png", f"{density}: p_cont-q_cont plane")
        if fitted:
            self.add(f"Largest stress ratio over all {density} runs, dry and wet: φ = "
                     f"{fitted[0]:.1f}° in compression (q > 0) and {fitted[1]:.1f}° in extension "
                     f"(q < 0), against the paper's {phi:g}° (from q = 6 sin φ p/(3 ∓ sin φ)).")
            self.add("")

    # Fig. 7
    def dissipation(self):
        self.add("## Fig. 7: dissipation index λ (Eq. 22) along the dense A dry paths")
        self.add("")
        self.add("*Paper:* the less dissipative the path, the more marked the effective-stress "
                 "nature of σ^cont (R = 0 most); λ of R = 0.2 meaningless beyond ||ε|| ≈ 1 % "
                 "where the stresses vanish.")
        self.add("")
        fig, ax = plt.subplots(figsize=(6, 4))
        for rname, c in zip(RATIOS, ("C0", "C1", "C2", "C3")):
            rows = self.run(f"dense_A_{rname}")
            if not rows:
                continue
            rows = loading(rows)[1:]
            ax.plot(col(rows, "eps_norm", 100), smooth(col(rows, "lambda")), c,
                    label=f"R = {rname[1:]}")
        ax.set_ylim(0, 1.5)
        ax.set_xlabel("||ε|| (%)")
        ax.set_ylabel("λ (running median of 7 rows)")
        if ax.lines:
            ax.legend()
        ax.grid(alpha=0.3)
        self.figure(fig, "fig7_lambda.png", "lambda against strain norm, dense A dry")

    # Fig. 8
    def friction(self):
        self.add("## Fig. 8: no frictional threshold (μ = ∞), loose packings along R = 5")
        self.add("")
        self.add("*Paper:* with μ = ∞ the dry-wet comparison shows an enhanced effective "
                 "character of σ^cont, against μ = 0.5.")
        self.add("")
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        rows_out = []
        for pack, c in (("loose_A", "C0"), ("loose_B", "C3")):
            for suffix, style, label in (("_R5", "-", "μ = 0.5 dry"), ("_wet_R5", "--", "μ = 0.5 wet"),
                                         ("_R5_muinf", "-", "μ = ∞ dry"),
                                         ("_wet_R5_muinf", "--", "μ = ∞ wet")):
                rows = self.run(pack + suffix)
                if not rows:
                    continue
                rows = loading(rows)
                lw = 2.2 if "muinf" in suffix else 1.0
                x = col(rows, "eps_norm", 100)
                ax[0].plot(x, col(rows, "p_cont", 1e-3), c + style, lw=lw,
                           label=f"{pack[-1]}, {label}")
                ax[1].plot(x, col(rows, "q_cont", 1e-3), c + style, lw=lw)
            for mu, dry_s, wet_s in (("0.5", "_R5", "_wet_R5"), ("∞", "_R5_muinf", "_wet_R5_muinf")):
                d, w = self.runs.get(pack + dry_s), self.runs.get(pack + wet_s)
                if d and w:
                    d, w = loading(d), loading(w)
                    vals = []
                    for s in STRAINS:
                        qd, qw = at(d, s, "q_cont"), at(w, s, "q_cont")
                        vals.append(qw / qd if qd and qw and abs(qd) > 100 else math.nan)
                    rows_out.append((pack, mu, vals))
        ax[0].set_ylabel("p_cont (kPa)")
        ax[1].set_ylabel("q_cont (kPa)")
        if ax[0].lines:
            ax[0].legend(fontsize=7)
        for a in ax:
            a.set_xlabel("||ε|| (%)")
            a.grid(alpha=0.3)
        self.figure(fig, "fig8_friction.png", "loose R = 5, mu = 0.5 and infinite, dry and wet")
        if rows_out:
            self.add("| packing | μ | q_cont wet/dry at 1 % | at 2 % | at 3 % |")
            self.add("|---|---|---|---|---|")
            for pack, mu, vals in rows_out:
                self.add(f"| {pack} | {mu} | " + " | ".join(fmt(v) for v in vals) + " |")
            self.add("")

    # Fig. 9
    def bishop(self):
        self.add("## Fig. 9 and Table 4: Bishop's stress against the dry stress")
        self.add("")
        self.add("*Paper:* along R = 1 and 5 the wet Bishop stress (χ = S_w, Eq. 23) deviates "
                 "significantly from the dry stress of the Table 4 packing, and violates the dry "
                 "plastic limit, while σ^cont agrees.")
        self.add("")
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        for j, rname in enumerate(("R1", "R5")):
            dry, wet = self.run(f"dense_T4_{rname}"), self.run(f"dense_B_wet_{rname}")
            if dry:
                d = loading(dry)
                x = col(d, "eps_norm", 100)
                ax[j].plot(x, col(d, "p", 1e-3), "C0-", label="p dry (T4)")
                ax[j].plot(x, col(d, "q", 1e-3), "C1-", label="q dry (T4)")
            if wet:
                w = loading(wet)
                x = col(w, "eps_norm", 100)
                ax[j].plot(x, col(w, "p_bish", 1e-3), "C0--", label="p Bishop, wet B")
                ax[j].plot(x, col(w, "q_bish", 1e-3), "C1--", label="q Bishop, wet B")
                ax[j].plot(x, col(w, "p_cont", 1e-3), "C0:", label="p_cont, wet B")
                ax[j].plot(x, col(w, "q_cont", 1e-3), "C1:", label="q_cont, wet B")
            ax[j].set_title(f"R = {rname[1:]}")
            ax[j].set_xlabel("||ε|| (%)")
            ax[j].grid(alpha=0.3)
        ax[0].set_ylabel("kPa")
        if ax[0].lines:
            ax[0].legend(fontsize=7)
        self.figure(fig, "fig9_bishop.png", "Bishop stress of wet B against the dry T4 stress")

    # Numbers the paper states
    def text_numbers(self):
        self.add("## Numbers the paper states in its text")
        self.add("")
        self.add("Loose packings along R = 0.2, at the start of the test:")
        self.add("")
        self.add("| packing | \\|p_cap\\|/p | paper | \\|p_cap\\|/p_cont | paper |")
        self.add("|---|---|---|---|---|")
        for pack, paper in (("loose_A", (3.0, 0.75)), ("loose_B", (0.72, 0.42))):
            rows = self.run(f"{pack}_wet_R0.2")
            if not rows:
                self.add(f"| {pack} | not run | {paper[0]} | | {paper[1]} |")
                continue
            r = loading(rows)[0]
            a, b = abs(r["p_cap"]) / r["p"], abs(r["p_cap"]) / r["p_cont"]
            self.add(f"| {pack} | {a:.3g} ({pct(rel(a, paper[0]))}) | {paper[0]} | "
                     f"{b:.3g} ({pct(rel(b, paper[1]))}) | {paper[1]} |")
        self.add("")
        self.add("Per run: the largest Eq. 2 closure (wet runs), unbalanced force ratio and "
                 "inertial number over the loading (the paper: unbalanced forces below 1 %).")
        self.add("")
        self.add("| run | closure max | unbalanced max | inertial number max |")
        self.add("|---|---|---|---|")
        for name in sorted(self.runs):
            rows = self.runs[name]
            lr = loading(rows)[1:] or rows
            closure = max((r.get("closure", math.nan) for r in lr), default=math.nan)
            unb = max(r["unbalanced"] for r in lr)
            inert = max(r["inertial_number"] for r in lr)
            self.add(f"| {name} | {fmt(closure, 2) if 'closure' in rows[0] else '–'} | "
                     f"{unb:.2g} | {inert:.2g} |")
        self.add("")

    # Overlapping menisci
    def overlaps(self):
        self.add("## Overlapping menisci along the wet paths")
        self.add("")
        self.add("The share of spheres on which two bridges' wetted caps overlap "
                 "(docs/menisci-overlaps.md): there the pendular model's isolated bridges no "
                 "longer describe the liquid.")
        self.add("")
        fig, ax = plt.subplots(figsize=(7, 4.2))
        any_plot = False
        for pack, c in zip(PACKINGS, ("C0", "C1", "C2", "C3")):
            for rname, style in zip(RATIOS, ("-", "--", "-.", ":")):
                name = f"{pack}_wet_{rname}"
                rows = self.runs.get(name)
                n = self.spheres(name)
                if not rows or not n or "spheres_with_overlaps" not in rows[0]:
                    continue
                rows = loading(rows)
                ax.plot(col(rows, "eps_norm", 100),
                        [100 * r["spheres_with_overlaps"] / n for r in rows], c + style,
                        label=f"{pack} {rname}")
                any_plot = True
        if any_plot:
            ax.set_xlabel("||ε|| (%)")
            ax.set_ylabel("spheres with overlapping menisci (%)")
            ax.legend(fontsize=6, ncol=2)
            ax.grid(alpha=0.3)
            self.figure(fig, "fig_overlaps.png", "share of spheres with overlapping menisci")
        else:
            plt.close(fig)
            self.add("No wet run with the overlap columns in this campaign.")
            self.add("")

    # Scatter
    def scatter(self):
        self.add("## Run-to-run scatter: three sample seeds, R = 1")
        self.add("")
        self.add("The same preparation with three sample seeds, tested dry and wet along R = 1: "
                 "mean and standard deviation of q_cont and of the wet/dry ratio. A dry-wet "
                 "difference counts as a difference when it exceeds twice the ratio's standard "
                 "deviation.")
        self.add("")
        rows = []
        self.scatter_stats = {}
        for pack in ("dense_A", "loose_A"):
            for s in STRAINS:
                dry_v, wet_v, ratios = [], [], []
                for k in ("", "_seed2", "_seed3"):
                    d, w = self.runs.get(f"{pack}{k}_R1"), self.runs.get(f"{pack}{k}_wet_R1")
                    if not (d and w):
                        continue
                    qd, qw = at(loading(d), s, "q_cont"), at(loading(w), s, "q_cont")
                    if qd is None or qw is None:
                        continue
                    dry_v.append(qd / 1e3)
                    wet_v.append(qw / 1e3)
                    if abs(qd) > 100:
                        ratios.append(qw / qd)
                if len(dry_v) < 2:
                    continue
                sd = statistics.stdev(ratios) if len(ratios) > 1 else math.nan
                self.scatter_stats[(pack, s)] = (statistics.mean(ratios) if ratios else math.nan, sd)
                rows.append(f"| {pack} | {100 * s:g} % | {statistics.mean(dry_v):.3g} ± "
                            f"{statistics.stdev(dry_v):.2g} | {statistics.mean(wet_v):.3g} ± "
                            f"{statistics.stdev(wet_v):.2g} | "
                            f"{fmt(statistics.mean(ratios)) if ratios else '–'} ± {fmt(sd, 2)} | "
                            f"{len(dry_v)} |")
        if rows:
            self.add("| packing | ||ε|| | q_cont dry (kPa) | q_cont wet (kPa) | wet/dry | seeds |")
            self.add("|---|---|---|---|---|---|")
            for r in rows:
                self.add(r)
        else:
            self.add("No two seeds of one packing have both R = 1 tests in this campaign.")
        self.add("")

    # Prepared under suction
    SUCTION_VARIANTS = (("", "dry", "-"), ("_wet", "wet: dry packing, bridges at contacts", "--"),
                        ("_wetnear", "wet: dry packing, bridges within rupture", "-."),
                        ("_suction", "wet: prepared under suction", ":"))

    def suction(self):
        self.add("## A packing prepared under suction")
        self.add("")
        self.add("The wet packings above are the dry ones with bridges switched on at their "
                 "contacts. Two other wet states of the same packings, along R = 1 at u_c = "
                 "25 kPa: the dry packing with bridges at every pair closer than its rupture gap "
                 "(contacts and near-contacts, `wetnear`), and a packing prepared under suction "
                 "(`suction`): the same cloud compressed with capillarity on from the start, "
                 "bridges forming at every contact made during the compression and lasting to "
                 "their rupture gap, the walls servoed on σ^cont to the same target (the dry p) "
                 "as the wet state of §3.1.")
        self.add("")
        present = [(pack, k) for pack in ("dense_A", "loose_A")
                   for k, _, _ in self.SUCTION_VARIANTS if self.runs.get(f"{pack}{k}_R1")]
        if not any(k == "_suction" for _, k in present):
            self.add("No packing prepared under suction in this campaign "
                     "(`SUCTION=1 scripts/dem_paper_campaign.sh`).")
            self.add("")
            return
        coord = self.prov.get("coordination") or {}
        self.add("| packing | state | p (kPa) | p_cont (kPa) | S_w (%) | n | z_c | bridged z_c | "
                 "bridges |")
        self.add("|---|---|---|---|---|---|---|---|---|")
        for pack, k in present:
            r = loading(self.runs[f"{pack}{k}_R1"])[0]
            label = next(lab for kk, lab, _ in self.SUCTION_VARIANTS if kk == k)
            c = coord.get(f"{pack}{k}")
            bridged = f"{c['bridged']['z']:.2f}" if c else "–"
            sw = f"{100 * r['saturation']:.3g}" if "saturation" in r else "–"
            nb = f"{int(r['n_bridges'])}" if "n_bridges" in r else "–"
            self.add(f"| {pack} | {label} | {r['p'] / 1e3:.3g} | {r['p_cont'] / 1e3:.3g} | {sw} | "
                     f"{r['porosity']:.4f} | {r['coordination']:.3f} | {bridged} | {nb} |")
        self.add("")
        fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
        table = []
        for j, pack in enumerate(("dense_A", "loose_A")):
            dry = self.runs.get(f"{pack}_R1")
            for (k, label, style), c in zip(self.SUCTION_VARIANTS, ("k", "C0", "C2", "C3")):
                rows = self.runs.get(f"{pack}{k}_R1")
                if not rows:
                    continue
                rows = loading(rows)
                x = col(rows, "eps_norm", 100)
                ax[0, j].plot(x, col(rows, "p_cont", 1e-3), c + style, label=label)
                ax[1, j].plot(x, col(rows, "q_cont", 1e-3), c + style)
                if k and dry:
                    d = loading(dry)
                    vals = []
                    for st in STRAINS:
                        pd, pw = at(d, st, "p_cont"), at(rows, st, "p_cont")
                        qd, qw = at(d, st, "q_cont"), at(rows, st, "q_cont")
                        vals.append((pw / pd if pd and pw is not None and abs(pd) > 100 else math.nan,
                                     qw / qd if qd and qw is not None and abs(qd) > 100 else math.nan))
                    table.append((pack, label, k, vals))
            ax[0, j].set_title(f"{pack}, R = 1")
            ax[1, j].set_xlabel("||ε|| (%)")
        ax[0, 0].set_ylabel("p_cont (kPa)")
        ax[1, 0].set_ylabel("q_cont (kPa)")
        ax[0, 0].legend(fontsize=7)
        for a in ax.flat:
            a.grid(alpha=0.3)
        self.figure(fig, "fig_suction.png", "R = 1 contact stress of the dry, wetted and "
                    "suction-prepared packings")
        self.add("| packing | wet state | p_cont wet/dry at 1 % | 2 % | 3 % | q_cont wet/dry at 1 % "
                 "| 2 % | 3 % |")
        self.add("|---|---|---|---|---|---|---|---|")
        for pack, label, _, vals in table:
            self.add(f"| {pack} | {label} | " + " | ".join(fmt(v[0]) for v in vals) + " | "
                     + " | ".join(fmt(v[1]) for v in vals) + " |")
        self.add("")
        self.suction_findings = []
        for pack in ("dense_A", "loose_A"):
            byk = {k: v for p_, _, k, v in table if p_ == pack}
            if "_wet" not in byk or "_suction" not in byk:
                continue
            # The largest strain of STRAINS at which both ratios exist (a dry loose packing
            # along R = 1 liquefies: its ratios end there).
            k = next((k for k in reversed(range(len(STRAINS)))
                      if not any(math.isnan(v) for v in byk["_wet"][k] + byk["_suction"][k])), None)
            if k is None:
                continue
            pw, qw = byk["_wet"][k]
            ps, qs = byk["_suction"][k]
            rd = loading(self.runs[f"{pack}_R1"])[0]
            rs = loading(self.runs[f"{pack}_suction_R1"])[0]
            closer = abs(qs - 1) < abs(qw - 1)
            line = (f"- {pack}, R = 1, at ||ε|| = {100 * STRAINS[k]:g} %: σ^cont wet/dry of the "
                    f"packing prepared under suction p_cont {fmt(ps)}, q_cont {fmt(qs)}, against "
                    f"{fmt(pw)} and {fmt(qw)} for the dry packing made wet: the suction-prepared "
                    "packing " + ("comes closer to the dry response" if closer else
                                  "does not close the gap")
                    + f". It is a different packing: n = {rs['porosity']:.3f} against the dry "
                    f"{rd['porosity']:.3f}, z_c = {rs['coordination']:.2f} against "
                    f"{rd['coordination']:.2f} (capillary cohesion during the compression holds "
                    "the grains in a looser fabric).")
            if "_wetnear" in byk:
                pn, qn = byk["_wetnear"][k]
                line += (f" Near-contact bridges on the dry fabric (`wetnear`, n = "
                         f"{loading(self.runs[f'{pack}_wetnear_R1'])[0]['porosity']:.3f}): p_cont "
                         f"{fmt(pn)}, q_cont {fmt(qn)} wet/dry"
                         + ((f", |q_cont wet/dry - 1| = {abs(qn - 1):.2f} against "
                             f"{abs(qw - 1):.2f} for the wet state of §3.1"
                             + (" (below the dry response)" if qn < 1 else "") + ".")
                            if not math.isnan(qn) else "."))
                r0 = loading(self.runs[f"{pack}_wetnear_R1"])[0]
                if "n_wall_contacts" in r0 and "n_wall_contacts" in rd:
                    line += (f" Its total p at the start is {r0['p'] / 1e3:.2g} kPa: the bridges "
                             f"alone hold σ^cont at the target, with {int(r0['n_wall_contacts'])} "
                             f"wall contacts against the dry packing's "
                             f"{int(rd['n_wall_contacts'])}, so the first part of the loading "
                             "brings the walls back into contact (q_cont stays near 0 there).")
            self.suction_findings.append(line)

    # Run times
    def wall_times(self):
        self.add("## Run times")
        self.add("")
        self.add("Each run on one thread, JOBS = 2 runs at once on the 2-core machine. Wall: the "
                 "run's `wall_seconds` (the campaign script's record, resumptions summed), or its "
                 "start and finish in the campaign script's output (minutes); compute: the sum of "
                 "dem's time split (neighbour search, forces, integration, output) from the run's "
                 "log, every resumption included.")
        self.add("")
        self.add("| run | steps | wall (s) | wall from | compute (s) |")
        self.add("|---|---|---|---|---|")
        for name in sorted(self.runs):
            f = self.facts.get(name, {})
            self.add(f"| {name} | {f.get('steps', '–')} | {f.get('wall_seconds', '–')} | "
                     f"{f.get('wall_source', '–')} | {f.get('compute_seconds', '–')} |")
        self.add("")
        walls = [f["wall_seconds"] for f in self.facts.values() if "wall_seconds" in f]
        compute = sum(f.get("compute_seconds", 0) for f in self.facts.values())
        text = (f"Sum over the {len(self.facts)} runs: compute {duration(compute)}; wall "
                f"{duration(sum(walls))} over the {len(walls)} runs with a wall time")
        if "elapsed_seconds" in self.prov:
            text += (f". The campaign's elapsed time on 2 cores: "
                     f"{duration(self.prov['elapsed_seconds'])}, from "
                     f"{self.prov['elapsed_source']}")
        else:
            text += ". The campaign's elapsed time is not known from these runs"
        self.add(text + ".")
        self.add("")

    def comparison(self):
        self.add("## Where the project agrees with the paper, and where it does not")
        self.add("")
        lines = []
        for pack in ("dense_A", "dense_B", "loose_A", "loose_B"):
            for rname in RATIOS:
                d, w = self.runs.get(f"{pack}_{rname}"), self.runs.get(f"{pack}_wet_{rname}")
                if not (d and w):
                    continue
                qd, qw = at(loading(d), 0.03, "q_cont"), at(loading(w), 0.03, "q_cont")
                pd, pw = at(loading(d), 0.03, "p_cont"), at(loading(w), 0.03, "p_cont")
                if None in (qd, qw, pd, pw):
                    continue
                base = "dense_A" if pack.startswith("dense") else "loose_A"
                mean_sd = getattr(self, "scatter_stats", {}).get((base, 0.03))
                if abs(qd) < 100:
                    verdict = "dry stresses vanish, wet ones do not" if abs(qw) > 1000 else \
                        "both vanish"
                else:
                    ratio = qw / qd
                    scattered = bool(mean_sd) and not math.isnan(mean_sd[1])
                    tol = max(2 * mean_sd[1], 0.05) if scattered else 0.05
                    band = (f"±{tol:.2f}, twice the seeds' scatter" if scattered
                            else f"±{tol:.2f}, a fixed band: no seed scatter in this campaign")
                    verdict = (f"wet/dry q_cont {ratio:.2f}: "
                               + (f"within {band} (agrees)" if abs(ratio - 1) <= tol
                                  else f"beyond {band} (differs)"))
                lines.append(f"- {pack} R = {rname[1:]} at ||ε|| = 3 %: {verdict}; p_cont wet/dry "
                             f"{fmt(pw / pd if abs(pd) > 100 else math.nan)}.")
        if lines:
            self.add("Dry against wet contact stress at the end of each test (the paper's claim: "
                     "unique behaviour for dense R ∈ {0, 1, 5}; for loose, R = 0 only):")
            self.add("")
            for line in lines:
                self.add(line)
            self.add("")
        self.add("The wet packings of Tables 2-3 are the dry packings with bridges switched on at "
                 "their contacts and σ^cont servoed back to the dry pressure (the paper's §3.1), "
                 "so that the initial σ^cont, n and z_c match the dry ones; bridges then form at "
                 "new contacts only.")
        self.add("")
        for line in getattr(self, "suction_findings", []):
            self.add(line)
        if getattr(self, "suction_findings", None):
            self.add("")

    def write(self, provenance):
        header = [f"# {self.title}", "",
                  "Generated by `scripts/paper_report.py` from the campaign's series files; the "
                  "data behind every table and figure are in `data/` (at most 300 rows per run) "
                  "and `provenance.json`. Redraw without rerunning: "
                  "`scripts/paper_report.py --from-data DIR`.", ""]
        if provenance:
            header += [f"Commit: `{provenance.get('commit', 'unknown')}`. Runs: "
                       f"{len(self.runs)}.", ""]
        unfinished = sorted(n for n, f in self.facts.items() if not f.get("finished", True))
        if unfinished:
            header += ["Not finished when the report was written, running or interrupted (their "
                       "curves stop where the run was): " + ", ".join(f"`{m}`" for m in unfinished) + ".", ""]
        if self.missing:
            header += ["Not run (or not in this campaign): " +
                       ", ".join(f"`{m}`" for m in sorted(self.missing)) + ".", ""]
        (self.out / "README.md").write_text("\n".join(header + self.md) + "\n")


def git_commit():
    try:
        return subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short=12", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("paths", nargs="*", metavar="RUNS_DIR ... OUT_DIR",
                    help="campaign outputs (runs/paper, runs/paper5k), then the report directory")
    ap.add_argument("--from-data", metavar="DIR", help="redraw DIR's report from its data/")
    ap.add_argument("--title", default="The paper's campaign, reproduced")
    ap.add_argument("--commit", help="commit the runs were made at (default: this checkout's)")
    ap.add_argument("--campaign-log", action="append", default=[], metavar="FILE",
                    help="the campaign script's output, for the wall times of runs without "
                         "wall_seconds (repeatable)")
    ap.add_argument("--dem", default=str(ROOT / "build" / "dem" / "dem"),
                    help="dem executable for the coordination numbers (default: %(default)s)")
    a = ap.parse_args()
    if a.from_data:
        if a.paths:
            ap.error("--from-data takes no RUNS_DIR or OUT_DIR")
        out = pathlib.Path(a.from_data)
        runs, facts, prov = load_runs(None, out, True)
    else:
        if len(a.paths) < 2:
            ap.error("RUNS_DIR and OUT_DIR are required (or --from-data DIR)")
        runs_dirs, out = [pathlib.Path(d) for d in a.paths[:-1]], pathlib.Path(a.paths[-1])
        for d in runs_dirs:
            if not d.is_dir():
                sys.exit(f"paper_report.py: {d} is not a directory")
        for c in a.campaign_log:
            if not pathlib.Path(c).is_file():
                sys.exit(f"paper_report.py: --campaign-log {c}: no such file")
        dem = pathlib.Path(a.dem)
        if not (dem.is_file() and dem.stat().st_mode & 0o111):
            print(f"paper_report.py: no dem executable at {dem}: the report has no coordination "
                  "numbers within detection distances (--dem PATH)", file=sys.stderr)
            dem = None
        out.mkdir(parents=True, exist_ok=True)
        runs, facts, prov = load_runs(runs_dirs, out, False, a.campaign_log, dem)
        tables = sorted({f["table"]["file"]: f["table"] for f in facts.values() if "table" in f}.values(),
                        key=lambda t: t["file"])
        prov.update({"commit": a.commit or git_commit(), "tables": tables, "runs": facts})
        prov["compute_seconds_total"] = round(sum(f.get("compute_seconds", 0) for f in facts.values()))
        walls = [f["wall_seconds"] for f in facts.values() if "wall_seconds" in f]
        prov["wall_seconds_total"] = round(sum(walls))
        prov["runs_with_wall_seconds"] = len(walls)
        (out / "provenance.json").write_text(json.dumps(prov, indent=1, sort_keys=True) + "\n")
    if not runs:
        sys.exit("paper_report.py: no runs with a series.csv")
    rep = Report(runs, facts, out, a.title, prov)
    rep.initial_tables()
    rep.dilatancy()
    rep.contact_stress("dense", "3-4")
    rep.contact_stress("loose", "5-6")
    rep.dissipation()
    rep.friction()
    rep.bishop()
    rep.text_numbers()
    rep.overlaps()
    rep.scatter()
    rep.suction()
    rep.comparison()
    rep.wall_times()
    rep.write(prov)
    print(f"wrote {out / 'README.md'} ({len(runs)} runs)")


if __name__ == "__main__":
    main()
