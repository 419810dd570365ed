#!/bin/sh
# Bad command-line input to `dem` (CTest dem.cli_errors.CASE): cli_errors_test.sh DEM STATE CASE
# runs one case of the table below: the command must exit with the expected code and its
# stderr must hold the expected message, which names the argument, option or scene key at
# fault. STATE is a valid state file (the prepared small packing).
set -u
dem=$1
state=$2
name=$3
fail() {
  echo "FAIL: $name: $*"
  exit 1
}

dir=cli_errors_$name
rm -rf "$dir" && mkdir "$dir" && cd "$dir" || fail "cannot make $dir/"
mkdir a_dir
printf 'x' > a_file
printf '[[stage]]\ntype = "compress"\npressure = 1e4\nmax_steps = 10\n' > tiny.toml
printf '[sample]\nstate = ""\n[[stage]]\ntype = "compress"\npressure = 1e4\nmax_steps = 10\n' \
  > empty_state.toml
printf '[sample]\nstate = "a_dir"\n[[stage]]\ntype = "compress"\npressure = 1e4\nmax_steps = 10\n' \
  > dir_state.toml

# expect CODE MESSAGE COMMAND...: COMMAND exits with CODE and prints MESSAGE on stderr (on
# stdout for CODE 0).
expect() {
  code=$1
  message=$2
  shift 2
  "$@" > out.txt 2> err.txt
  rc=$?
  cat out.txt err.txt
  test "$rc" -eq "$code" || fail "exit $rc, expected $code: $*"
  stream=err.txt
  test "$code" -eq 0 && stream=out.txt
  grep -qF -- "$message" $stream || fail "$stream lacks \"$message\": $*"
}

subcommands="(one of: run, check, tables, export, coordination)"
eps_range="give comma-separated numbers in [0, 1]"
case $name in
  unknown_subcommand)
    expect 2 "dem: unknown subcommand 'chek' $subcommands" "$dem" chek x ;;
  unknown_subcommand_after_a_flag)
    expect 2 "dem: unknown subcommand 'rnu' $subcommands" "$dem" --help rnu ;;
  run_scene_is_a_directory)
    expect 2 "SCENE: 'a_dir' is a directory; it must name a file" "$dem" run a_dir ;;
  check_scene_is_a_directory)
    expect 2 "SCENE: 'a_dir' is a directory; it must name a file" "$dem" check a_dir ;;
  output_is_a_file)
    expect 2 "--output: 'a_file' is a file; it must name the output directory" \
      "$dem" run tiny.toml -o a_file -q ;;
  output_inside_a_file)
    expect 2 "--output: 'a_file' is a file, so the output directory 'a_file/out' cannot be made" \
      "$dem" run tiny.toml -o a_file/out -q ;;
  from_is_a_directory)
    expect 2 "--from: 'a_dir' is a directory; it must name a file" \
      "$dem" run tiny.toml --from a_dir -o out -q ;;
  restart_is_a_directory)
    expect 2 "--restart: 'a_dir' is a directory; it must name a file" \
      "$dem" run tiny.toml --restart a_dir -o out -q ;;
  sample_state_is_a_directory)
    expect 2 "sample.state = \"a_dir\" is a directory; it must name a state file" \
      "$dem" run dir_state.toml -o out -q ;;
  sample_state_empty_check)
    expect 2 "sample.state = \"\" must name a file" "$dem" check empty_state.toml ;;
  sample_state_empty_run)
    expect 2 "sample.state = \"\" must name a file" "$dem" run empty_state.toml -o out -q ;;
  export_state_is_a_directory)
    expect 2 "STATE: 'a_dir' is a directory; it must name a file" \
      "$dem" export a_dir --format lammps -o x.data ;;
  coordination_state_is_a_directory)
    expect 2 "STATE: 'a_dir' is a directory; it must name a file" "$dem" coordination a_dir ;;
  eps_nan)
    expect 2 "--eps 'nan': item 1 ('nan') is out of range; $eps_range" \
      "$dem" coordination "$state" --eps nan ;;
  eps_inf)
    expect 2 "--eps '0,inf': item 2 ('inf') is out of range; $eps_range" \
      "$dem" coordination "$state" --eps 0,inf ;;
  eps_negative)
    expect 2 "--eps '-0.01': item 1 ('-0.01') is out of range; $eps_range" \
      "$dem" coordination "$state" --eps=-0.01 ;;
  eps_above_one)
    expect 2 "--eps '0.01,2': item 2 ('2') is out of range; $eps_range" \
      "$dem" coordination "$state" --eps 0.01,2 ;;
  eps_empty_item)
    expect 2 "--eps '0,,1': item 2 ('') is empty; $eps_range" \
      "$dem" coordination "$state" --eps 0,,1 ;;
  eps_trailing_comma)
    expect 2 "--eps '0,': item 2 ('') is empty; $eps_range" \
      "$dem" coordination "$state" --eps 0, ;;
  eps_empty)
    expect 2 "--eps '': item 1 ('') is empty; $eps_range" \
      "$dem" coordination "$state" --eps "" ;;
  eps_not_a_number)
    expect 2 "--eps 'abc': item 1 ('abc') is not a number; $eps_range" \
      "$dem" coordination "$state" --eps abc ;;
  eps_number_with_a_tail)
    expect 2 "--eps '0.01x': item 1 ('0.01x') is not a number; $eps_range" \
      "$dem" coordination "$state" --eps 0.01x ;;
  eps_valid_list)
    expect 0 "D_mean" "$dem" coordination "$state" --eps "0, 0.01,+0.02"
    test "$(grep -cE '^ +(0|0\.01|0\.02) ' out.txt)" -eq 3 || fail "not one row per eps" ;;
  *)
    fail "unknown case" ;;
esac
