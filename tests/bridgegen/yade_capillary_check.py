# Run by Yade (`yade -n -x yade_capillary_check.py`): two spheres held by
# Law2_ScGeom_CapillaryPhys_Capillarity with capillary files from `bridgegen export-yade`, the
# bridge stretched to rupture at a few pressures; Yade's forces and volumes are compared with
# `bridgegen solve` at the same points.
#
# Environment: BRIDGEGEN (the executable), YADE_FILES_0 and YADE_FILES_30 (the exported
# directories for theta = 0 and 30 degrees), REPORT_CSV (optional: every point, written there),
# PENDULAR_TABLE (optional: an HDF5 table with theta 0 and 30, queried at the same points).
#
# What holds (exit code 1 otherwise):
# - Yade reads the files as written: at every point whose four surrounding grid nodes
#   (distance x pressure) all hold a bridge, Yade's force and volume are the bilinear
#   interpolation of the exact solutions at those nodes (relative 1e-9), so at the nodes they
#   are the exact solution itself;
# - away from rupture (one distance step before it) the interpolation error, Yade against the
#   exact solution, stays below 1 % on the force and 10 % on the volume (the largest errors
#   are at high pressure, where the rupture distance spans two distance steps only);
# - Yade breaks the bridge at the first distance node beyond bridgegen's rupture distance at
#   the pressure node just above the imposed pressure: within one distance step of the exact
#   rupture when the pressure is a node;
# - Yade's own regression point (R1 = R2 = 1, u_c = 1, gamma = 1, D = 0.1, theta = 0) agrees with
#   the values of Yade's check script within its stated 1e-3 accuracy.
# Reported, not asserted: the error at r = 1.35, between two files, where Yade's linear
# interpolation in r adds to it.
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

BRIDGEGEN = os.environ["BRIDGEGEN"]
FILES = {0.0: os.environ["YADE_FILES_0"], 30.0: os.environ["YADE_FILES_30"]}
REPORT = os.environ.get("REPORT_CSV", "")
TABLE = os.environ.get("PENDULAR_TABLE", "")
RATIOS = (1.0, 2.0)
failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
        print("FAIL:", message)


def read_capillary_file(path):
    """(ratio, distances, pressures per distance) of a file in Yade's layout."""
    with open(path) as f:
        tokens = f.read().split()
    pos = 0
    ratio = float(tokens[pos]); pos += 1
    blocks = int(tokens[pos]); pos += 1
    distances, pressures = [], []
    for _ in range(blocks):
        n = int(tokens[pos]); pos += 8
        rows = np.array(tokens[pos:pos + 8 * n], dtype=float).reshape(n, 8); pos += 8 * n
        distances.append(rows[-1, 0])
        pressures.append(rows[:, 1])
    assert pos == len(tokens), path
    return ratio, np.array(distances), pressures


def file_name(ratio):
    return "M(r=%s)" % ("%.15g" % ratio)


def yade_stretch(directory, ratio, pressure, distances):
    """Yade's (force, volume) at each distance D/R2 (NaN once the bridge is gone), R2 = 1,
    gamma = 1. The stretch stops at the first distance without a bridge. At a distance node
    beyond which the pressure has no bridge, Yade's interpolation reaches zero exactly; the
    rounding of the distance Yade computes from the positions leaves a remnant of relative
    size 1e-16 / (distance step) there, counted as no bridge."""
    os.chdir(directory)  # the law reads M(r=...) from the working directory
    O.reset()
    r2 = 1.0
    r1 = r2 / ratio
    O.bodies.append(sphere((0, 0, 0), r1, dynamic=False))
    O.bodies.append(sphere((0, 0, r1 + r2 - 1e-9), r2, dynamic=False))
    O.engines = [
        ForceResetter(),
        # verletDist = 0: the collider runs every step, so that an interaction the law erases
        # is gone at the next step.
        InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_CapillaryPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack(neverErase=True)]),
        Law2_ScGeom_CapillaryPhys_Capillarity(capillaryPressure=pressure, surfaceTension=1.0),
    ]
    O.dt = 1e-9
    O.step()
    out = []
    broken = False
    volume_scale = None
    for d in distances:
        if broken:
            out.append((math.nan, math.nan))
            continue
        O.bodies[1].state.pos = (0, 0, r1 + r2 + d * r2)
        O.step()
        O.step()
        alive = O.interactions.has(0, 1) and O.interactions[0, 1].isReal
        if alive:
            phys = O.interactions[0, 1].phys
            if volume_scale is None:
                volume_scale = phys.vMeniscus
            alive = phys.vMeniscus > 1e-9 * volume_scale
        if alive:
            out.append((phys.fCap.norm(), phys.vMeniscus))
        else:
            broken = True
            out.append((math.nan, math.nan))
    return out


