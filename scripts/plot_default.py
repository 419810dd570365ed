#!/usr/bin/python3
"""The default job's figure and summary: the dry and the wet default packing along R = 1.

    scripts/plot_default.py OUT_DIR

OUT_DIR holds `dry/` and `wet/`, the outputs of `dem run dem/scenes/default.toml` and of
`dem run dem/scenes/default_wet.toml --from dry/prepared.state`. Writes OUT_DIR/stress.png:
(a) p_cont and q_cont (Eq. 3) against ||eps||, dry solid, wet dashed; (b) the wet total p, p_cap
(Eq. 4) and Bishop's p with chi = S_w (Eq. 23), with the dry p for reference; (c) the degree of
saturation S_w (Eq. 6) and the bridge count. Prints a Markdown summary at the start and the
end of the loading.
"""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def loading_rows(directory):
    """The rows of a run's last stage (the loading), led by the row that ended the stage before
    it at ||eps|| = 0 (strains are measured from the loading's start)."""
    path = pathlib.Path(directory) / "series.csv"
    with open(path, newline="") as handle:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(handle)]
    if not rows:
        sys.exit(f"{path} has no rows")
    last = max(r["stage"] for r in rows)
    first = next(k for k, r in enumerate(rows) if r["stage"] == last)
    loading = rows[first:]
    if first > 0:
        start = dict(rows[first - 1])
        start["eps_norm"] = 0.0
        loading.insert(0, start)
    return loading


def column(rows, name):
    return [r[name] for r in rows]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    dry, wet = loading_rows(out / "dry"), loading_rows(out / "wet")
    if "p_cap" not in wet[0]:
        sys.exit(f"{out / 'wet'}/series.csv has no capillary columns (a dry run?)")
    kpa = 1e-3
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
    e_d = [100 * e for e in column(dry, "eps_norm")]
    e_w = [100 * e for e in column(wet, "eps_norm")]

    ax[0].plot(e_d, [kpa * v for v in column(dry, "p_cont")], "C0-", label="p_cont dry")
    ax[0].plot(e_w, [kpa * v for v in column(wet, "p_cont")], "C0--", label="p_cont wet")
    ax[0].plot(e_d, [kpa * v for v in column(dry, "q_cont")], "C1-", label="q_cont dry")
    ax[0].plot(e_w, [kpa * v for v in column(wet, "q_cont")], "C1--", label="q_cont wet")
    ax[0].set_title("(a) contact stress, dry and wet")
    ax[0].set_ylabel("kPa")

    ax[1].plot(e_w, [kpa * v for v in column(wet, "p")], "C2--", label="p wet (total)")
    ax[1].plot(e_w, [kpa * v for v in column(wet, "p_cap")], "C3--", label="p_cap (Eq. 4)")
    ax[1].plot(e_w, [kpa * v for v in column(wet, "p_bish")], "C4--",
               label="Bishop p, chi = S_w (Eq. 23)")
    ax[1].plot(e_d, [kpa * v for v in column(dry, "p")], "C2-", label="p dry")
    ax[1].axhline(0.0, color="0.7", lw=0.8)
    ax[1].set_title("(b) wet stresses")
    ax[1].set_ylabel("kPa")

    ax[2].plot(e_w, [100 * v for v in column(wet, "saturation")], "C0--", label="S_w")
    ax[2].set_ylabel("S_w (%)")
    ax[2].set_title("(c) saturation and bridges")
    twin = ax[2].twinx()
    twin.plot(e_w, column(wet, "n_bridges"), "C1--", label="bridges")
    if "spheres_with_overlaps" in wet[0]:
        twin.plot(e_w, column(wet, "spheres_with_overlaps"), "C3:",
                  label="spheres with overlapping menisci")
    twin.set_ylabel("count")
    lines = ax[2].get_legend_handles_labels()
    lines2 = twin.get_legend_handles_labels()
    ax[2].legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="center right")
    for a in ax:
        a.set_xlabel("||eps|| (%)")
        a.grid(alpha=0.3)
    for a in ax[:2]:
        a.legend(fontsize=8)
    fig.suptitle("Default job: 1,000 spheres, R = 1, dry and wet (u_c = 25 kPa, theta = 10 deg)")
    fig.tight_layout()
    fig.savefig(out / "stress.png", dpi=110)

    def fmt(v, scale=kpa, digits=2):
        return f"{v * scale:.{digits}f}"

    print(f"| run | ||eps|| | p (kPa) | q (kPa) | p_cont (kPa) | q_cont (kPa) | p_cap (kPa) "
          f"| S_w (%) | bridges | n |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, rows in (("dry", dry), ("wet", wet)):
        for r in (rows[0], rows[-1]):
            wet_cols = ("p_cap" in r)
            print(f"| {name} | {100 * r['eps_norm']:.2f} % | {fmt(r['p'])} | {fmt(r['q'])} "
                  f"| {fmt(r['p_cont'])} | {fmt(r['q_cont'])} "
                  f"| {fmt(r['p_cap']) if wet_cols else '-'} "
                  f"| {fmt(r['saturation'], 100) if wet_cols else '-'} "
                  f"| {int(r['n_bridges']) if wet_cols else '-'} | {r['porosity']:.4f} |")
    print(f"figure: {out / 'stress.png'}")


if __name__ == "__main__":
    main()
