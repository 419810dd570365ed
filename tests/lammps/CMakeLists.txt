# Tests of lammps/: in-process LAMMPS (gtest, serial and mpirun -np 2) and lmp_pendular runs of
# input scripts (bad input). The bridge table is generated once per CTest run by bridgegen.
if(NOT TARGET bridgegen_core)
  message(STATUS "tests/lammps: skipped (they need bridgegen for their table and exact solves)")
  return()
endif()
find_program(PENDULAR_MPIEXEC NAMES mpirun mpiexec)
set(PENDULAR_MPI_FLAGS --oversubscribe)
# LeakSanitizer off under PENDULAR_SANITIZE: MPI and LAMMPS keep allocations to the end.
set(lammps_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  OMPI_MCA_rmaps_base_oversubscribe=1 ASAN_OPTIONS=detect_leaks=0)

set(table ${CMAKE_CURRENT_BINARY_DIR}/two_spheres.h5)
# theta 10 and 20 deg, r to 1.6, s in [50, 400]; 120 gap nodes, so that the engine's cached
# (polynomial) force and the Lagrange interpolation agree to ~1e-13.
add_test(NAME lammps.make_table
  COMMAND $<TARGET_FILE:bridgegen> table -o ${table} --theta 10,20 --ratio-max 1.6
    --ratio-nodes 6 --suction-min 50 --suction-max 400 --suction-nodes 8 --gap-nodes 120
    --threads 2)
set_tests_properties(lammps.make_table PROPERTIES FIXTURES_SETUP lammps_table)

function(pendular_lammps_test name)
  add_executable(${name} ${name}.cpp lammps_test_main.cpp lammps_instance.hpp)
  target_link_libraries(${name} PRIVATE pendular_lammps tables ${ARGN} GTest::gmock GTest::gtest
    pendular_options)
  target_compile_options(${name} PRIVATE -Wno-unused-parameter)
  target_compile_definitions(${name} PRIVATE PENDULAR_LAMMPS_TEST_TABLE="${table}")
  add_test(NAME lammps.${name} COMMAND ${name})
  set_tests_properties(lammps.${name} PROPERTIES FIXTURES_REQUIRED lammps_table
    ENVIRONMENT "${lammps_env}")
  if(PENDULAR_MPIEXEC)
    add_test(NAME lammps.${name}_np2 COMMAND ${PENDULAR_MPIEXEC} ${PENDULAR_MPI_FLAGS} -np 2
      $<TARGET_FILE:${name}>)
    set_tests_properties(lammps.${name}_np2 PROPERTIES FIXTURES_REQUIRED lammps_table
      ENVIRONMENT "${lammps_env}" PROCESSORS 2)
  endif()
endfunction()

pendular_lammps_test(two_spheres_test bridgegen_core)

# The arguments' ranges are dem's constants: lmp_pendular at each limit and just beyond it.
add_executable(pair_arguments_test pair_arguments_test.cpp)
target_include_directories(pair_arguments_test PRIVATE ${PROJECT_SOURCE_DIR}/dem/include)
target_link_libraries(pair_arguments_test PRIVATE tables pendular_test_support fmt::fmt
  GTest::gmock GTest::gtest_main pendular_options)
target_compile_definitions(pair_arguments_test PRIVATE PENDULAR_LAMMPS_TEST_TABLE="${table}"
  LMP_PENDULAR_EXE="$<TARGET_FILE:lmp_pendular>")
