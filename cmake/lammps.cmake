# Finds the LAMMPS that lammps/ builds against: the library (target LAMMPS::lammps), its full
# header set (PENDULAR_LAMMPS_SOURCE: a pair style with history needs headers that LAMMPS does
# not install) and, where there is one, its `lmp` (PENDULAR_LAMMPS_LMP, for the plugin test).
#
# - PENDULAR_LAMMPS_ROOT a LAMMPS build tree (it holds CMakeCache.txt): the library and `lmp`
#   there, the headers from the source tree it was configured from.
# - PENDULAR_LAMMPS_ROOT an install prefix (its CMake package, lib*/cmake/LAMMPS): the library
#   and bin/lmp there; the headers from PENDULAR_LAMMPS_SOURCE (the tree it was built from), or
#   from include/lammps when that holds the full set.
# - No root: Debian's LAMMPS (CMake package in the system paths), the headers from its source
#   package unpacked by scripts/install-deps.sh.
# A root that names no LAMMPS, or lacks the headers, stops the configuration with a message.
set(PENDULAR_LAMMPS_ROOT "" CACHE PATH "LAMMPS install prefix or build tree to build lammps/ against")
set(PENDULAR_LAMMPS_SOURCE "" CACHE PATH "LAMMPS src/ directory with the full header set")
set(_lammps_required neigh_request.h fix_neigh_history.h fix_dummy.h fmt/format.h)

function(_pendular_lammps_fail message)
  message(FATAL_ERROR "PENDULAR_LAMMPS_ROOT='${PENDULAR_LAMMPS_ROOT}': ${message}")
endfunction()

if(PENDULAR_LAMMPS_ROOT AND EXISTS ${PENDULAR_LAMMPS_ROOT}/CMakeCache.txt)
  # A build tree: LAMMPS exports no targets there (only at install), so the library is
  # imported here with the definitions its headers need (integer sizes, exceptions).
  load_cache(${PENDULAR_LAMMPS_ROOT} READ_WITH_PREFIX _lmp_ lammps_SOURCE_DIR LAMMPS_SIZES
    LAMMPS_EXCEPTIONS LAMMPS_MACHINE BUILD_SHARED_LIBS)
  if(NOT _lmp_lammps_SOURCE_DIR OR NOT _lmp_LAMMPS_SIZES)
    _pendular_lammps_fail("a CMake build tree, but not one of LAMMPS (no lammps_SOURCE_DIR, LAMMPS_SIZES)")
  endif()
  if(NOT _lmp_BUILD_SHARED_LIBS)
    _pendular_lammps_fail("LAMMPS is built as a static library; configure it with -DBUILD_SHARED_LIBS=on")
  endif()
  find_library(_lmp_library NAMES lammps${_lmp_LAMMPS_MACHINE} PATHS ${PENDULAR_LAMMPS_ROOT}
    NO_DEFAULT_PATH NO_CACHE)
  if(NOT _lmp_library)
    _pendular_lammps_fail("no liblammps${_lmp_LAMMPS_MACHINE}.so in the build tree (build LAMMPS first)")
  endif()
  if(NOT PENDULAR_LAMMPS_SOURCE)
    get_filename_component(_lmp_src ${_lmp_lammps_SOURCE_DIR}/../src REALPATH)
    set(PENDULAR_LAMMPS_SOURCE ${_lmp_src})
  endif()
  string(TOUPPER ${_lmp_LAMMPS_SIZES} _lmp_sizes)
  set(_lmp_defines LAMMPS_${_lmp_sizes})
  if(_lmp_LAMMPS_EXCEPTIONS)
    list(APPEND _lmp_defines LAMMPS_EXCEPTIONS)
  endif()
  add_library(LAMMPS::lammps SHARED IMPORTED)
  set_target_properties(LAMMPS::lammps PROPERTIES IMPORTED_LOCATION ${_lmp_library}
    INTERFACE_COMPILE_DEFINITIONS "${_lmp_defines}")
  set(LAMMPS_FOUND TRUE)
  set(LAMMPS_DIR ${PENDULAR_LAMMPS_ROOT})
  find_program(PENDULAR_LAMMPS_LMP NAMES lmp${_lmp_LAMMPS_MACHINE} PATHS ${PENDULAR_LAMMPS_ROOT}
    NO_DEFAULT_PATH NO_CACHE)
elseif(PENDULAR_LAMMPS_ROOT)
  find_package(LAMMPS CONFIG QUIET PATHS ${PENDULAR_LAMMPS_ROOT} NO_DEFAULT_PATH)
  if(NOT LAMMPS_FOUND)
    _pendular_lammps_fail("neither a LAMMPS build tree (CMakeCache.txt) nor an install prefix with "
      "LAMMPS's CMake package (lib/cmake/LAMMPS/LAMMPSConfig.cmake)")
  endif()
  if(NOT PENDULAR_LAMMPS_SOURCE AND EXISTS ${PENDULAR_LAMMPS_ROOT}/include/lammps/neigh_request.h)
    set(PENDULAR_LAMMPS_SOURCE ${PENDULAR_LAMMPS_ROOT}/include/lammps)
  endif()
  if(NOT PENDULAR_LAMMPS_SOURCE)
    _pendular_lammps_fail("an install prefix, whose include/lammps lacks headers a pair style with "
      "history needs (neigh_request.h, fix_neigh_history.h, ...): set PENDULAR_LAMMPS_SOURCE to the "
      "src/ directory of the LAMMPS tree it was built from, or PENDULAR_LAMMPS_ROOT to its build tree")
  endif()
  find_program(PENDULAR_LAMMPS_LMP NAMES lmp PATHS ${PENDULAR_LAMMPS_ROOT}/bin NO_DEFAULT_PATH
    NO_CACHE)
else()
  find_package(LAMMPS CONFIG QUIET)
  if(LAMMPS_FOUND AND NOT PENDULAR_LAMMPS_SOURCE)
    execute_process(COMMAND dpkg-query -W -f=\${source:Version} lammps
      OUTPUT_VARIABLE _lammps_deb_version ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(_lammps_deb_version AND
       EXISTS /var/cache/pendular/lammps-source/${_lammps_deb_version}/src/neigh_request.h)
      # Not cached: found again at each configure, so that it follows the installed version.
      set(PENDULAR_LAMMPS_SOURCE /var/cache/pendular/lammps-source/${_lammps_deb_version}/src)
    endif()
  endif()
  find_program(PENDULAR_LAMMPS_LMP NAMES lmp NO_CACHE)
endif()

if(PENDULAR_LAMMPS_ROOT)
  foreach(header ${_lammps_required})
    if(NOT EXISTS ${PENDULAR_LAMMPS_SOURCE}/${header})
      _pendular_lammps_fail("no ${header} in the LAMMPS headers '${PENDULAR_LAMMPS_SOURCE}'")
    endif()
  endforeach()
endif()
