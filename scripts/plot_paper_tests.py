#!/usr/bin/python3
"""Dry against wet contact stress along the paper's loading paths (its Figs. 3-6).

    scripts/plot_paper_tests.py [--bishop] OUT.png LABEL=DRY_DIR:WET_DIR [...]
    e.g. scripts/plot_paper_tests.py dense_A.png \\
           R0=runs/paper/dense_A_R0:runs/paper/dense_A_wet_R0 \\
           R1=runs/paper/dense_A_R1:runs/paper/dense_A_wet_R1
         scripts/plot_paper_tests.py --bishop table4.png \\
           R1=runs/paper/dense_T4_R1:runs/paper/dense_B_wet_R1

Each DIR holds a `dem run` output (series.csv). One column of panels per test pair:
p_cont and q_cont (Eq. 3) against ||eps||, dry solid, wet dashed. With --bishop (the paper's
Fig. 9, Table 4) the wet curves are Bishop's p and q with chi = S_w (Eq. 23) instead. It also
prints, per pair, the two stresses at a few strains and the wet/dry ratio, as a Markdown table.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STRAINS = (0.005, 0.01, 0.02, 0.03)  # ||eps|| of the printed table
VANISHED = 100.0  # Pa: below this the dry p_cont or q_cont counts as vanished


def read_series(directory, p_column, q_column):
    """eps_norm and the two stress columns of a run, the latter under the keys "p" and "q"."""
    with open(f"{directory}/series.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows:
        sys.exit(f"{directory}/series.csv has no rows")
    for column in (p_column, q_column):
        if column not in rows[0]:
            sys.exit(f"{directory}/series.csv has no column {column!r} (a dry run?)")
    return {"eps_norm": [float(r["eps_norm"]) for r in rows],
            "p": [float(r[p_column]) for r in rows], "q": [float(r[q_column]) for r in rows]}


def at_strain(series, strain):
    """Linear interpolation of (p, q) at ||eps|| = strain; None beyond the run."""
    eps = series["eps_norm"]
    for k in range(1, len(eps)):
        if eps[k - 1] <= strain <= eps[k] and eps[k] > eps[k - 1]:
            t = (strain - eps[k - 1]) / (eps[k] - eps[k - 1])
            return tuple(series[c][k - 1] + t * (series[c][k] - series[c][k - 1])
                         for c in ("p", "q"))
    return None


def main():
    arguments = sys.argv[1:]
    bishop = bool(arguments) and arguments[0] == "--bishop"
    if bishop:
        arguments = arguments[1:]
    if len(arguments) < 2:
        sys.exit(__doc__)
    wet_columns = ("p_bish", "q_bish") if bishop else ("p_cont", "q_cont")
    wet_name = "wet, Bishop" if bishop else "wet"
    pairs = []
    for argument in arguments[1:]:
        label, _, dirs = argument.partition("=")
        dry, _, wet = dirs.partition(":")
        if not (label and dry and wet):
            sys.exit(f"expected LABEL=DRY_DIR:WET_DIR, got {argument!r}")
        pairs.append((label, read_series(dry, "p_cont", "q_cont"),
                      read_series(wet, *wet_columns)))
    fig, axes = plt.subplots(2, len(pairs), figsize=(3.6 * len(pairs), 6.4), squeeze=False)
    dry_p, dry_q = ("p", "q") if bishop else ("p_cont", "q_cont")  # dry: p = p_cont (u_n = 0)
    print(f"| test | ‖ε‖ | {dry_p} dry / {wet_name} (kPa) | {dry_q} dry / {wet_name} (kPa) "
          "| wet/dry p, q |")
    print("| --- | --- | --- | --- | --- |")
    for col, (label, dry, wet) in enumerate(pairs):
        for row, key in enumerate(("p", "q")):
            axis = axes[row][col]
            for series, style, name in ((dry, "-", "dry"), (wet, "--", wet_name)):
                axis.plot([100 * e for e in series["eps_norm"]],
                          [1e-3 * v for v in series[key]], style, label=name)
            axis.set_xlabel("||eps|| (%)")
            axis.set_ylabel(f"{key}_cont, dry; {wet_columns[row]}, wet (kPa)" if bishop
                            else f"{key}_cont (kPa)")
            axis.grid(alpha=0.3)
            if row == 0:
                axis.set_title(label)
                axis.legend()
        for strain in STRAINS:
            d, w = at_strain(dry, strain), at_strain(wet, strain)
            if d is None or w is None:
                continue
            # A ratio to a vanished dry stress (dilatant paths) means nothing.
            ratio = (f"{w[0] / d[0]:.2f}, {w[1] / d[1]:.2f}" if abs(d[0]) > VANISHED
                     and abs(d[1]) > VANISHED else "dry stress vanished")
            print(f"| {label} | {100 * strain:g} % | {d[0] / 1e3:.1f} / {w[0] / 1e3:.1f} "
                  f"| {d[1] / 1e3:.1f} / {w[1] / 1e3:.1f} | {ratio} |")
    fig.tight_layout()
    fig.savefig(arguments[0], dpi=120)


if __name__ == "__main__":
    main()
