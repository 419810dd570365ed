# lammps/: pair style pendular for LAMMPS (docs/lammps.md). Built against LAMMPS's library and
# its full header set: Debian's liblammps-dev lacks some headers (neigh_request.h,
# fix_neigh_history.h, fix_dummy.h) and the fmt it bundles, which come from its source package
# (scripts/install-deps.sh unpacks them under /var/cache/pendular/lammps-source/VERSION/src), or
# from a user's own LAMMPS tree (PENDULAR_LAMMPS_SOURCE).

# The header directory (PENDULAR_LAMMPS_SOURCE) is found by the top-level CMakeLists.txt.
foreach(header neigh_request.h fix_neigh_history.h fix_dummy.h fmt/format.h)
  if(NOT EXISTS ${PENDULAR_LAMMPS_SOURCE}/${header})
    message(FATAL_ERROR "lammps/: no ${header} in PENDULAR_LAMMPS_SOURCE='${PENDULAR_LAMMPS_SOURCE}'. "
      "Run scripts/install-deps.sh (Debian's LAMMPS), set PENDULAR_LAMMPS_SOURCE to the src/ "
      "directory of the LAMMPS tree you build against, or configure with "
      "-DPENDULAR_WITH_LAMMPS=OFF")
  endif()
endforeach()
message(STATUS "lammps/: LAMMPS ${LAMMPS_VERSION} from ${LAMMPS_DIR}, headers from ${PENDULAR_LAMMPS_SOURCE}")

# The full LAMMPS header set, ahead of the installed one (which LAMMPS::lammps adds as a system
# directory, searched after it).
add_library(pendular_lammps_headers INTERFACE)
target_include_directories(pendular_lammps_headers INTERFACE ${PENDULAR_LAMMPS_SOURCE})

# The capillary side (table file, slice, rupture reach): no LAMMPS headers, the project's fmt.
add_library(pendular_lammps_bridges STATIC src/bridge_model.cpp)
target_include_directories(pendular_lammps_bridges PUBLIC src)
target_link_libraries(pendular_lammps_bridges PUBLIC tables PRIVATE fmt::fmt pendular_options)
set_target_properties(pendular_lammps_bridges tables PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The pair style: LAMMPS headers (and only LAMMPS's bundled fmt) first on the include path; dem's
# inline contact and bridge kernels (header only: no dem library is linked) with dem's flags.
add_library(pendular_lammps SHARED src/pair_pendular.cpp src/register.cpp)
# `plugin load` entry point, where the headers have the plugin API (LAMMPS's PLUGIN package).
if(EXISTS ${PENDULAR_LAMMPS_SOURCE}/lammpsplugin.h AND EXISTS ${PENDULAR_LAMMPS_SOURCE}/version.h)
  target_sources(pendular_lammps PRIVATE src/plugin.cpp)
endif()
target_include_directories(pendular_lammps PUBLIC src ${PROJECT_SOURCE_DIR}/dem/include)
target_link_libraries(pendular_lammps PUBLIC pendular_lammps_headers LAMMPS::lammps MPI::MPI_CXX
  PRIVATE pendular_lammps_bridges tables pendular_options)
target_compile_options(pendular_lammps PRIVATE -fno-math-errno -ffp-contract=off -Wno-psabi
  -Wno-unused-parameter)
if(PENDULAR_DEM_NATIVE)
  target_compile_options(pendular_lammps PRIVATE -march=native)
endif()

# lmp_pendular: LAMMPS's own main with the style registered (lmp's arguments, mpirun).
add_executable(lmp_pendular driver/lmp_pendular.cpp)
target_link_libraries(lmp_pendular PRIVATE pendular_lammps pendular_options)
set_target_properties(lmp_pendular pendular_lammps PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:pendular_lammps>")

# dem_to_lammps: a dem state as LAMMPS input, with dem's reference results (needs dem/).
if(TARGET dem_app)
  add_executable(dem_to_lammps tools/dem_to_lammps.cpp)
  target_link_libraries(dem_to_lammps PRIVATE dem_app fmt::fmt pendular_options)
endif()
