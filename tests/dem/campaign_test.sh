#!/usr/bin/env bash
# scripts/dem_paper_campaign.sh with a stand-in dem executable (CTest dem.campaign_script):
#   campaign_test.sh CAMPAIGN_SCRIPT
# 1. Every scene runs once, one thread each, a level's runs before the next level's; a run with
#    final.state is skipped, one with a checkpoint resumes from it; dem's exit 3 (max_steps)
#    counts as finished. 2. A second start runs nothing. 3. A failed run stops the campaign
#    after its level, with a message and a non-zero exit. 4. JOBS=0 is refused. Wall times: a
#    finished run's wall_seconds is the sum of its segments (a resumed run's earlier segments,
#    one of them cut short by a killed script, included); each start of the script adds a line
#    to logs/campaign_wall.
set -u
script=$1
fail() {
  echo "FAIL: $*"
  exit 1
}

# make_tree DIR: a repository stand-in with the script and a fake dem that logs its calls.
make_tree() {
  local t=$1
  rm -rf "$t" && mkdir -p "$t/scripts" "$t/build/dem" "$t/dem/scenes/paper" "$t/dem/scenes/paper5k" ||
    fail "cannot make $t"
  cp "$script" "$t/scripts/dem_paper_campaign.sh" || fail "cannot copy $script"
  cat > "$t/build/dem/dem" <<'EOF'
#!/usr/bin/env bash
# dem run dem/scenes/SET/NAME.toml --output OUT --threads 1 [--restart FILE]
name=$(basename "$2" .toml)
out=$4
log=$(dirname "$0")
echo "$name $*" >> "$log/calls.log"
echo "start $name" >> "$log/events.log"
mkdir -p "$out"
# One long preparation: a level that did not wait for it would start beside it.
if [ "$name" = prepare_dense_T4 ]; then sleep 0.6; else sleep 0.1; fi
echo "end $name" >> "$log/events.log"
[ -n "${FAIL_SCENE:-}" ] && [ "$name" = "$FAIL_SCENE" ] && exit 1
case $name in prepare_*) touch "$out/prepared.state" ;; esac
touch "$out/final.state"
[ "$name" = loose_A_R5 ] && exit 3
exit 0
EOF
  chmod +x "$t/build/dem/dem"
}

# 1. A campaign with one finished preparation and one interrupted test.
make_tree t1
mkdir -p t1/runs/paper/dense_B t1/runs/paper/loose_A_R0
touch t1/runs/paper/dense_B/prepared.state t1/runs/paper/dense_B/final.state
touch t1/runs/paper/loose_A_R0/checkpoint.state
echo 7 > t1/runs/paper/dense_B/wall_seconds
# loose_A_R0's earlier life: a 40 s segment that failed, then one of a killed script (started at
# 1000, its log last written at 1025).
echo "100 140 1" > t1/runs/paper/loose_A_R0/wall_segments
echo 1000 > t1/runs/paper/loose_A_R0/wall_started
mkdir -p t1/runs/paper/logs && touch -d @1025 t1/runs/paper/logs/loose_A_R0.log
JOBS=2 TABLE4=1 bash t1/scripts/dem_paper_campaign.sh t1/build > t1/out.txt 2>&1 ||
  fail "the campaign failed: $(cat t1/out.txt)"
calls=t1/build/dem/calls.log
# 4 packings: 3 preparations (dense_B done) + T4, 16 + 2 dry tests, 4 wet preparations, 16 wet
# tests.
[ "$(wc -l < "$calls")" -eq 42 ] || fail "expected 42 runs, got $(wc -l < "$calls")"
[ "$(cut -d' ' -f1 "$calls" | sort | uniq -d | wc -l)" -eq 0 ] || fail "a scene ran twice"
grep -q "^prepare_dense_B " "$calls" && fail "the finished preparation ran again"
grep -q "^prepare_dense_A .*--output runs/paper/dense_A --threads 1$" "$calls" ||
  fail "a preparation's output is not runs/paper/PACKING"
grep -q "^loose_A_R0 .*--restart runs/paper/loose_A_R0/checkpoint.state" "$calls" ||
  fail "the interrupted test did not resume from its checkpoint"