add_dependencies(pair_arguments_test lmp_pendular)
add_test(NAME lammps.pair_arguments_test COMMAND pair_arguments_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(lammps.pair_arguments_test PROPERTIES FIXTURES_REQUIRED lammps_table
  ENVIRONMENT "${lammps_env}")

# Bad input: each case a LAMMPS error naming the argument (exit 1, no crash), serially and on two
# ranks. NAME | EXPECTED | PRE-COMMANDS | PAIR_STYLE ARGUMENTS (law: the contact keywords).
set(law "kn_per_diameter 1e7 stiffness_ratio 0.5 friction 0.5")
set(wet "theta 10 suction 1e4 surface_tension 0.073")
set(corrupt ${CMAKE_CURRENT_BINARY_DIR}/corrupt.h5)
set(bad_cases
  "valid|OK||pendular ${table} ${wet} ${law}"
  "valid_dry|OK||pendular none ${law}"
  "valid_variable|OK|variable u equal 1e4+step|pendular ${table} theta 10 suction v_u surface_tension 0.073 ${law}"
  "missing_table|table file 'nosuch.h5' does not exist||pendular nosuch.h5 ${wet} ${law}"
  "corrupt_table|is not a valid bridge table||pendular ${corrupt} ${wet} ${law}"
  "theta_not_in_file|theta 30 deg is not in table file||pendular ${table} theta 30 suction 1e4 surface_tension 0.073 ${law}"
  "suction_outside_table|(r, s) outside the table||pendular ${table} theta 10 suction 1e6 surface_tension 0.073 ${law}"
  "negative_suction|suction = -5 Pa is negative||pendular ${table} theta 10 suction -5 surface_tension 0.073 ${law}"
  "negative_suction_variable|suction v_u = -1 Pa is negative|variable u equal -1|pendular ${table} theta 10 suction v_u surface_tension 0.073 ${law}"
  "suction_variable_outside_table|puts (r, s) outside the table|variable u equal 3e4|pendular ${table} theta 10 suction v_u surface_tension 0.073 ${law}"
  "missing_suction_variable|suction variable v_nope does not exist||pendular ${table} theta 10 suction v_nope surface_tension 0.073 ${law}"
  "missing_keyword_friction|missing keyword friction||pendular ${table} ${wet} kn_per_diameter 1e7 stiffness_ratio 0.5"
  "missing_keyword_theta|missing keyword theta||pendular ${table} suction 1e4 surface_tension 0.073 ${law}"
  "missing_value|keyword 'friction' needs a value||pendular ${table} ${wet} kn_per_diameter 1e7 stiffness_ratio 0.5 friction"
  "unknown_keyword|unknown keyword 'frction'||pendular ${table} ${wet} kn_per_diameter 1e7 stiffness_ratio 0.5 frction 0.5"
  "bad_number|kn_per_diameter = 'abc' is not a number||pendular ${table} ${wet} kn_per_diameter abc stiffness_ratio 0.5 friction 0.5"
  "negative_friction|friction = '-1' is not a number >= 0||pendular ${table} ${wet} kn_per_diameter 1e7 stiffness_ratio 0.5 friction -1"
  "zero_surface_tension|surface_tension must be in (0, 10||pendular ${table} theta 10 suction 1e4 surface_tension 0 ${law}"
  "huge_stiffness_ratio|stiffness_ratio = '1e305' is not a number in||pendular ${table} ${wet} kn_per_diameter 1e7 stiffness_ratio 1e305 friction 0.5"
  "huge_kn_per_diameter|kn_per_diameter = '1e300' is not a number in||pendular ${table} ${wet} kn_per_diameter 1e300 stiffness_ratio 0.5 friction 0.5"
  "repeated_keyword|keyword 'theta' is given twice||pendular ${table} ${wet} ${law} theta 30"
  "surface_tension_above_10|surface_tension = '11' is not a number in||pendular ${table} theta 10 suction 1e4 surface_tension 11 ${law}"
  "kn_per_diameter_below_1|kn_per_diameter = '0.5' is not a number in||pendular ${table} ${wet} kn_per_diameter 0.5 stiffness_ratio 0.5 friction 0.5"
)
add_test(NAME lammps.make_corrupt_table
  COMMAND sh -c "head -c 3000 ${table} > ${corrupt}")
set_tests_properties(lammps.make_corrupt_table PROPERTIES FIXTURES_REQUIRED lammps_table
  FIXTURES_SETUP lammps_corrupt_table)
foreach(case IN LISTS bad_cases)
  string(REPLACE "|" ";" fields "${case}")
  list(GET fields 0 name)
  list(GET fields 1 expected)
  list(GET fields 2 pre)
  list(GET fields 3 style)
  add_test(NAME lammps.bad_input.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:lmp_pendular> ${name}
      "${expected}" "${pre}" "${style}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(lammps.bad_input.${name} PROPERTIES
    FIXTURES_REQUIRED "lammps_table;lammps_corrupt_table" ENVIRONMENT "${lammps_env}")
  if(PENDULAR_MPIEXEC)
    add_test(NAME lammps.bad_input.${name}_np2
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:lmp_pendular> ${name}_np2
        "${expected}" "${pre}" "${style}"
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(lammps.bad_input.${name}_np2 PROPERTIES
      FIXTURES_REQUIRED "lammps_table;lammps_corrupt_table" PROCESSORS 2
      ENVIRONMENT "${lammps_env};LAUNCH=${PENDULAR_MPIEXEC} --oversubscribe -np 2")
  endif()
endforeach()
# The packing's radii beyond the table's r (1.6): r = 2.
add_test(NAME lammps.bad_input.radius_ratio_outside_table
  COMMAND env D2=4e-3 bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:lmp_pendular>
    radius_ratio "(r, s) outside the table" "" "pendular ${table} ${wet} ${law}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME lammps.bad_input.not_atom_style_sphere
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:lmp_pendular>
    atomic "requires atom_style sphere" "" "pendular ${table} ${wet} ${law}" atomic
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME lammps.bad_input.not_units_si
  COMMAND env UNITS=cgs bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:lmp_pendular>
    cgs "requires units si" "" "pendular ${table} ${wet} ${law}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Two spheres at one position (no contact normal), dry and wet.
add_test(NAME lammps.bad_input.coincident_spheres_dry
  COMMAND env X2=0 bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:lmp_pendular>
    coincident_dry "atoms 1 and 2 are at the same position" "" "pendular none ${law}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME lammps.bad_input.coincident_spheres_wet
  COMMAND env X2=0 bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:lmp_pendular>
    coincident_wet "atoms 1 and 2 are at the same position" "" "pendular ${table} ${wet} ${law}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The same met on an ordinary step, the first of a run without setup (the lane loops; the last
# step of a run, an output step, takes the scalar loops).
add_test(NAME lammps.bad_input.coincident_spheres_dry_lanes
  COMMAND env X2_AFTER=0 bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh
    $<TARGET_FILE:lmp_pendular> coincident_dry_lanes "at the same position (0, 0, 0) m at step 2" ""
    "pendular none ${law}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME lammps.bad_input.coincident_spheres_wet_lanes
  COMMAND env X2_AFTER=0 bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh
    $<TARGET_FILE:lmp_pendular> coincident_wet_lanes "at the same position (0, 0, 0) m at step 2" ""
    "pendular ${table} ${wet} ${law}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(lammps.bad_input.radius_ratio_outside_table lammps.bad_input.not_atom_style_sphere
  lammps.bad_input.not_units_si lammps.bad_input.coincident_spheres_dry
  lammps.bad_input.coincident_spheres_wet lammps.bad_input.coincident_spheres_dry_lanes
  lammps.bad_input.coincident_spheres_wet_lanes PROPERTIES FIXTURES_REQUIRED lammps_table
  ENVIRONMENT "${lammps_env}")

# Domain decomposition: 1, 2 and 4 ranks over 1,000 steps of a wet periodic packing.
if(PENDULAR_MPIEXEC)
  add_test(NAME lammps.decomposition_1_2_4_ranks
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/decomposition_test.sh $<TARGET_FILE:lmp_pendular>
      ${PENDULAR_MPIEXEC} ${PROJECT_SOURCE_DIR}/lammps/examples ${table}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(lammps.decomposition_1_2_4_ranks PROPERTIES FIXTURES_REQUIRED lammps_table
    ENVIRONMENT "${lammps_env}" PROCESSORS 2)
endif()

# The lane loops (ordinary steps) against the scalar loops (output steps), dry and wet, bit
# for bit.
if(PENDULAR_MPIEXEC)
  add_test(NAME lammps.lanes_equal_scalar
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lanes_test.sh $<TARGET_FILE:lmp_pendular>
      ${PENDULAR_MPIEXEC} ${PROJECT_SOURCE_DIR}/lammps/examples ${table}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(lammps.lanes_equal_scalar PROPERTIES FIXTURES_REQUIRED lammps_table
    ENVIRONMENT "${lammps_env}" PROCESSORS 2)
endif()

# The same packing as dem: its wet fixture exported, per-pair forces and stresses at step 0,
# then 1,000 steps (dem's fixture comes from tests/dem: dem.prepare_wet_packing).
if(TARGET dem_to_lammps AND TARGET bridgegen_core AND PENDULAR_MPIEXEC)
  add_test(NAME lammps.same_packing_as_dem
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_packing_test.sh $<TARGET_FILE:dem_to_lammps>
      $<TARGET_FILE:lmp_pendular> ${PENDULAR_MPIEXEC} ${PROJECT_BINARY_DIR}/tests/dem
      ${PROJECT_SOURCE_DIR}/tests/dem/small_wet.toml
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(lammps.same_packing_as_dem PROPERTIES FIXTURES_REQUIRED dem_wet_packing
    ENVIRONMENT "${lammps_env}" PROCESSORS 2)
endif()

# The two-spheres example runs to rupture at the table's d_rupt (0.01092 for r = 1.2, s = 137).
add_test(NAME lammps.example_two_spheres
  COMMAND sh -c "$<TARGET_FILE:lmp_pendular> -in ${PROJECT_SOURCE_DIR}/lammps/examples/two_spheres.in -var table ${table} -log none > example_two_spheres.out 2>&1; rc=$?; tail -3 example_two_spheres.out; test $rc -eq 0 && grep -q 'bridge ruptured at d = 0.0109' example_two_spheres.out"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(lammps.example_two_spheres PROPERTIES FIXTURES_REQUIRED lammps_table
  ENVIRONMENT "${lammps_env}")

# The wet packing example, short: 216 spheres compressed under suction from a lattice close to
# contact, held, then loaded along Eq. 14 (R | ranks). wet_packing_test.py checks p = p_cont +
# p_cap (LAMMPS's virial against the pair's sums), the strain path, S_w in (0, 1), bridges > 0.
set(wet_packing_short -var n 6 -var spacing 2.2e-3 -var suction 1e4 -var compress_modulus 1e4
  -var compress_steps 1000 -var hold_steps 200 -var strain 4e-4 -var strain_rate 1 -var thermo 50
  -var digits 17)
foreach(case "1|1" "0|1" "0.2|2")
  string(REPLACE "|" ";" fields "${case}")
  list(GET fields 0 R)
  list(GET fields 1 ranks)
  set(name lammps.example_wet_packing_R${R})
  set(launch "")
  if(ranks GREATER 1)
    if(NOT PENDULAR_MPIEXEC)
      continue()
    endif()
    set(name ${name}_np${ranks})
    set(launch ${PENDULAR_MPIEXEC} --oversubscribe -np ${ranks})
  endif()
  string(REPLACE ";" " " command "${launch} $<TARGET_FILE:lmp_pendular> -in ${PROJECT_SOURCE_DIR}/lammps/examples/wet_packing.in -var table ${table} -var R ${R} ${wet_packing_short} -log none")
  add_test(NAME ${name}
    COMMAND sh -c "${command} > ${name}.out 2>&1 || { tail -20 ${name}.out; exit 1; }; python3 ${CMAKE_CURRENT_SOURCE_DIR}/wet_packing_test.py ${name}.out ${R}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED lammps_table PROCESSORS ${ranks}
    ENVIRONMENT "${lammps_env}")
endforeach()

# `plugin load` in a plain lmp with the PLUGIN package (the lmp of PENDULAR_LAMMPS_ROOT): the
# two-spheres example as with lmp_pendular. Skipped, and listed as skipped, where lmp has no
# PLUGIN package (Debian's LAMMPS, which CI uses). LD_LIBRARY_PATH: an installed lmp may have no
# run path to its liblammps.
get_target_property(_lammps_library LAMMPS::lammps LOCATION)
get_filename_component(_lammps_library_dir ${_lammps_library} DIRECTORY)
add_test(NAME lammps.plugin_load
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_load_test.sh "${PENDULAR_LAMMPS_LMP}"
    $<TARGET_FILE:pendular_lammps> $<TARGET_FILE:lmp_pendular>
    ${PROJECT_SOURCE_DIR}/lammps/examples/two_spheres.in ${table} "${PENDULAR_MPIEXEC}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(lammps.plugin_load PROPERTIES FIXTURES_REQUIRED lammps_table
  SKIP_RETURN_CODE 77 PROCESSORS 2
  ENVIRONMENT "${lammps_env};LD_LIBRARY_PATH=${_lammps_library_dir}")

# Registration from Python (Debian's python3-lammps, for the system Python that has it).
find_program(PENDULAR_LAMMPS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(PENDULAR_LAMMPS_PYTHON)
  execute_process(COMMAND ${PENDULAR_LAMMPS_PYTHON} -c "import lammps"
    RESULT_VARIABLE _no_python_lammps OUTPUT_QUIET ERROR_QUIET)
  if(_no_python_lammps EQUAL 0)
    set(lammps_python_env ${lammps_env} ${PENDULAR_PYTHON_SANITIZER_ENV})
    add_test(NAME lammps.python_register
      COMMAND ${PENDULAR_LAMMPS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_register_test.py
        $<TARGET_FILE:pendular_lammps> ${table})
    set_tests_properties(lammps.python_register PROPERTIES FIXTURES_REQUIRED lammps_table
      ENVIRONMENT "${lammps_python_env}")
  endif()
endif()
