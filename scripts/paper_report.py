#!/usr/bin/python3
"""The paper campaign's report: tables and figures beside the paper's, from the series files.

    scripts/paper_report.py RUNS_DIR OUT_DIR [--title TEXT] [--commit HASH]

RUNS_DIR is a campaign's output (runs/paper or runs/paper5k: one directory per run with its
series.csv, and logs/). Writes OUT_DIR/README.md, its figures (PNG), OUT_DIR/data/RUN.csv (each
run's series decimated to at most 300 rows, the report's columns, 7 significant digits) and
OUT_DIR/provenance.json (commit, table slices and their generation options, each run's steps
and compute time). Runs that are missing are listed as such; the report covers what exists.
`--from-data OUT_DIR` redraws the report from its committed data alone.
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


def load_runs(runs_dir, out_dir, from_data):
    """Every run's decimated rows, by name; writes the data files unless redrawing from them."""
    data_dir = out_dir / "data"
    runs, facts = {}, {}
    if from_data:
        for path in sorted(data_dir.glob("*.csv")):
            runs[path.stem] = read_series(path)
        prov = json.loads((out_dir / "provenance.json").read_text())
        return runs, prov.get("runs", {}), prov
    data_dir.mkdir(parents=True, exist_ok=True)
    for series in sorted(runs_dir.glob("*/series.csv")):
        name = series.parent.name
        rows = read_series(series)
        if not rows:
            continue
        finished = (series.parent / "final.state").exists()
        f = log_facts(runs_dir / "logs" / f"{name}.log")
        if not f:  # preparations log under their scene name
            f = log_facts(runs_dir / "logs" / f"prepare_{name}.log")
        f["finished"] = finished
        f["rows"] = len(rows)
        f["steps"] = int(rows[-1]["step"])
        facts[name] = f
        runs[name] = decimate(rows)
        write_data(runs[name], data_dir / f"{name}.csv")
    return runs, facts, None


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
    def __init__(self, runs, facts, out_dir, title):
        self.runs, self.facts, self.out, self.title = runs, facts, out_dir, title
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
                 f"{best} convention, {verdict}. A count of pairs within a small detection "
                 "distance needs the packings' states, not their series, and is not in this "
                 "report.")
        self.add("")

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
                 "inertial number over the loading (the paper: unbalanced forces below 1 %), and "
                 "the run's size and compute time.")
        self.add("")
        self.add("| run | closure max | unbalanced max | inertial number max | steps | compute (s) |")
        self.add("|---|---|---|---|---|---|")
        for name in sorted(self.runs):
            rows = self.runs[name]
            f = self.facts.get(name, {})
            lr = loading(rows)[1:] or rows
            closure = max((r.get("closure", math.nan) for r in lr), default=math.nan)
            unb = max(r["unbalanced"] for r in lr)
            inert = max(r["inertial_number"] for r in lr)
            self.add(f"| {name} | {fmt(closure, 2) if 'closure' in rows[0] else '–'} | "
                     f"{unb:.2g} | {inert:.2g} | {f.get('steps', '–')} | "
                     f"{f.get('compute_seconds', '–')} |")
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
        self.add("The wet packings here are the dry packings with bridges switched on at their "
                 "contacts and σ^cont servoed back to the dry pressure (the paper's §3.1), so "
                 "that the initial σ^cont, n and z_c match the dry ones; bridges then form at new "
                 "contacts only. A packing prepared under suction (compressed wet from the cloud) "
                 "would also carry bridges at near-contacts; that preparation is not part of this "
                 "campaign.")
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
            header += ["Still running when the report was written (their curves stop where the run "
                       "was): " + ", ".join(f"`{m}`" for m in unfinished) + ".", ""]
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
    ap.add_argument("runs", nargs="?", help="campaign output (runs/paper, runs/paper5k)")
    ap.add_argument("out", nargs="?", help="report directory (docs/paper)")
    ap.add_argument("--from-data", metavar="DIR", help="redraw DIR's report from its data/")
    ap.add_argument("--title", default="The paper's campaign, reproduced")
    ap.add_argument("--commit", help="commit the runs were made at (default: this checkout's)")
    a = ap.parse_args()
    if a.from_data:
        out = pathlib.Path(a.from_data)
        runs, facts, prov = load_runs(None, out, True)
    else:
        if not (a.runs and a.out):
            ap.error("RUNS_DIR and OUT_DIR are required (or --from-data DIR)")
        runs_dir, out = pathlib.Path(a.runs), pathlib.Path(a.out)
        if not runs_dir.is_dir():
            sys.exit(f"paper_report.py: {runs_dir} is not a directory")
        out.mkdir(parents=True, exist_ok=True)
        runs, facts, _ = load_runs(runs_dir, out, False)
        tables = sorted({f["table"]["file"]: f["table"] for f in facts.values() if "table" in f}.values(),
                        key=lambda t: t["file"])
        prov = {"commit": a.commit or git_commit(), "runs_dir": str(runs_dir),
                "tables": tables, "runs": facts}
        prov["compute_seconds_total"] = round(sum(f.get("compute_seconds", 0) for f in facts.values()))
        (out / "provenance.json").write_text(json.dumps(prov, indent=1, sort_keys=True) + "\n")
    if not runs:
        sys.exit("paper_report.py: no runs with a series.csv")
    rep = Report(runs, facts, out, a.title)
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
    rep.comparison()
    rep.write(prov)
    print(f"wrote {out / 'README.md'} ({len(runs)} runs)")


if __name__ == "__main__":
    main()