grep -q "loose_A_R5: finished.*max_steps" t1/out.txt || fail "exit 3 not reported as finished"
# Levels: 1 dry preparations, 2 dry tests and wet preparations, 3 wet tests. No run starts
# before every run of the levels below it has ended.
awk -v n1=4 -v n2=22 'BEGIN { total[1] = n1; total[2] = n2 }
     { l = 2; if ($2 ~ /^prepare_/ && $2 !~ /_wet$/) l = 1; if ($2 ~ /_wet_R/) l = 3;
       if ($1 == "start") { for (k = 1; k < l; ++k) if (open[k] > 0 || ended[k] < total[k]) bad = 1;
                            ++open[l] }
       else { --open[l]; ++ended[l] } }
     END { exit bad }' t1/build/dem/events.log ||
  fail "a run started before the level it needs had ended"

# Wall times: every run that ran has one, the resumed one adds its 65 s of earlier segments,
# the skipped preparation keeps its own.
for d in dense_A dense_A_R1 loose_B_wet_R5 dense_T4_R5; do
  w=$(cat "t1/runs/paper/$d/wall_seconds" 2> /dev/null) || fail "no wall_seconds in $d"
  [[ $w =~ ^[0-9]+$ ]] && [ "$w" -le 5 ] || fail "$d: wall_seconds '$w', expected 0-5 s"
done
w=$(cat t1/runs/paper/loose_A_R0/wall_seconds)
[ "$w" -ge 65 ] && [ "$w" -le 70 ] || fail "resumed run: wall_seconds $w, expected 65-70 s"
[ "$(wc -l < t1/runs/paper/loose_A_R0/wall_segments)" -eq 3 ] || fail "resumed run: not 3 segments"
grep -q "^1000 1025 killed$" t1/runs/paper/loose_A_R0/wall_segments ||
  fail "the killed segment was not closed at its log's last write"
[ ! -e t1/runs/paper/loose_A_R0/wall_started ] || fail "wall_started left behind"
[ "$(cat t1/runs/paper/dense_B/wall_seconds)" = 7 ] || fail "the skipped run's wall time changed"
[ "$(wc -l < t1/runs/paper/logs/campaign_wall)" -eq 1 ] || fail "no campaign_wall line"
read -r c0 c1 cj crc < t1/runs/paper/logs/campaign_wall
[ "$cj" = 2 ] && [ "$crc" = 0 ] && [ $((c1 - c0)) -ge 1 ] || fail "campaign_wall: '$c0 $c1 $cj $crc'"
grep -q "dense_A_R1: finished" t1/runs/paper/logs/campaign.log || fail "no campaign.log"

# 2. Started again: everything is done.
: > "$calls"
JOBS=2 TABLE4=1 bash t1/scripts/dem_paper_campaign.sh t1/build > t1/out2.txt 2>&1 ||
  fail "the second start failed"
[ ! -s "$calls" ] || fail "the second start ran $(wc -l < "$calls") scenes"
[ "$(wc -l < t1/runs/paper/logs/campaign_wall)" -eq 2 ] || fail "the second start left no line"

# 3. A failure in level 2 stops the campaign after that level.
make_tree t3
FAIL_SCENE=dense_A_R1 JOBS=2 bash t3/scripts/dem_paper_campaign.sh t3/build dense_A \
  > t3/out.txt 2>&1 && fail "a failed run went unreported"
grep -q "dense_A_R1: FAILED (exit 1)" t3/out.txt || fail "no message for the failed run"
grep -q "level 2: a run failed" t3/out.txt || fail "no message for the stopped campaign"
[ ! -e t3/runs/paper/dense_A_R1/wall_seconds ] || fail "a failed run has a wall_seconds"
grep -q " 1$" t3/runs/paper/dense_A_R1/wall_segments || fail "the failed segment not recorded"
grep -q " 2 1$" t3/runs/paper/logs/campaign_wall || fail "the failed campaign's exit not recorded"
grep -q "_wet_R" t3/build/dem/calls.log && fail "a wet test ran after the failure"
[ "$(grep -c "^dense_A_R" t3/build/dem/calls.log)" -eq 4 ] || fail "level 2 did not finish"