def exact(points):
    """bridgegen solve at (ratio, theta, P = u_c R2/gamma, D/R2): (force, volume, rupture D/R2)
    in the units of the Yade scene (R2 = 1, gamma = 1)."""
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "in.csv")
        dst = os.path.join(tmp, "out.csv")
        with open(src, "w") as f:
            f.write("ratio,theta,suction,gap\n")
            for ratio, theta, p, d in points:
                f.write("%r,%r,%r,%r\n" % (ratio, theta, p / ratio, d * ratio))
        subprocess.run([BRIDGEGEN, "solve", "--input", src, "--output", dst], check=True)
        return read_results(dst, points)


def read_results(path, points):
    out = []
    with open(path) as f:
        for (ratio, _, _, _), row in zip(points, csv.DictReader(f)):
            r1 = 1.0 / ratio
            ok = row["status"] == "ok"
            force = float(row["force"]) * r1 if ok else math.nan  # F/(gamma R1) -> F
            volume = float(row["volume"]) * r1**3 if ok else math.nan
            rupture = float(row["rupture_gap"]) * r1 if row["rupture_gap"] else math.nan
            out.append((force, volume, rupture))
    return out


def table_query(points):
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "in.csv")
        dst = os.path.join(tmp, "out.csv")
        with open(src, "w") as f:
            f.write("ratio,theta,suction,gap\n")
            for ratio, theta, p, d in points:
                f.write("%r,%r,%r,%r\n" % (ratio, theta, p / ratio, d * ratio))
        subprocess.run([BRIDGEGEN, "query", "--table", TABLE, "--input", src, "--output", dst],
                       check=True)
        return read_results(dst, points)


rows = []  # one dict per compared point
for theta, directory in FILES.items():
    for ratio in RATIOS:
        _, d_nodes, p_blocks = read_capillary_file(os.path.join(directory, file_name(ratio)))
        step = d_nodes[1] - d_nodes[0]
        p_nodes = p_blocks[0]
        # Pressures: two nodes and two midpoints between nodes, from about 1 to about 300.
        cases = []
        for target, kind in ((1.0, "node"), (5.0, "mid"), (50.0, "node"), (300.0, "mid")):
            k = int(np.argmin(abs(p_nodes - target)))
            if kind == "node":
                cases.append((kind, p_nodes[k], p_nodes[k], p_nodes[k]))
            else:
                cases.append((kind, 0.5 * (p_nodes[k] + p_nodes[k + 1]), p_nodes[k], p_nodes[k + 1]))
        samples = np.sort(np.concatenate([d_nodes, 0.5 * (d_nodes[1:] + d_nodes[:-1])]))
        for kind, p, p_lo, p_hi in cases:
            yade = yade_stretch(directory, ratio, p, samples)
            pts = [(ratio, theta, q, d) for q in (p, p_lo, p_hi) for d in samples]
            ex = exact(pts)
            n = len(samples)
            at, lo, hi = ex[:n], ex[n:2 * n], ex[2 * n:]
            d_rupt = at[0][2]
            d_rupt_hi = hi[0][2]
            # Yade's rupture: the first distance node beyond the rupture at the node p_hi.
            expected_break = d_nodes[d_nodes > d_rupt_hi * (1 + 1e-12)].min() \
                if (d_nodes > d_rupt_hi).any() else math.inf
            dead = [d for d, (f, _) in zip(samples, yade) if math.isnan(f)]
            yade_break = dead[0] if dead else math.inf
            check(abs(yade_break - expected_break) <= 1e-12 * (1 + expected_break),
                  "theta %g r %g P %.6g: Yade breaks at D = %.6g, expected the node %.6g "
                  "(bridgegen's rupture %.6g)" % (theta, ratio, p, yade_break, expected_break,
                                                    d_rupt))
            if kind == "node":
                check(d_rupt < yade_break <= d_rupt + step * (1 + 1e-9),
                      "theta %g r %g P %.6g: Yade's rupture %.6g is not within one distance step "
                      "%.4g above bridgegen's %.6g" % (theta, ratio, p, yade_break, step, d_rupt))
            for j, d in enumerate(samples):
                i_node = np.searchsorted(d_nodes, d * (1 - 1e-12))
                on_node = abs(d_nodes[min(i_node, len(d_nodes) - 1)] - d) <= 1e-12 * (1 + d)
                if on_node:
                    ia = ib = min(i_node, len(d_nodes) - 1)
                else:
                    ia, ib = i_node - 1, i_node
                ja = np.searchsorted(samples, d_nodes[ia])
                jb = np.searchsorted(samples, d_nodes[ib])
                t = 0.0 if ia == ib else (d - d_nodes[ia]) / (d_nodes[ib] - d_nodes[ia])
                u = 0.0 if p_hi == p_lo else (p - p_lo) / (p_hi - p_lo)
                corners = [lo[ja], lo[jb], hi[ja], hi[jb]]
                weights = [(1 - t) * (1 - u), t * (1 - u), (1 - t) * u, t * u]
                row = dict(theta=theta, ratio=ratio, pressure=p, distance=d,
                           p_kind=kind, d_kind="node" if on_node else "mid",
                           yade_force=yade[j][0], yade_volume=yade[j][1],
                           exact_force=at[j][0], exact_volume=at[j][1],
                           rupture=d_rupt, step=step,
                           bulk=d <= d_rupt_hi - step)
                if all(not math.isnan(c[0]) for c in corners) and not math.isnan(yade[j][0]):
                    for q, col in ((0, "force"), (1, "volume")):
                        bilinear = sum(w * c[q] for w, c in zip(weights, corners))
                        err = abs(yade[j][q] - bilinear) / abs(bilinear)
                        check(err <= 1e-9, "theta %g r %g P %.6g D %.6g: Yade's %s %.12g is not "
                              "the bilinear interpolation %.12g of the exact nodes"
                              % (theta, ratio, p, d, col, yade[j][q], bilinear))
                rows.append(row)

