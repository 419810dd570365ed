#!/usr/bin/env bash
# Runs the paper's campaign: four 20k-sphere dry preparations and their 16 dry loading tests,
# then (WET=1, the default) each packing made wet (u_c = 25 kPa for A, 125 kPa for B) and its
# 4 wet loading tests; TABLE4=1 adds the dry packing of Table 4 and its tests R = 1, 5.
# Long: a test takes 15-35 min on one core of this project's 2-core VM.
#
# JOBS runs at once (default: the number of cores), one thread each: independent one-thread
# runs use the cores better than one run on all of them (the 2-thread speed-up is 1.7), and the
# results are those of the measured tables (a run's bits depend on its thread count). A run
# whose output holds final.state (or prepared.state) is skipped; one that holds a checkpoint
# resumes from it (with one thread: a checkpoint of a run on more threads continues validly,
# but not with the bits of an uninterrupted one-thread run); so the script can be stopped and
# started again. Logs: runs/paper/logs/ (campaign.log: the script's own lines).
#
# Wall time: each start of a run appends "START END EXIT" (epoch seconds, dem's exit code) to
# OUT/wall_segments; a finished run's OUT/wall_seconds is the sum over its segments, resumptions
# included. A segment cut short by a killed script is closed, at the next start, at the last
# write of the run's log. Each start of the script appends "START END JOBS EXIT" to
# runs/SCENES/logs/campaign_wall: the campaign's elapsed time is the sum of its lines.
#
# SCENES=NAME runs the scene set dem/scenes/NAME/ into runs/NAME/ (default: paper, the 20,000
# spheres; paper5k is the reduced campaign, scripts/dem_make_paper_scenes.py --count 5000 --set
# paper5k). MUINF=1 adds Fig. 8's mu = inf tests (loose R = 5, dry and wet), SEEDS=1 the two
# extra sample seeds of dense A and loose A with their R = 1 tests, dry and wet; EXTRA is the
# default of both (EXTRA=1 MUINF=0: the seeds alone). SUCTION=1 (with WET=1) adds dense A and
# loose A prepared under suction (compressed wet from the cloud) and their R = 1 wet tests, and
# dense A's dry packing made wet with bridges at every pair within its rupture gap
# (dense_A_wetnear) and its R = 1 wet test.
#
# Usage: [JOBS=N] [WET=0|1] [TABLE4=0|1] [MUINF=0|1] [SEEDS=0|1] [EXTRA=0|1] [SUCTION=0|1]
#        [SCENES=NAME]
#        scripts/dem_paper_campaign.sh [BUILD_DIR] [dense_A ...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
packings=("$@")
((${#packings[@]})) || packings=(dense_A dense_B loose_A loose_B)
wet=${WET:-1}
jobs=${JOBS:-$(nproc)}
scenes=${SCENES:-paper}
[[ $scenes =~ ^[A-Za-z0-9_.-]+$ ]] || { echo "SCENES must be a directory name (got '$scenes')" >&2; exit 2; }
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "JOBS must be a positive integer (got '$jobs')" >&2; exit 2; }
muinf=${MUINF:-${EXTRA:-0}} seeds=${SEEDS:-${EXTRA:-0}}
for flag in WET=$wet TABLE4=${TABLE4:-0} MUINF=$muinf SEEDS=$seeds EXTRA=${EXTRA:-0} \
  SUCTION=${SUCTION:-0}; do
  [[ ${flag#*=} =~ ^[01]$ ]] || { echo "${flag%%=*} must be 0 or 1 (got '${flag#*=}')" >&2; exit 2; }
done
dem=$build/dem/dem
[ -x "$dem" ] || { echo "no dem executable at $dem (build first)" >&2; exit 1; }
dem=$(cd "$(dirname "$dem")" && pwd)/dem
cd "$root"
[ -d "dem/scenes/$scenes" ] || { echo "no scene set dem/scenes/$scenes" >&2; exit 2; }
mkdir -p "runs/$scenes/logs"

# say LINE: a line on stdout and in the campaign's log.
say() { echo "$*" | tee -a "runs/$scenes/logs/campaign.log"; }

# run_scene NAME[=OUT]: dem/scenes/SCENES/NAME.toml into runs/SCENES/OUT (default NAME), skipped
# when finished, resumed from its checkpoint when interrupted; its wall time recorded.
run_scene() {
  local name=${1%%=*} out=runs/$scenes/${1#*=} log=runs/$scenes/logs/${1%%=*}.log
  if [ -f "$out/final.state" ] || [ -f "$out/prepared.state" ]; then
    say "[campaign] $name: done before"
    return 0
  fi
  mkdir -p "$out"
  # A segment whose script was killed: it ended at the last write of the log.
  if [ -f "$out/wall_started" ]; then
    local end=$(date +%s)
    [ -f "$log" ] && end=$(stat -c %Y "$log")
    echo "$(cat "$out/wall_started") $end killed" >> "$out/wall_segments"
    rm -f "$out/wall_started"
  fi
  local restart=()
  [ -f "$out/checkpoint.state" ] && restart=(--restart "$out/checkpoint.state")
  say "[campaign] $name: ${restart:+resumed, }started $(date +%H:%M)"
  local rc=0 start=$(date +%s)
  echo "$start" > "$out/wall_started"
  "$dem" run "dem/scenes/$scenes/$name.toml" --output "$out" --threads 1 "${restart[@]}" \
    >> "$log" 2>&1 || rc=$?
  echo "$start $(date +%s) $rc" >> "$out/wall_segments"
  rm -f "$out/wall_started"
  if [ "$rc" = 0 ] || [ "$rc" = 3 ]; then
    awk '{ s += $2 - $1 } END { print s }' "$out/wall_segments" > "$out/wall_seconds.tmp" &&
      mv "$out/wall_seconds.tmp" "$out/wall_seconds"
  fi
  case $rc in
    0) say "[campaign] $name: finished $(date +%H:%M)" ;;
    # dem's 3: a stage stopped at max_steps before its criterion; the run is complete.
    3) say "[campaign] $name: finished $(date +%H:%M), a stage stopped at max_steps (see $log)" ;;
    *) say "[campaign] $name: FAILED (exit $rc), see $log" >&2; return 1 ;;
  esac
}
export -f run_scene say
export dem scenes

# The campaign's elapsed time: one line per start of this script, however it ends.
campaign_start=$(date +%s)
campaign_wall() {
  echo "$campaign_start $(date +%s) $jobs $1" >> "runs/$scenes/logs/campaign_wall"
}
trap 'campaign_wall $?' EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

# run_level LEVEL RUN...: the runs of one dependency level, JOBS at a time. All of them run;
# if one fails, the campaign stops after the level (later levels need its outputs).
run_level() {
  local level=$1
  shift
  (($#)) || return 0
  if ! printf '%s\0' "$@" | xargs -0 -n 1 -P "$jobs" bash -c 'run_scene "$1"' _; then
    say "[campaign] level $level: a run failed; later levels not started" >&2
    exit 1
  fi
}

# Level 1: the dry preparations (output runs/SCENES/PACKING, where the tests' scenes look).
# Level 2: the dry tests and the wet preparations (from the dry packings). Level 3: the wet tests.
level1=() level2=() level3=()
for p in "${packings[@]}"; do
  level1+=("prepare_$p=$p")
  for r in R0 R0.2 R1 R5; do level2+=("${p}_$r"); done
  if [ "$wet" = 1 ]; then
    level2+=("prepare_${p}_wet=${p}_wet")
    for r in R0 R0.2 R1 R5; do level3+=("${p}_wet_$r"); done
  fi
done
for p in "${packings[@]}"; do
  if [ "$muinf" = 1 ]; then
    case $p in
      loose_A | loose_B)
        level2+=("${p}_R5_muinf")
        [ "$wet" = 1 ] && level3+=("${p}_wet_R5_muinf")
        ;;
    esac
  fi
  if [ "$seeds" = 1 ]; then
    case $p in
      dense_A | loose_A)
        for k in 2 3; do
          level1+=("prepare_${p}_seed$k=${p}_seed$k")
          level2+=("${p}_seed${k}_R1")
          if [ "$wet" = 1 ]; then
            level2+=("prepare_${p}_seed${k}_wet=${p}_seed${k}_wet")
            level3+=("${p}_seed${k}_wet_R1")
          fi
        done
        ;;
    esac
  fi
done
if [ "${SUCTION:-0}" = 1 ] && [ "$wet" = 1 ]; then
  for p in "${packings[@]}"; do
    case $p in
      dense_A | loose_A)
        level1+=("prepare_${p}_suction=${p}_suction")
        level2+=("${p}_suction_R1")
        ;;
    esac
    if [ "$p" = dense_A ]; then
      level2+=("prepare_${p}_wetnear=${p}_wetnear")
      level3+=("${p}_wetnear_R1")
    fi
  done
fi
if [ "${TABLE4:-0}" = 1 ]; then
  level1+=(prepare_dense_T4=dense_T4)
  level2+=(dense_T4_R1 dense_T4_R5)
fi
run_level 1 "${level1[@]}"
run_level 2 "${level2[@]}"
run_level 3 "${level3[@]}"
