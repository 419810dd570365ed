# lammps/: pair style pendular for LAMMPS (docs/lammps.md). Built against LAMMPS's library and
# its full header set, found by cmake/lammps.cmake: Debian's LAMMPS with the headers of its
# source package (liblammps-dev lacks neigh_request.h, fix_neigh_history.h, fix_dummy.h and the
# fmt LAMMPS bundles), or a user's build tree or install (PENDULAR_LAMMPS_ROOT), with the headers
# of the tree it was built from.
foreach(header neigh_request.h fix_neigh_history.h fix_dummy.h fmt/format.h)
  if(NOT EXISTS ${PENDULAR_LAMMPS_SOURCE}/${header})
    message(FATAL_ERROR "lammps/: no ${header} in PENDULAR_LAMMPS_SOURCE='${PENDULAR_LAMMPS_SOURCE}'. "
      "Run scripts/install-deps.sh (Debian's LAMMPS), set PENDULAR_LAMMPS_ROOT to the build tree "
      "of the LAMMPS you build against (or PENDULAR_LAMMPS_SOURCE to its src/ directory), or "
      "configure with -DPENDULAR_WITH_LAMMPS=OFF")
  endif()
endforeach()
set(PENDULAR_LAMMPS_VERSION "${LAMMPS_VERSION}")
if(EXISTS ${PENDULAR_LAMMPS_SOURCE}/version.h)
  file(STRINGS ${PENDULAR_LAMMPS_SOURCE}/version.h _lammps_version_line REGEX "define LAMMPS_VERSION")
  string(REGEX REPLACE ".*\"(.*)\".*" "\\1" PENDULAR_LAMMPS_VERSION "${_lammps_version_line}")
endif()
get_target_property(_lammps_library LAMMPS::lammps LOCATION)
message(STATUS "lammps/: LAMMPS ${PENDULAR_LAMMPS_VERSION} (${_lammps_library}), headers from "
  "${PENDULAR_LAMMPS_SOURCE}")

# The full LAMMPS header set, ahead of the installed one (which LAMMPS::lammps adds as a system
# directory, searched after it).
# The version and namespace of the fmt LAMMPS bundles (lammps_fmt_check.h checks that the files
# including LAMMPS headers see it, not the project's fmt).
add_library(pendular_lammps_headers INTERFACE)
target_include_directories(pendular_lammps_headers INTERFACE ${PENDULAR_LAMMPS_SOURCE})
file(READ ${PENDULAR_LAMMPS_SOURCE}/fmt/core.h _lammps_fmt_core)
string(REGEX MATCH "#define FMT_VERSION ([0-9]+)" _ "${_lammps_fmt_core}")
set(_lammps_fmt_version ${CMAKE_MATCH_1})
string(REGEX MATCH "INLINE_NAMESPACE (v[0-9]+_lmp)" _ "${_lammps_fmt_core}")
set(_lammps_fmt_namespace ${CMAKE_MATCH_1})
if(NOT _lammps_fmt_version OR NOT _lammps_fmt_namespace)
  message(FATAL_ERROR "lammps/: ${PENDULAR_LAMMPS_SOURCE}/fmt/core.h is not LAMMPS's bundled fmt "
    "(no FMT_VERSION, or no vN_lmp namespace)")
endif()
target_compile_definitions(pendular_lammps_headers INTERFACE
  PENDULAR_LAMMPS_FMT_VERSION=${_lammps_fmt_version}
  PENDULAR_LAMMPS_FMT_NAMESPACE=${_lammps_fmt_namespace})

# The capillary side (table file, slice, rupture reach): no LAMMPS headers, the project's fmt.
add_library(pendular_lammps_bridges STATIC src/bridge_model.cpp)
target_include_directories(pendular_lammps_bridges PUBLIC src)
target_link_libraries(pendular_lammps_bridges PUBLIC tables PRIVATE fmt::fmt pendular_options)
set_target_properties(pendular_lammps_bridges tables PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The pair style: LAMMPS headers (and only LAMMPS's bundled fmt) first on the include path; dem's
# inline contact and bridge kernels (header only: no dem library is linked) with dem's flags.
add_library(pendular_lammps SHARED src/pair_pendular.cpp src/pair_pendular_compute.cpp
  src/register.cpp)
# `plugin load` entry point, where the headers have the plugin API (LAMMPS's PLUGIN package).
if(EXISTS ${PENDULAR_LAMMPS_SOURCE}/lammpsplugin.h AND EXISTS ${PENDULAR_LAMMPS_SOURCE}/version.h)
  target_sources(pendular_lammps PRIVATE src/plugin.cpp)
endif()
target_include_directories(pendular_lammps PUBLIC src ${PROJECT_SOURCE_DIR}/dem/include)
target_link_libraries(pendular_lammps PUBLIC pendular_lammps_headers LAMMPS::lammps MPI::MPI_CXX
  PRIVATE pendular_lammps_bridges tables pendular_options)
target_compile_options(pendular_lammps PRIVATE -fno-math-errno -ffp-contract=off -Wno-psabi
  -Wno-unused-parameter)
# The wet loop reads a bridge's cached PairPoint in place from FixNeighHistory's double pages
# (copied there with memcpy): -fno-strict-aliasing makes that access defined for GCC.
set_source_files_properties(src/pair_pendular_compute.cpp PROPERTIES COMPILE_OPTIONS
  -fno-strict-aliasing)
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
