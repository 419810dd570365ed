#pragma once
// Included by every file of lammps/ (and its tests) that includes LAMMPS headers. Those headers
// include fmt/format.h, and it must be the copy LAMMPS bundles (its own namespace, fmt::vN_lmp,
// which liblammps was compiled with), never the project's fmt (Debian's fmt 9, namespace
// fmt::v9), whose types and symbols differ. lammps/CMakeLists.txt reads the bundled copy's
// version and namespace from the headers' fmt/core.h.

#include "fmt/format.h"

#if !defined(FMT_VERSION) || FMT_VERSION != PENDULAR_LAMMPS_FMT_VERSION
#error \
    "this file sees another fmt than LAMMPS's bundled copy: only the LAMMPS headers may provide fmt"
#endif
static_assert(sizeof(fmt::PENDULAR_LAMMPS_FMT_NAMESPACE::string_view) > 0,
              "fmt here must be LAMMPS's bundled copy (its namespace fmt::vN_lmp)");