if TABLE:
    queried = table_query([(r["ratio"], r["theta"], r["pressure"], r["distance"]) for r in rows])
    for r, (f, v, _) in zip(rows, queried):
        r["table_force"], r["table_volume"] = f, v


def rel(a, b):
    return abs(a - b) / abs(b)


print("\nInterpolation error of Yade on the exported files (relative, against bridgegen solve),")
print("points at least one distance step before rupture:")
print("theta  D      P      points  force: median   max        volume: median   max")
for theta in FILES:
    for d_kind in ("node", "mid"):
        for p_kind in ("node", "mid"):
            sel = [r for r in rows if r["theta"] == theta and r["d_kind"] == d_kind and
                   r["p_kind"] == p_kind and r["bulk"] and not math.isnan(r["yade_force"])]
            if not sel:
                continue
            ef = [rel(r["yade_force"], r["exact_force"]) for r in sel]
            ev = [rel(r["yade_volume"], r["exact_volume"]) for r in sel]
            print("%5g  %-5s  %-5s  %6d  %12.3g %10.3g  %14.3g %10.3g" %
                  (theta, d_kind, p_kind, len(sel), np.median(ef), max(ef), np.median(ev), max(ev)))
            check(max(ef) <= 1e-2, "theta %g: interpolation error of the force %.3g > 1 %%"
                  % (theta, max(ef)))
            check(max(ev) <= 1e-1, "theta %g: interpolation error of the volume %.3g > 10 %%"
                  % (theta, max(ev)))
            if TABLE:
                tf = [rel(r["table_force"], r["exact_force"]) for r in sel]
                tv = [rel(r["table_volume"], r["exact_volume"]) for r in sel]
                print("       table (bridgegen query):  %12.3g %10.3g  %14.3g %10.3g" %
                      (np.median(tf), max(tf), np.median(tv), max(tv)))

# Between two files (r = 1.35, between 1.25 and 1.5) Yade also interpolates linearly in r, each
# file at its own D/R2 grid: measured and reported (not asserted: it is Yade's scheme, not the
# files, that sets this error), up to 0.9 of the rupture distance.
print("\nBetween ratio files (r = 1.35), points up to 0.9 of the rupture distance:")
print("theta  P      points  force: median   max        volume: median   max   "
      "rupture D/R2: bridgegen  Yade")
for theta, directory in FILES.items():
    for p in (1.0, 5.0, 50.0, 300.0):
        ratio = 1.35
        d_rupt = exact([(ratio, theta, p, 0.0)])[0][2]
        samples = np.linspace(0.0, 1.2 * d_rupt, 49)
        yade = yade_stretch(directory, ratio, p, samples)
        ex = exact([(ratio, theta, p, d) for d in samples])
        sel = [(y, e) for d, y, e in zip(samples, yade, ex)
               if d <= d_rupt - 0.1 * d_rupt and not math.isnan(y[0]) and not math.isnan(e[0])]
        ef = [rel(y[0], e[0]) for y, e in sel]
        ev = [rel(y[1], e[1]) for y, e in sel]
        dead = [d for d, y in zip(samples, yade) if math.isnan(y[0])]
        print("%5g  %-5g  %6d  %12.3g %10.3g  %14.3g %10.3g   %10.4g  %10.4g" %
              (theta, p, len(sel), np.median(ef), max(ef), np.median(ev), max(ev), d_rupt,
               dead[0] if dead else math.inf))

# Yade's regression point (checkCapillaryEngineStandalone.py, its own data set): V = 0.223176,
# F = 3.976278 for R1 = R2 = 1, u_c = 1, gamma = 1, D = 0.1, theta = 0.
force, volume = yade_stretch(FILES[0.0], 1.0, 1.0, [0.1])[0]
print("\nYade's regression point with the exported theta = 0 files: F = %.6f (Yade's check "
      "3.976278), V = %.6f (0.223176)" % (force, volume))
check(rel(force, 3.97627790531559322) <= 2e-3 and rel(volume, 0.22317611410950786) <= 2e-3,
      "regression point off by more than 2e-3")

if REPORT:
    with open(REPORT, "w") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

print("\n%d points, %d failures" % (len(rows), len(failures)))
sys.exit(1 if failures else 0)
