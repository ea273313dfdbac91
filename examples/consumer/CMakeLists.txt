# A project outside coexplore's tree that uses the installed library:
#
#   cmake --install build --prefix /opt/coexplore          # in coexplore
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=/opt/coexplore
#   cmake --build consumer-build && ./consumer-build/consumer
cmake_minimum_required(VERSION 3.25)
project(coexplore_consumer LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(coexplore 0.1 REQUIRED)

add_executable(consumer consumer.cc)
target_compile_options(consumer PRIVATE -Wall -Wextra)
# Every layer; one layer's target (coexplore::engine, coexplore::sim, ...)
# brings the layers it uses, too.
target_link_libraries(consumer PRIVATE coexplore::coexplore)
