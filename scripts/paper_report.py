#!/usr/bin/python3
"""The paper campaign's report: tables and figures beside the paper's, from the series files.

    scripts/paper_report.py RUNS_DIR [RUNS_DIR ...] OUT_DIR [--title TEXT] [--commit HASH]
        [--campaign-log FILE ...] [--dem PATH]

Each RUNS_DIR is a campaign's output (runs/paper or runs/paper5k: one directory per run with its
series.csv, and logs/); several are merged (a run in two of them: the first one's). Writes
OUT_DIR/README.md, its figures (PNG), OUT_DIR/data/RUN.csv (each run's series decimated to at
most 300 rows, the report's columns, 7 significant digits) and OUT_DIR/provenance.json (commit,
table slices and their generation options, each run's steps, wall and compute time, the
preparations' coordination numbers within detection distances). Runs that are missing are
listed as such; the report covers what exists. `--from-data OUT_DIR` redraws the report from its
committed data alone.

Wall time: a run's wall_seconds (scripts/dem_paper_campaign.sh), else its start and finish in a
campaign script's output (each RUNS_DIR's logs/campaign.log and the files given with
--campaign-log; minutes), else none (its compute time, the sum of dem's time split, is always
given). The campaign's elapsed time: the sum of the lines of
each RUNS_DIR's logs/campaign_wall, else the time during which at least one run of the
--campaign-log files was running.

z_c within a detection distance: `dem coordination --json` (default: this checkout's
build/dem/dem) on each preparation's prepared.state.
"""
import argparse
import pathlib
import sys

# The report's modules (scripts/report/) beside this script, whatever the current directory.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from report.campaign import ROOT, load_runs, write_provenance  # noqa: E402
from report.document import write_report  # noqa: E402


DEFAULT_TITLE = "The paper's campaign, reproduced"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("paths", nargs="*", metavar="RUNS_DIR ... OUT_DIR",
                    help="campaign outputs (runs/paper, runs/paper5k), then the report directory")
    ap.add_argument("--from-data", metavar="DIR", help="redraw DIR's report from its data/")
    ap.add_argument("--title", help="the report's title (default: the one in the provenance with "
                    "--from-data, else \"The paper's campaign, reproduced\")")
    ap.add_argument("--commit", help="commit the runs were made at (default: this checkout's)")
    ap.add_argument("--campaign-log", action="append", default=[], metavar="FILE",
                    help="the campaign script's output, for the wall times of runs without "
                         "wall_seconds (repeatable)")
    ap.add_argument("--dem", default=str(ROOT / "build" / "dem" / "dem"),
                    help="dem executable for the coordination numbers (default: %(default)s)")
    a = ap.parse_args()
    if a.from_data:
        if a.paths:
            ap.error("--from-data takes no RUNS_DIR or OUT_DIR")
        out = pathlib.Path(a.from_data)
        runs, facts, prov = load_runs(None, out, True)
        title = a.title or prov.get("title", DEFAULT_TITLE)
    else:
        if len(a.paths) < 2:
            ap.error("RUNS_DIR and OUT_DIR are required (or --from-data DIR)")
        runs_dirs, out = [pathlib.Path(d) for d in a.paths[:-1]], pathlib.Path(a.paths[-1])
        for d in runs_dirs:
            if not d.is_dir():
                sys.exit(f"paper_report.py: {d} is not a directory")
        for c in a.campaign_log:
            if not pathlib.Path(c).is_file():
                sys.exit(f"paper_report.py: --campaign-log {c}: no such file")
        dem = pathlib.Path(a.dem)
        if not (dem.is_file() and dem.stat().st_mode & 0o111):
            print(f"paper_report.py: no dem executable at {dem}: the report has no coordination "
                  "numbers within detection distances (--dem PATH)", file=sys.stderr)
            dem = None
        out.mkdir(parents=True, exist_ok=True)
        runs, facts, prov = load_runs(runs_dirs, out, False, a.campaign_log, dem)
        title = a.title or DEFAULT_TITLE
        prov["title"] = title
        write_provenance(out, prov, facts, a.commit)
    if not runs:
        sys.exit("paper_report.py: no runs with a series.csv")
    write_report(runs, facts, out, title, prov)
    print(f"wrote {out / 'README.md'} ({len(runs)} runs)")


if __name__ == "__main__":
    main()
