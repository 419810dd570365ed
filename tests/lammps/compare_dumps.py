#!/usr/bin/env python3
"""Compares final LAMMPS dumps (id x y z vx vy vz ...) of the same run on different rank counts
and the 'counts' lines of their logs: counts must be equal, positions and velocities equal to
round-off. Also requires that atoms crossed the given plane (so atoms migrated between ranks).
usage: compare_dumps.py INITIAL.data PLANE_Z LOG1 DUMP1 LOG2 DUMP2 ..."""
import sys


def dump(path):
    rows = {}
    with open(path) as f:
        lines = f.readlines()
    for line in lines[9:]:
        v = line.split()
        rows[int(v[0])] = [float(x) for x in v[1:]]
    return rows


def counts(path):
    with open(path) as f:
        found = [l.strip() for l in f if l.startswith("counts")]
    if not found:
        sys.exit(f"FAIL: no counts line in {path}")
    return found[-1]


def initial_z(path):
    z = {}
    with open(path) as f:
        lines = f.readlines()
    start = next(k for k, l in enumerate(lines) if l.startswith("Atoms"))
    for line in lines[start + 2:]:
        v = line.split()
        if len(v) < 7:
            break
        z[int(v[0])] = float(v[6])
    return z


data, plane = sys.argv[1], float(sys.argv[2])
runs = [(sys.argv[k], sys.argv[k + 1]) for k in range(3, len(sys.argv), 2)]
ref_counts, ref = counts(runs[0][0]), dump(runs[0][1])
print("reference:", ref_counts)
z0 = initial_z(data)
crossed = sum(1 for i, r in ref.items() if (z0[i] - plane) * (r[2] - plane) < 0)
print(f"atoms that crossed z = {plane}: {crossed}")
if crossed == 0:
    sys.exit("FAIL: no atom crossed the rank boundary (no migration tested)")
vmax = max(max(abs(x) for x in r[3:6]) for r in ref.values())
ok = True
for log, path in runs[1:]:
    c, other = counts(log), dump(path)
    dx = max(max(abs(a - b) for a, b in zip(ref[i][0:3], other[i][0:3])) for i in ref)
    dv = max(max(abs(a - b) for a, b in zip(ref[i][3:6], other[i][3:6])) for i in ref)
    print(f"{path}: {c}; max |dx| = {dx:.3g} m ({dx / 2e-3:.3g} D), max |dv| = {dv:.3g} m/s "
          f"({dv / vmax:.3g} of max |v|)")
    if c != ref_counts:
        print("FAIL: counts differ")
        ok = False
    # Round-off: the force sums run in another order on other decompositions.
    if dx > 1e-12 * 2e-3 or dv > 1e-9 * vmax:
        print("FAIL: positions or velocities differ beyond round-off")
        ok = False
sys.exit(0 if ok else 1)