# 4. Bad JOBS, a missing scene set.
JOBS=0 bash t1/scripts/dem_paper_campaign.sh t1/build > /dev/null 2>&1
[ $? -eq 2 ] || fail "JOBS=0 accepted"
SCENES=nowhere bash t1/scripts/dem_paper_campaign.sh t1/build > /dev/null 2>&1
[ $? -eq 2 ] || fail "a missing scene set accepted"

# 5. Another scene set with the extra scenes: mu = inf along loose R = 5 and the two more
# seeds of dense A and loose A (R = 1), dry and wet, in runs/paper5k/.
make_tree t5
SCENES=paper5k EXTRA=1 JOBS=2 bash t5/scripts/dem_paper_campaign.sh t5/build > t5/out.txt 2>&1 ||
  fail "the paper5k campaign failed: $(cat t5/out.txt)"
calls5=t5/build/dem/calls.log
# 40 runs of the four packings, 4 mu = inf tests, 4 seed preparations, each with an R = 1 test,
# a wet preparation and a wet R = 1 test.
[ "$(wc -l < "$calls5")" -eq 60 ] || fail "expected 60 runs, got $(wc -l < "$calls5")"
grep -q "^loose_B_wet_R5_muinf run dem/scenes/paper5k/loose_B_wet_R5_muinf.toml --output runs/paper5k/loose_B_wet_R5_muinf" "$calls5" ||
  fail "the wet mu = inf test of loose B did not run from the paper5k set"
grep -q "^prepare_dense_A_seed3 .*--output runs/paper5k/dense_A_seed3 " "$calls5" ||
  fail "a seed's preparation did not write runs/paper5k/PACKING_seedK"
grep -q "^dense_A_seed2_wet_R1 " "$calls5" || fail "a seed's wet test did not run"

# 5b. MUINF=1 and SEEDS=1 apart; an explicit flag wins over EXTRA; a flag other than 0 or 1 is
# refused, naming it.
for c in "MUINF=1:44" "SEEDS=1:56" "EXTRA=1 MUINF=0:56" "EXTRA=1 SEEDS=0:44"; do
  make_tree t5b
  env ${c%%:*} SCENES=paper5k JOBS=2 bash t5b/scripts/dem_paper_campaign.sh t5b/build \
    > t5b/out.txt 2>&1 || fail "${c%%:*}: the campaign failed: $(cat t5b/out.txt)"
  n=$(wc -l < t5b/build/dem/calls.log)
  [ "$n" -eq "${c#*:}" ] || fail "${c%%:*}: expected ${c#*:} runs, got $n"
  rm -rf t5b
done
MUINF=yes bash t1/scripts/dem_paper_campaign.sh t1/build > /dev/null 2> t1/err.txt
[ $? -eq 2 ] && grep -q "MUINF must be 0 or 1 (got 'yes')" t1/err.txt || fail "MUINF=yes accepted"

# 6. SUCTION=1: dense A and loose A prepared under suction, with their R = 1 wet tests, and dense
# A made wet with near-contact bridges, with its R = 1 wet test.
make_tree t6
SUCTION=1 JOBS=2 bash t6/scripts/dem_paper_campaign.sh t6/build dense_A loose_A dense_B \
  > t6/out.txt 2>&1 || fail "the SUCTION campaign failed: $(cat t6/out.txt)"
calls6=t6/build/dem/calls.log
[ "$(wc -l < "$calls6")" -eq 36 ] || fail "SUCTION=1: expected 36 runs, got $(wc -l < "$calls6")"
grep -q "^prepare_dense_A_suction .*--output runs/paper/dense_A_suction " "$calls6" ||
  fail "the suction preparation of dense A did not write runs/paper/dense_A_suction"
grep -q "^loose_A_suction_R1 " "$calls6" || fail "loose A's suction test did not run"
grep -q "^dense_A_wetnear_R1 .*--output runs/paper/dense_A_wetnear_R1 " "$calls6" ||
  fail "the near-contact wet test of dense A did not run"
grep -q "dense_B_suction\|loose_A_wetnear" "$calls6" && fail "a packing without such scenes ran one"
echo "campaign script: ok"
