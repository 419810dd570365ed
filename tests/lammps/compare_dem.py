#!/usr/bin/env python3
"""Compares LAMMPS (pair style pendular) with dem on the same exported packing (dem_to_lammps):
per-pair forces and sigma^cap, sigma^cont at step 0 to 1e-12 relative; after the run, positions
and stresses, with the measured differences printed and bounded (round-off of a different
summation order, amplified by the packing's dynamics: see docs/lammps.md).
usage: compare_dem.py DIR LAMMPS_LOG STEPS"""
import math
import sys

d, log, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
ok = True


def fail(msg):
    global ok
    print("FAIL:", msg)
    ok = False


def read_reference(path):
    pairs, stress, pos, other = {}, {}, {}, {}
    for line in open(path):
        v = line.split()
        if v[0].startswith("sigma"):
            stress[v[0]] = [float(x) for x in v[1:]]
        elif v[0] == "liquid_volume":
            stress[v[0]] = [float(v[1])]
        elif v[0] == "bridges":
            other = dict(zip(v[0::2], (int(x) for x in v[1::2])))
        elif len(v) == 5:
            pairs[(int(v[0]), int(v[1]))] = [float(x) for x in v[2:]]
        elif len(v) == 4:
            pos[int(v[0])] = [float(x) for x in v[1:]]
    return pairs, stress, pos, other


def thermo(path):
    rows, header = {}, None
    for line in open(path):
        v = line.split()
        if v and v[0] == "Step":
            header = v
            continue
        if header and len(v) == len(header) and v[0].isdigit():
            rows[int(v[0])] = [float(x) for x in v[1:]]
        elif header and v and not v[0].isdigit():
            header = None
    return rows


def rel_sym(a, b):
    scale = max(abs(x) for x in b)
    return max(abs(x - y) for x, y in zip(a, b)) / scale


ref_pairs, ref0, _, _ = read_reference(f"{d}/reference_step0.txt")
_, ref_end, ref_pos, ref_counts = read_reference(f"{d}/reference_final.txt")

# Per-pair forces at step 0 (dump local: ID1 ID2 fx fy fz F_cap F_n flags).
lines = open(f"{d}/lammps_pairs0.txt").read().splitlines()
start = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ENTRIES")) + 1
lmp = {}
for l in lines[start:]:
    v = l.split()
    i, j = int(v[0]), int(v[1])
    f = [float(x) for x in v[2:5]]
    lmp[(i, j)] = f
    lmp[(j, i)] = [-x for x in f]
worst, zero = 0.0, 0
for key, f in ref_pairs.items():
    if key not in lmp:
        fail(f"pair {key} missing in LAMMPS")
        continue
    g = lmp[key]
    mag = math.sqrt(sum(x * x for x in f))
    if mag == 0.0:
        zero += 1
        continue
    worst = max(worst, math.sqrt(sum((x - y) ** 2 for x, y in zip(f, g))) / mag)
extra = sum(1 for (i, j), g in lmp.items() if i < j and (i, j) not in ref_pairs
            and (j, i) not in ref_pairs and any(g))
print(f"step 0: {len(ref_pairs)} dem pairs, worst |F_lammps - F_dem| / |F_dem| = {worst:.3g}; "
      f"{extra} LAMMPS pairs with a force that dem has not")
if worst > 1e-12 or extra:
    fail("per-pair forces at step 0")

rows = thermo(log)
t0, tn = rows[0], rows[steps]
# thermo columns: c_p[1-12] (stresses), c_p[13] bridges, c_p[14] contacts, c_p[17] liquid
# volume, c_p[18-23] sigma^cap from the mu tensors (Eq. 4).
for name, col, n in (("sigma_cap", 0, 6), ("sigma_cont", 6, 6), ("liquid_volume", 14, 1),
                     ("sigma_cap_mu", 15, 6)):
    e0 = rel_sym(t0[col:col + n], ref0[name])
    en = rel_sym(tn[col:col + n], ref_end[name])
    print(f"{name}: step 0 rel. diff {e0:.3g}; step {steps} rel. diff {en:.3g}")
    if e0 > 1e-12:
        fail(f"{name} at step 0")
    if en > 1e-6:
        fail(f"{name} at step {steps}")
print(f"bridges at step {steps}: LAMMPS {int(tn[12])}, dem {ref_counts.get('bridges')}")
if int(tn[12]) != ref_counts.get("bridges"):
    fail("bridge count at the end")

lines = open(f"{d}/lammps_final.txt").read().splitlines()
start = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
dx = 0.0
for l in lines[start:]:
    v = l.split()
    p = [float(x) for x in v[1:4]]
    dx = max(dx, max(abs(a - b) for a, b in zip(p, ref_pos[int(v[0])])))
box = [float(x) for x in lines[5].split()]
print(f"positions at step {steps}: max |x_lammps - x_dem| = {dx:.3g} m "
      f"({dx / (box[1] - box[0]):.3g} of the box)")
if dx > 1e-9 * (box[1] - box[0]):
    fail("positions at the end")
sys.exit(0 if ok else 1)
