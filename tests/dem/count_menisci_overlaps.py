#!/usr/bin/env python3
"""Independent count of overlapping menisci in a wet dem run's last snapshot.

Reads the run's last bridges and particles snapshots (VTU, ASCII), recounts the pairs of
bridges whose wetted caps overlap on a shared sphere (angle between the two directions from the
sphere's centre < the sum of the bridges' filling angles on that sphere: delta1 on the smaller
sphere, delta2 on the larger), and compares with the series' last row (menisci_overlaps,
spheres_with_overlaps, bridges_in_overlaps) and the snapshot's per-bridge `overlaps`.

The snapshot holds 9 significant digits: pairs within 1e-6 of the threshold are ambiguous, and
the counts may differ by at most their number. Exit 0 on agreement, 1 otherwise.

Usage: count_menisci_overlaps.py RUN_DIR
"""
import csv
import math
import pathlib
import re
import sys


def arrays(path):
    text = pathlib.Path(path).read_text()
    out = {}
    for m in re.finditer(r'<DataArray[^>]*Name="([^"]+)"[^>]*>(.*?)</DataArray>', text, re.S):
        out[m.group(1)] = m.group(2).split()
    return out


def main(run):
    run = pathlib.Path(run)
    snaps = sorted((run / "snapshots").glob("bridges_*.vtu"))
    if not snaps:
        print(f"no bridges snapshot in {run}/snapshots")
        return 1
    last = snaps[-1]
    b = arrays(last)
    p = arrays(last.with_name(last.name.replace("bridges_", "particles_")))
    pos = [float(v) for v in b["position"]]
    pos = [pos[3 * k:3 * k + 3] for k in range(len(pos) // 3)]
    radius = [float(v) for v in p["radius"]]
    conn = [int(v) for v in b["connectivity"]]
    d1 = [float(v) for v in b["delta1"]]
    d2 = [float(v) for v in b["delta2"]]
    reported = [int(v) for v in b["overlaps"]]
    nb = len(d1)
    caps = [[] for _ in radius]  # per sphere: (bridge, unit direction, half-angle)
    for k in range(nb):
        i, j = conn[2 * k], conn[2 * k + 1]
        if d1[k] == 0.0 and d2[k] == 0.0:  # not evaluated
            continue
        l = [pos[j][a] - pos[i][a] for a in range(3)]
        n = math.sqrt(sum(x * x for x in l))
        e = [x / n for x in l]
        di, dj = (d1[k], d2[k]) if radius[i] <= radius[j] else (d2[k], d1[k])
        caps[i].append((k, e, di))
        caps[j].append((k, [-x for x in e], dj))
    pairs = spheres = ambiguous = 0
    per_bridge = [0] * nb
    for c in caps:
        any_overlap = False
        for a in range(len(c)):
            for q in range(a + 1, len(c)):
                s = c[a][2] + c[q][2]
                dot = sum(c[a][1][x] * c[q][1][x] for x in range(3))
                margin = dot - math.cos(s) if s < math.pi else 1.0
                if abs(margin) < 1e-6:
                    ambiguous += 1
                if margin > 0.0:
                    any_overlap = True
                    pairs += 1
                    per_bridge[c[a][0]] += 1
                    per_bridge[c[q][0]] += 1
        spheres += any_overlap
    bridges = sum(1 for v in per_bridge if v > 0)

    with open(run / "series.csv", newline="") as f:
        row = list(csv.DictReader(f))[-1]
    series = {k: int(float(row[k])) for k in
              ("menisci_overlaps", "spheres_with_overlaps", "bridges_in_overlaps")}
    counted = {"menisci_overlaps": pairs, "spheres_with_overlaps": spheres,
               "bridges_in_overlaps": bridges}
    print(f"{last.name}: {nb} bridges on {len(radius)} spheres; independent count {counted}, "
          f"series {series}, {ambiguous} pairs within 1e-6 of the threshold")
    ok = all(abs(series[k] - counted[k]) <= ambiguous for k in counted)
    mismatched = sum(1 for u, v in zip(per_bridge, reported) if u != v)
    if mismatched > 2 * ambiguous:
        print(f"{mismatched} bridges' snapshot overlap counts differ from the independent count")
        ok = False
    if pairs == 0:
        print("the snapshot has no overlapping menisci: the comparison would not test anything")
        ok = False
    print("agree" if ok else "DIFFER")
    return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
