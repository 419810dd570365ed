# Tests of dem/ (issues 4-5). Each file is its own binary; the whole set runs in well under a
# minute on two cores (small packings only; slow physics checks live in scripts/dem_*).
function(pendular_dem_test name)
  add_executable(${name} ${name}.cpp test_util.hpp)
  target_link_libraries(${name} PRIVATE ${ARGN} pendular_options GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DEM_SCENE_DIR="${PROJECT_SOURCE_DIR}/dem/scenes"
    DEM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}" DEM_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixture"
    DEM_WET_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixture_wet")
endfunction()

# Passive OpenMP waits everywhere: ctest -j2 runs two test processes on two cores, and spinning
# barriers would then stall both (test times grew ~20x under such contention).
pendular_dem_test(dem_contact_law_test dem_engine)
gtest_discover_tests(dem_contact_law_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
pendular_dem_test(dem_engine_test dem_engine)
gtest_discover_tests(dem_engine_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The protocol tests share one small packing, prepared once per CTest run through the CLI.
add_test(NAME dem.prepare_small_packing
  COMMAND $<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/small_packing.toml
    --output ${CMAKE_CURRENT_BINARY_DIR}/fixture --quiet -j1)
set_tests_properties(dem.prepare_small_packing PROPERTIES FIXTURES_SETUP dem_small_packing)
pendular_dem_test(dem_protocol_test dem_app)
gtest_discover_tests(dem_protocol_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
  PROPERTIES FIXTURES_REQUIRED dem_small_packing ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The CLI maps scene errors to exit code 2 and names the offending key.
add_test(NAME dem.cli_bad_scene_exit_code
  COMMAND sh -c "printf '[material]\\nfrictoin = 0.3\\n[[stage]]\\ntype=\"save\"\\nfile=\"x\"\\n' > bad_scene.toml; $<TARGET_FILE:dem> check bad_scene.toml 2> err.txt; rc=$?; cat err.txt; grep -q 'material.frictoin' err.txt && test $rc -eq 2"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME dem.cli_check_default_scene
  COMMAND $<TARGET_FILE:dem> check ${PROJECT_SOURCE_DIR}/dem/scenes/default.toml)

# Wet tests (issue 5): the small packing made wet at u_c = 25 kPa, with its bridge table slice
# generated on first use (both in fixture_wet/). Exact bridge solves need bridgegen.
if(TARGET bridgegen_core)
  # The table is regenerated every time, so that it always matches the tables/ code in use.
  add_test(NAME dem.prepare_wet_packing
    COMMAND sh -c "rm -f fixture_wet/bridges.h5 fixture_wet/accuracy.txt && $<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/small_wet.toml --output fixture_wet --quiet -j2 && $<TARGET_FILE:dem> tables ${CMAKE_CURRENT_SOURCE_DIR}/small_wet.toml --check 600 --report fixture_wet/accuracy.txt -j2"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem.prepare_wet_packing PROPERTIES FIXTURES_SETUP dem_wet_packing
    FIXTURES_REQUIRED dem_small_packing)
  pendular_dem_test(dem_capillary_test dem_app bridgegen_core)
  gtest_discover_tests(dem_capillary_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "dem."
    PROPERTIES FIXTURES_REQUIRED dem_wet_packing ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

  # Scene errors of the [capillary] section exit with 2 and name the key.
  add_test(NAME dem.cli_bad_capillary_exit_code
    COMMAND sh -c "printf '[capillary]\\nsuction = 1e3\\ncontact_angel = 10\\n[[stage]]\\ntype=\"save\"\\nfile=\"x\"\\n' > bad_wet.toml; $<TARGET_FILE:dem> check bad_wet.toml 2> err_wet.txt; rc=$?; cat err_wet.txt; grep -q 'capillary.contact_angel' err_wet.txt && test $rc -eq 2"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

  # `dem tables`: a wet scene's slice written and read back, a dry scene refused.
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
