# Every dependency is a Debian 12 package; scripts/setup.sh installs them.
# The packages the installed libraries need are found again by
# cmake/coexploreConfig.cmake.in: keep the two lists in step.
include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(octomap REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
include(${CMAKE_CURRENT_LIST_DIR}/coexploreStb.cmake)
if(NOT TARGET coexplore::stb)
  message(FATAL_ERROR "stb not found (stb_image.h and libstb; Debian: libstb-dev)")
endif()

# OctoMap's package defines the targets octomap (which links octomath); the
# layers and tests name this wrapper, installed and exported with the layers
# as coexplore::octomap.
if(NOT TARGET octomap)
  message(FATAL_ERROR "the octomap package defines no 'octomap' target")
endif()
add_library(coexplore_octomap INTERFACE)
set_target_properties(coexplore_octomap PROPERTIES EXPORT_NAME octomap)
target_link_libraries(coexplore_octomap INTERFACE octomap)
# OctoMap's header templates print "Writing N nodes to output stream..." to
# stderr in any build without NDEBUG (the sanitizer build): never on the
# error stream, whose contract is one line.
target_compile_definitions(coexplore_octomap INTERFACE OCTOMAP_NODEBUGOUT)

if(COEXPLORE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(COEXPLORE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
