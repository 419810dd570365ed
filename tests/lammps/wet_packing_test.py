#!/usr/bin/env python3
"""Checks a run of lammps/examples/wet_packing.in (its screen output, argument 1) at every thermo
row of the loading stage, for the R of the run (argument 2):

- the total mean and deviatoric stress of LAMMPS's virial equal the pair's Love-Weber sums,
  p = p_cont + p_cap and q = q_cont + q_cap, to 1e-12 of |p_cont| + |p_cap| (two independent
  sums over the same pair forces, in different orders: about 1e-16 per pair, 1e4 pairs), once
  the pair's box volume (at the force evaluation) is carried to compute pressure's (after fix
  deform's update of the step): a factor exp(d eps_V/dt dt);
- the strains follow Eq. 14: eps_xx = eps_yy = -eps_zz / (2 R) (R = 0: eps_zz = 0,
  eps_xx = eps_yy), and ||eps|| grows at the imposed rate, to 1e-12 absolute (the logarithm of
  box lengths rounded to 1e-16 relative);
- S_w is in (0, 1), bridges and contacts are present.
"""

import math
import re
import sys

REL_STRESS = 1e-12
ABS_STRAIN = 1e-12


def loading_rows(text):
    """The thermo rows of the last run (the loading) as dicts keyed by column name."""
    blocks = re.findall(r"^ *(Step .*)\n((?:(?! *Loop time).*\n)*?) *Loop time", text, re.M)
    if not blocks:
        raise SystemExit("no thermo block in the output")
    header, body = blocks[-1]
    names = header.split()
    rows = []
    for line in body.splitlines():
        fields = line.split()
        if len(fields) != len(names):
            continue
        try:
            rows.append(dict(zip(names, map(float, fields))))
        except ValueError:
            continue
    return rows


def main():
    text = open(sys.argv[1]).read()
    R = float(sys.argv[2])
    rates = re.search(r"^load rates: eps_zz (\S+) eps_xx (\S+) 1/s, dt (\S+) s", text, re.M)
    if not rates:
        raise SystemExit("no 'load rates' line in the output")
    rate_zz, rate_xx, dt = map(float, rates.groups())
    rows = loading_rows(text)
    if len(rows) < 3:
        raise SystemExit(f"only {len(rows)} thermo rows in the loading stage")
    failures = []

    def check(ok, message):
        if not ok:
            failures.append(message)

    for row in rows:
        step = int(row["Step"])
        scale = abs(row["v_p_cont"]) + abs(row["v_p_cap"])
        check(scale > 0, f"step {step}: no stress")
        # The pair's sums use the box of the force evaluation; compute pressure the box after
        # fix deform's update at the end of the step (none at step 0, the run's set-up).
        volume_ratio = math.exp((rate_zz + 2 * rate_xx) * dt) if step > 0 else 1.0
        for total, cont, cap in (("v_p", "v_p_cont", "v_p_cap"), ("v_q", "v_q_cont", "v_q_cap")):
            diff = row[total] - volume_ratio * (row[cont] + row[cap])
            check(abs(diff) <= REL_STRESS * scale,
                  f"step {step}: {total} - {cont} - {cap} = {diff:.3e} (scale {scale:.3e})")
        ezz, exx, eyy = row["v_eps_zz"], row["v_eps_xx"], row["v_eps_yy"]
        expect_xx = exx if R == 0 else -ezz / (2 * R)
        check(abs(exx - eyy) <= ABS_STRAIN, f"step {step}: eps_xx {exx} != eps_yy {eyy}")
        check(abs(exx - expect_xx) <= ABS_STRAIN, f"step {step}: eps_xx {exx}, Eq. 14 {expect_xx}")
        if R == 0:
            check(abs(ezz) <= ABS_STRAIN, f"step {step}: eps_zz {ezz} != 0 for R = 0")
        t = step * dt
        check(abs(ezz - rate_zz * t) <= ABS_STRAIN, f"step {step}: eps_zz {ezz}, rate t {rate_zz * t}")
        check(abs(exx - rate_xx * t) <= ABS_STRAIN, f"step {step}: eps_xx {exx}, rate t {rate_xx * t}")
        check(0 < row["v_S_w"] < 1, f"step {step}: S_w = {row['v_S_w']} not in (0, 1)")
        check(row["c_p[13]"] > 0, f"step {step}: no bridge")
        check(row["c_p[14]"] > 0, f"step {step}: no contact")
    last = rows[-1]
    check(last["Step"] > 0 and abs(last["v_eps_zz"]) + abs(last["v_eps_xx"]) > 0, "no strain imposed")
    worst = max(abs(r["v_p"] - (math.exp((rate_zz + 2 * rate_xx) * dt) if r["Step"] > 0 else 1) *
                    (r["v_p_cont"] + r["v_p_cap"])) / (abs(r["v_p_cont"]) + abs(r["v_p_cap"]))
                for r in rows)
    print(f"{len(rows)} loading rows, R = {R}: eps_zz {last['v_eps_zz']:.4e}, eps_xx "
          f"{last['v_eps_xx']:.4e}, p {last['v_p']:.5g} Pa (p_cont {last['v_p_cont']:.5g}, p_cap "
          f"{last['v_p_cap']:.5g}), S_w {last['v_S_w']:.4g}, {last['c_p[13]']:.0f} bridges; "
          f"worst |p - p_cont - p_cap| / scale {worst:.2e}")
    for f in failures[:20]:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
