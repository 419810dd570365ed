"""The report's counterparts of the paper's Figs. 2-9: the imposed loading paths against Eq. 14,
dry against wet contact stress of the dense and loose packings with their p_cont-q_cont planes
and fitted friction angles, the dissipation index λ, the frictionless-threshold (μ = ∞) tests
and Bishop's stress against the dry stress.
"""
import math

import matplotlib.pyplot as plt

from .paper import PHI, RATIOS, STRAINS, sin_phi_compression, sin_phi_extension
from .series import at, col, fmt, loading, smooth


class PaperFigures:
    """Report sections of the paper's figures (a mixin of Report)."""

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
