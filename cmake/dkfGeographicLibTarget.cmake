# GeographicLib as the imported target GeographicLib::GeographicLib (the name GeographicLib's own
# package configuration uses). Debian's libgeographiclib-dev ships only a find module
# (/usr/share/cmake/geographiclib/FindGeographicLib.cmake) that sets variables; a target is what an
# exported link interface can name, so that a project using an installed dkf finds the library
# again on its own machine instead of inheriting a path from the machine dkf was built on.
# Included by CMakeLists.txt after find_package(GeographicLib) and by dkfConfig.cmake after
# find_dependency(GeographicLib).
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${GeographicLib_LIBRARIES}"
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
endif()
