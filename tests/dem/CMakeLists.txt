# Tests of dem/. Each file dem_<concern>_test.cpp is its own binary; the whole set runs in well
# under a minute on two cores (small packings only; slow physics checks live in scripts/dem_*).
function(pendular_dem_test name)
  add_executable(${name} ${name}.cpp test_util.hpp)
  target_link_libraries(${name} PRIVATE ${ARGN} pendular_options fmt::fmt PkgConfig::XXHASH GTest::gmock
    GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DEM_SCENE_DIR="${PROJECT_SOURCE_DIR}/dem/scenes"
    DEM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}" DEM_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixture"
    DEM_WET_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixture_wet")
endfunction()

# Passive OpenMP waits everywhere: ctest -j2 runs two test processes on two cores, and spinning
# barriers would then stall both (a test then takes many times longer).
pendular_dem_test(dem_contact_law_test dem_engine)
gtest_discover_tests(dem_contact_law_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
pendular_dem_test(dem_menisci_overlaps_test dem_engine GTest::gmock)
gtest_discover_tests(dem_menisci_overlaps_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem.")
pendular_dem_test(dem_engine_test dem_engine)
gtest_discover_tests(dem_engine_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
pendular_dem_test(dem_stress_invariants_test dem_engine Eigen3::Eigen)
gtest_discover_tests(dem_stress_invariants_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem.")

# State files, checked output files, the output-directory lock and the memory estimate.
pendular_dem_test(dem_state_io_test dem_engine)
gtest_discover_tests(dem_state_io_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE LABELS reliability)
pendular_dem_test(dem_output_file_test dem_app)
gtest_discover_tests(dem_output_file_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES FIXTURES_REQUIRED dem_small_packing ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
  LABELS reliability)

# dem export: the files for LAMMPS and Yade read back, bad input named.
pendular_dem_test(dem_export_test dem_app)
gtest_discover_tests(dem_export_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
add_test(NAME dem.cli_export_bad_format_exit_code
  COMMAND sh -c "$<TARGET_FILE:dem> export none.state --format vtk -o x.data 2> export_format_err.txt; rc=$?; cat export_format_err.txt; grep -q \"'vtk' is not a format; allowed: lammps, yade\" export_format_err.txt && test $rc -eq 2"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME dem.cli_export_missing_state_exit_code
  COMMAND sh -c "$<TARGET_FILE:dem> export none.state --format lammps -o x.data 2> export_state_err.txt; rc=$?; cat export_state_err.txt; grep -q \"cannot open state file 'none.state'\" export_state_err.txt && test $rc -eq 1"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The protocol tests share one small packing, prepared once per CTest run through the CLI.
add_test(NAME dem.prepare_small_packing
  COMMAND $<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/small_packing.toml
    --output ${CMAKE_CURRENT_BINARY_DIR}/fixture --quiet -j1)
set_tests_properties(dem.prepare_small_packing PROPERTIES FIXTURES_SETUP dem_small_packing)
# Coordination numbers within a detection distance: a lattice, and the small packing's contacts.
pendular_dem_test(dem_coordination_test dem_app)
gtest_discover_tests(dem_coordination_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES FIXTURES_REQUIRED dem_small_packing)
pendular_dem_test(dem_protocol_test dem_app)
gtest_discover_tests(dem_protocol_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES FIXTURES_REQUIRED dem_small_packing ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The CLI maps scene errors to exit code 2 and names the offending key.
add_test(NAME dem.cli_bad_scene_exit_code
  COMMAND sh -c "printf '[material]\\nfrictoin = 0.3\\n[[stage]]\\ntype=\"save\"\\nfile=\"x\"\\n' > bad_scene.toml; $<TARGET_FILE:dem> check bad_scene.toml 2> err.txt; rc=$?; cat err.txt; grep -q 'material.frictoin' err.txt && test $rc -eq 2"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Bad arguments and path keys: exit 2 and a message naming the argument (cli_errors_test.sh).
foreach(case unknown_subcommand unknown_subcommand_after_a_flag run_scene_is_a_directory
    check_scene_is_a_directory output_is_a_file output_inside_a_file from_is_a_directory
    restart_is_a_directory sample_state_is_a_directory sample_state_empty_check
    sample_state_empty_run export_state_is_a_directory coordination_state_is_a_directory eps_nan
    eps_inf eps_negative eps_above_one eps_empty_item eps_trailing_comma eps_empty eps_not_a_number
    eps_number_with_a_tail eps_valid_list)
  add_test(NAME dem.cli_errors.${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors_test.sh $<TARGET_FILE:dem>
      ${CMAKE_CURRENT_BINARY_DIR}/fixture/prep.state ${case}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem.cli_errors.${case} PROPERTIES FIXTURES_REQUIRED dem_small_packing)
endforeach()
add_test(NAME dem.cli_check_default_scene
  COMMAND $<TARGET_FILE:dem> check ${PROJECT_SOURCE_DIR}/dem/scenes/default.toml)
add_test(NAME dem.cli_check_default_wet_scene
  COMMAND $<TARGET_FILE:dem> check ${PROJECT_SOURCE_DIR}/dem/scenes/default_wet.toml)

# Wet tests: the small packing made wet at u_c = 25 kPa, with its bridge table slice generated on
# first use (both in fixture_wet/; wet_fixture.hpp). Exact bridge solves need bridgegen.
if(TARGET bridgegen_core)
  # The table is regenerated every time, so that it always matches the tables/ code in use.
  add_test(NAME dem.prepare_wet_packing
    COMMAND sh -c "rm -f fixture_wet/bridges.h5 fixture_wet/accuracy.txt && $<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/small_wet.toml --output fixture_wet --quiet -j2 && $<TARGET_FILE:dem> tables ${CMAKE_CURRENT_SOURCE_DIR}/small_wet.toml --check 600 --report fixture_wet/accuracy.txt -j2"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem.prepare_wet_packing PROPERTIES FIXTURES_SETUP dem_wet_packing
    FIXTURES_REQUIRED dem_small_packing)
  foreach(concern two_spheres bridge_lifecycle wet_stress wet_determinism wet_scene
      menisci_fusion)
    pendular_dem_test(dem_${concern}_test dem_app bridgegen_core pendular_limits)
    target_sources(dem_${concern}_test PRIVATE wet_fixture.hpp)
    gtest_discover_tests(dem_${concern}_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
      PROPERTIES FIXTURES_REQUIRED dem_wet_packing ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
  endforeach()

  # The menisci-overlap columns and the snapshot's per-bridge counts of the wet fixture against
  # an independent count from its last bridges snapshot.
  add_test(NAME dem.menisci_overlaps_match_an_independent_count
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/count_menisci_overlaps.py fixture_wet
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem.menisci_overlaps_match_an_independent_count PROPERTIES
    FIXTURES_REQUIRED dem_wet_packing)

  # The default job's figure and summary script, on the dry and wet fixtures.
  add_test(NAME dem.plot_default_draws_dry_against_wet
    COMMAND sh -c "rm -rf plot_default && mkdir -p plot_default && ln -s ../fixture plot_default/dry && ln -s ../fixture_wet plot_default/wet && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/plot_default.py plot_default | grep -q '| wet |' && test -s plot_default/stress.png"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem.plot_default_draws_dry_against_wet PROPERTIES
    FIXTURES_REQUIRED "dem_small_packing;dem_wet_packing")

  # The paper report on a stand-in campaign (the fixtures as dense A's R = 1 pair and its
  # preparations): tables, figures, data, wall and compute times, z_c within detection
  # distances, and the same README redrawn from its data alone (paper_report_test.sh).
  add_test(NAME dem.paper_report_redraws_from_its_data
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_report_test.sh
      ${PROJECT_SOURCE_DIR}/scripts/paper_report.py $<TARGET_FILE:dem>
      ${CMAKE_CURRENT_BINARY_DIR}/fixture ${CMAKE_CURRENT_BINARY_DIR}/fixture_wet
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem.paper_report_redraws_from_its_data PROPERTIES
    FIXTURES_REQUIRED "dem_small_packing;dem_wet_packing")

  # Scene errors of the [capillary] section exit with 2 and name the key.
  add_test(NAME dem.cli_bad_capillary_exit_code
    COMMAND sh -c "printf '[capillary]\\nsuction = 1e3\\ncontact_angel = 10\\n[[stage]]\\ntype=\"save\"\\nfile=\"x\"\\n' > bad_wet.toml; $<TARGET_FILE:dem> check bad_wet.toml 2> err_wet.txt; rc=$?; cat err_wet.txt; grep -q 'capillary.contact_angel' err_wet.txt && test $rc -eq 2"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

  # `dem tables`: a wet scene's slice written to --output FILE and read back, bad --output
  # paths and a dry scene refused.
  if(TARGET bridgegen)
    add_test(NAME dem.cli_tables
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tables_cli_test.sh $<TARGET_FILE:dem>
        $<TARGET_FILE:bridgegen> ${CMAKE_CURRENT_SOURCE_DIR}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endif()

# scripts/dem_paper_campaign.sh with a stand-in dem: levels, skip, resume, exit 3, failures.
add_test(NAME dem.campaign_script
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.sh
    ${PROJECT_SOURCE_DIR}/scripts/dem_paper_campaign.sh
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Reliability of runs (docs/reliability.md): kills and restarts, two runs into one output
# directory, full disks (tmpfs mounts where permitted, /dev/full per stream), corrupt state and
# checkpoint files, a scene too large for the memory. A few seconds each.
set(reliability ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.py)
function(pendular_reliability_test name)
  add_test(NAME dem.reliability_${name} COMMAND python3 ${reliability} $<TARGET_FILE:dem> ${ARGN}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set(env OMP_WAIT_POLICY=PASSIVE ${PENDULAR_SANITIZER_ENV})
  set_tests_properties(dem.reliability_${name} PROPERTIES LABELS reliability
    ENVIRONMENT "${env}" SKIP_RETURN_CODE 77)
endfunction()
pendular_reliability_test(kill_restart_dry kill-restart ${CMAKE_CURRENT_SOURCE_DIR}/small_packing.toml
  8 2000 5000)
pendular_reliability_test(concurrent_output concurrent ${CMAKE_CURRENT_SOURCE_DIR}/small_packing.toml)
pendular_reliability_test(full_disk_tmpfs full-disk-tmpfs
  ${CMAKE_CURRENT_SOURCE_DIR}/small_packing.toml)
pendular_reliability_test(full_disk_streams full-disk-streams)
pendular_reliability_test(corrupt_files corrupt-files ${CMAKE_CURRENT_BINARY_DIR}/fixture/prep.state)
set_tests_properties(dem.reliability_corrupt_files PROPERTIES FIXTURES_REQUIRED dem_small_packing)
pendular_reliability_test(memory memory)
pendular_reliability_test(interrupt interrupt 500000)
if(TARGET bridgegen_core)
  pendular_reliability_test(kill_restart_wet kill-restart ${CMAKE_CURRENT_SOURCE_DIR}/small_wet.toml
    8 200 500)
  set_tests_properties(dem.reliability_kill_restart_wet PROPERTIES
    FIXTURES_REQUIRED "dem_small_packing;dem_wet_packing")
endif()

# The bridge table shared by runs, and its stated accuracy enforced (table_sharing_test.sh;
# docs/reliability.md "Tables").
if(TARGET bridgegen_core)
  find_program(PENDULAR_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT PENDULAR_SYSTEM_PYTHON)
    find_program(PENDULAR_SYSTEM_PYTHON NAMES python3)
  endif()
  foreach(case shared accuracy)
    add_test(NAME dem.table_sharing.${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/table_sharing_test.sh ${case} $<TARGET_FILE:dem>
        ${PENDULAR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(dem.table_sharing.${case} PROPERTIES LABELS reliability
      SKIP_RETURN_CODE 77 FIXTURES_REQUIRED "dem_small_packing;dem_wet_packing")
  endforeach()
  add_test(NAME dem.table_sharing.shared_no_hdf5_locking
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/table_sharing_test.sh shared $<TARGET_FILE:dem>
      ${PENDULAR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem.table_sharing.shared_no_hdf5_locking PROPERTIES LABELS reliability
    ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE FIXTURES_REQUIRED dem_small_packing)
endif()
