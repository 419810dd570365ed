# One benchmark binary per module; run them by hand (they are not tests).
foreach(module bridgegen tables dem)
  string(TOUPPER ${module} upper)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND (module STREQUAL "tables" OR PENDULAR_WITH_${upper}))
    add_subdirectory(${module})
  endif()
endforeach()
# dem against LAMMPS and Yade on one packing (needs dem; LAMMPS and Yade are run by its script).
if(PENDULAR_WITH_DEM)
  add_subdirectory(peers)
endif()
