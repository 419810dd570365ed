#!/usr/bin/env bash
# scripts/paper_report.py on a stand-in campaign (CTest dem.paper_report_redraws_from_its_data):
#   paper_report_test.sh PAPER_REPORT DEM FIXTURE_DIR WET_FIXTURE_DIR
# The small dry and wet fixtures stand for dense A's R = 1 pair and its two preparations. The
# report writes its tables, figures and data; the wall time comes from the run's wall_seconds,
# the compute time from its log's time split, the elapsed time from logs/campaign_wall, and z_c
# within detection distances from the preparations' states (dem coordination), its ε = 0 value
# being the contacts' z_c of the state's series; the README redrawn from the data alone is the
# same. A RUNS_DIR that does not exist is refused.
set -u
report=$1 dem=$2 dry=$3 wet=$4
fail() {
  echo "FAIL: $*"
  exit 1
}
rm -rf report_runs report && mkdir -p report_runs/logs report_runs/dense_A_R1 \
  report_runs/dense_A report_runs/dense_A_wet || fail "cannot make report_runs"
ln -s "$wet" report_runs/dense_A_wet_R1
for f in series.csv final.state; do ln -s "$dry/$f" "report_runs/dense_A_R1/$f"; done
echo 42 > report_runs/dense_A_R1/wall_seconds
printf '10 30 0\n30 52 0\n' > report_runs/dense_A_R1/wall_segments
echo "[dem] time split: neighbour search 1.00 s (3 rebuilds), forces 2.00 s, integration 0.50 s, output 0.25 s" \
  > report_runs/logs/dense_A_R1.log
printf '100 160 2 0\n200 230 2 143\n' > report_runs/logs/campaign_wall
ln -s "$dry/prep.state" report_runs/dense_A/prepared.state
ln -s "$wet/wet.state" report_runs/dense_A_wet/prepared.state

/usr/bin/python3 "$report" report_runs report --commit test --dem "$dem" > out.txt 2>&1 ||
  fail "the report failed: $(cat out.txt)"
md=report/README.md
grep -q '| dense_A | wet |' $md || fail "no wet row in Table 2"
test -s report/fig_dense_contact_stress.png || fail "no contact stress figure"
test -s report/data/dense_A_wet_R1.csv || fail "no data file"
grep -q '^| dense_A_R1 | [0-9]* | 42 | wall_seconds | 3.8 |$' $md ||
  fail "the run's wall (42 s) and compute (3.75 s) times are not in the run-time table"
grep -q 'elapsed time on 2 cores: 0.03 h (90 s)' $md || fail "the elapsed time is not 90 s"
grep -q '### z_c within a detection distance' $md || fail "no detection-distance table"
grep -q '^| dense_A | 6.41 | ' $md || fail "no detection-distance row for dense_A"
# At ε = 0 the count is the contacts' z_c of the state: the fixture's last series row.
z0=$(/usr/bin/python3 -c "import json; print('%.2f' % json.load(open('report/provenance.json'))['coordination']['dense_A']['within'][0]['z'])")
zs=$(/usr/bin/python3 -c "import csv; print('%.2f' % float(list(csv.DictReader(open('$dry/series.csv')))[-1]['coordination']))")
[ "$z0" = "$zs" ] || fail "z_c at eps = 0 ($z0) is not the packing's contacts' ($zs)"
cp $md first.md
/usr/bin/python3 "$report" --from-data report > /dev/null 2>&1 || fail "the redraw failed"
cmp first.md $md || fail "the README redrawn from the data differs"
/usr/bin/python3 "$report" nowhere report > /dev/null 2>&1 && fail "a missing RUNS_DIR accepted"
echo "paper report: ok"
