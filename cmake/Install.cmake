# `cmake --install build [--prefix P]`: the layers' headers and static
# libraries, the `coexplore` command, the figure scripts, the CMake package
# (find_package(coexplore) -> coexplore::coexplore and coexplore::<layer>) and,
# with the Python module built (COEXPLORE_PYTHON), the module and its stub.
include(CMakePackageConfigHelpers)

# coexplore::coexplore: every layer.
get_property(COEXPLORE_LAYERS GLOBAL PROPERTY COEXPLORE_LAYERS)
add_library(coexplore_all INTERFACE)
add_library(coexplore::coexplore ALIAS coexplore_all)
set_target_properties(coexplore_all PROPERTIES EXPORT_NAME coexplore)
target_link_libraries(coexplore_all INTERFACE ${COEXPLORE_LAYERS})
install(TARGETS coexplore_all coexplore_octomap EXPORT coexploreTargets)

# Headers keep their include paths: <prefix>/include/coexplore/<layer>/x.h.
# Not the tests' helpers, the command's own headers (cli is no library), the
# Python module's, nor the opt-in ROS layer's (its libraries are not installed).
# voxel_walk.h includes the walk's lane code from voxel_walk_lanes.inc.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/coexplore DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN "voxel_walk_lanes.inc"
        PATTERN test EXCLUDE PATTERN tools EXCLUDE PATTERN cli EXCLUDE PATTERN python EXCLUDE PATTERN ros EXCLUDE)

# The command, and the figure scripts it runs: it looks for them in
# <exe>/../share/coexplore/python, so bin/ and share/ must stay siblings.
install(TARGETS coexplore_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB COEXPLORE_PYTHON_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/*.py)
list(FILTER COEXPLORE_PYTHON_SCRIPTS EXCLUDE REGEX "/test_[^/]*\\.py$")
install(FILES ${COEXPLORE_PYTHON_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/coexplore/python)
if(NOT CMAKE_INSTALL_BINDIR STREQUAL "bin" OR NOT CMAKE_INSTALL_DATADIR STREQUAL "share")
  message(WARNING "coexplore finds its figure scripts in <exe>/../share/coexplore/python; "
                  "with CMAKE_INSTALL_BINDIR=${CMAKE_INSTALL_BINDIR} and CMAKE_INSTALL_DATADIR="
                  "${CMAKE_INSTALL_DATADIR} the installed command will not find them")
endif()

# The package: targets, config (finds the dependencies again) and version.
set(COEXPLORE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/coexplore)
install(EXPORT coexploreTargets NAMESPACE coexplore:: DESTINATION ${COEXPLORE_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/coexploreConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/coexploreConfig.cmake
                              INSTALL_DESTINATION ${COEXPLORE_CMAKE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/coexploreConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/coexploreConfig.cmake ${PROJECT_BINARY_DIR}/coexploreConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/coexploreStb.cmake
        DESTINATION ${COEXPLORE_CMAKE_DIR})

# The Python module goes to P/lib/pythonX.Y/dist-packages: Debian's
# /usr/bin/python3 searches that directory under /usr and /usr/local (the
# default prefix), and any other prefix through PYTHONPATH.
if(COEXPLORE_BUILD_PYTHON)
  set(COEXPLORE_PYTHON_INSTALL_DIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
      CACHE STRING "Where the Python module is installed, relative to the prefix")
endif()
