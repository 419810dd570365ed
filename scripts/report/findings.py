"""The report's sections past the paper's tables and figures: the numbers its text states, the
overlapping menisci along the wet paths, the scatter of three sample seeds, the packings
prepared under suction, where the project agrees with the paper and where it does not, and the
runs' wall and compute times.
"""
import math
import statistics

import matplotlib.pyplot as plt

from .paper import PACKINGS, RATIOS, STRAINS
from .series import at, col, duration, fmt, loading, pct, rel


class Findings:
    """Report sections beyond the paper's figures (a mixin of Report)."""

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
            starts = self.prov.get("campaign_starts", [])
            if len(starts) > 1:
                text += (" (" + ", then ".join(f"{end - start} s with JOBS = {jobs}"
                                               for start, end, jobs, *_ in starts) + ")")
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
                # The seeds' scatter is measured along R = 1: it judges the R = 1 tests only.
                mean_sd = self.scatter_stats.get((base, 0.03)) if rname == "R1" else None
                if abs(qd) < 100:
                    verdict = "dry stresses vanish, wet ones do not" if abs(qw) > 1000 else \
                        "both vanish"
                else:
                    ratio = qw / qd
                    scattered = bool(mean_sd) and not math.isnan(mean_sd[1])
                    tol = max(2 * mean_sd[1], 0.05) if scattered else 0.05
                    band = (f"±{tol:.2f}, twice the seeds' scatter" if scattered
                            else f"±{tol:.2f}, a fixed band: no seed scatter in this campaign"
                            if not self.scatter_stats.get((base, 0.03))
                            else f"±{tol:.2f}, a fixed band: the seeds' scatter is measured "
                                 "along R = 1 only")
                    # Along a path that unloads the dry packing its q_cont nearly vanishes.
                    gone = " (the dry q_cont has nearly vanished)" if abs(ratio) > 3 else ""
                    # A band of more than ±0.5 (a dry q_cont near zero in some seeds) decides
                    # nothing.
                    inside = ("(undecided: the seeds scatter too much)" if tol > 0.5
                              else "(agrees)")
                    verdict = (f"wet/dry q_cont {ratio:.2f}{gone}: "
                               + (f"within {band} {inside}" if abs(ratio - 1) <= tol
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
        for line in self.suction_findings:
            self.add(line)
        if self.suction_findings:
            self.add("")
