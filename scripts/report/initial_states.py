"""The report's initial states: Tables 2-4 (p, u_c, S_w, n and z_c of each packing's first
loading row against the paper's, in this project's and Yade's z_c conventions), which convention
comes closest, and z_c of each preparation's final state within detection distances with the
distance at which each packing reaches the paper's z_c.
"""
import math
import statistics

from .campaign import COORDINATION_STATES, DETECTION_EPS
from .paper import PACKINGS, PAPER_TABLES
from .series import loading, pct, rel


class InitialStates:
    """Report sections of Tables 2-4 (a mixin of Report)."""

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
