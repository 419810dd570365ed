#!/usr/bin/env python3
"""Rewrites a bridge table with h5py as a careless or malicious editor would.

usage: tamper_table.py FILE MODE [--drop-digests]
MODE: force_x2, force_negated, volume_x2, rupture_gap_x2 (rupture_surface and
quantities/rupture_gap both, so that they stay consistent), accuracy_tiny (the stated
accuracy attributes set to 1e-15), none. --drop-digests removes every content digest, so that
the file looks like one written before digests existed.
MODE "all" leaves FILE alone and writes FILE.<mode>.h5 and FILE.<mode>.nodigests.h5 for the
four value changes (one Python start-up for all of them).
"""
import shutil
import sys

import h5py

VALUE_MODES = ("force_x2", "force_negated", "volume_x2", "rupture_gap_x2")


def main():
    path, mode = sys.argv[1], sys.argv[2]
    if mode == "all":
        for m in VALUE_MODES:
            for drop in (False, True):
                copy = f"{path}.{m}{'.nodigests' if drop else ''}.h5"
                shutil.copyfile(path, copy)
                tamper(copy, m, drop)
        return
    tamper(path, mode, "--drop-digests" in sys.argv[3:])


def tamper(path, mode, drop):
    with h5py.File(path, "r+") as f:
        for name, group in f.items():
            if not name.startswith("theta_"):
                continue
            q = group["quantities"]
            if mode == "force_x2":
                q["force"][...] = 2.0 * q["force"][...]
            elif mode == "force_negated":
                q["force"][...] = -q["force"][...]
            elif mode == "volume_x2":
                q["volume"][...] = 2.0 * q["volume"][...]
            elif mode == "rupture_gap_x2":
                group["rupture_surface"][...] = 2.0 * group["rupture_surface"][...]
                q["rupture_gap"][...] = 2.0 * q["rupture_gap"][...]
            elif mode == "accuracy_tiny":
                for key in ("accuracy_force_max", "accuracy_volume_max", "accuracy_identity_max"):
                    group.attrs[key] = 1e-15
            elif mode != "none":
                sys.exit(f"unknown mode {mode}")
        if drop:
            def strip(_, obj):
                if isinstance(obj, h5py.Dataset) and "xxh3_64" in obj.attrs:
                    del obj.attrs["xxh3_64"]
            f.visititems(strip)
            del f.attrs["content_digests"]


if __name__ == "__main__":
    main()
