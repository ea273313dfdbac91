# ctest driver for the installed package (test install_consumer): installs the
# build into a scratch prefix, checks what is there, then configures, builds
# and runs this example against that prefix alone -- a copy of the example,
# built outside the source tree, that sees only the installed headers.
# Usage: cmake -DBUILD=<build dir> -DSRC=<repo> -DWORK=<scratch dir>
#              [-DCXX=<compiler>] [-DLAUNCHER=<compiler launcher>] -P check_install.cmake
cmake_minimum_required(VERSION 3.25)
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

function(expect_in text needle what)
  string(FIND "${text}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${what}: '${needle}' not found in:\n${text}")
  endif()
endfunction()

function(expect_not_in text needle what)
  string(FIND "${text}" "${needle}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${what}: must not contain '${needle}'")
  endif()
endfunction()

string(TIMESTAMP t0 "%s")
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})

# The install tree.
foreach(f bin/coexplore include/coexplore/engine/explorer.h include/coexplore/sim/world.h
          include/coexplore/base/simd.h share/coexplore/python/study_figures.py
          share/coexplore/python/heatmap_figures.py)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
foreach(f include/coexplore/map/test include/coexplore/base/test include/coexplore/cli include/coexplore/sim/tools)
  if(EXISTS ${prefix}/${f})
    message(FATAL_ERROR "installed, but not part of the library: ${f}")
  endif()
endforeach()
file(GLOB tests_installed ${prefix}/share/coexplore/python/test_*.py)
if(tests_installed)
  message(FATAL_ERROR "the python tests were installed: ${tests_installed}")
endif()
foreach(layer base sensor map io objective planning engine sim experiments)
  file(GLOB_RECURSE lib ${prefix}/lib*/libcoexplore_${layer}.a)
  if(NOT lib)
    message(FATAL_ERROR "not installed: libcoexplore_${layer}.a")
  endif()
endforeach()
file(GLOB_RECURSE package_files ${prefix}/*/cmake/coexplore/*.cmake)
set(names "")
foreach(f ${package_files})
  get_filename_component(n ${f} NAME)
  list(APPEND names ${n})
  # Relocatable, and nothing of the source or build tree.
  file(READ ${f} text)
  expect_not_in("${text}" "${SRC}/src" ${f})
  expect_not_in("${text}" "${BUILD}/" ${f})
endforeach()
foreach(n coexploreConfig.cmake coexploreConfigVersion.cmake coexploreTargets.cmake coexploreStb.cmake)
  if(NOT n IN_LIST names)
    message(FATAL_ERROR "not installed: lib/cmake/coexplore/${n}")
  endif()
endforeach()

# The installed command finds the installed figure scripts (a --python that
# only echoes the script it is handed).
file(REAL_PATH ${prefix} real_prefix)
run("coexplore heatmap" ${prefix}/bin/coexplore heatmap --out ${WORK}/heatmap --python /bin/echo)
expect_in("${run_out}" "${real_prefix}/share/coexplore/python/heatmap_figures.py" "coexplore heatmap")

# The ROS package (COEXPLORE_ROS): roslaunch finds the installed node with
# ROS_PACKAGE_PATH=<prefix>/share.
if(EXISTS ${prefix}/share/coexplore/package.xml)
  run("roslaunch's find_node" ${CMAKE_COMMAND} -E env ROS_PACKAGE_PATH=${prefix}/share /usr/bin/python3 -c
      "import rospkg, roslib.packages\nprint(roslib.packages.find_node('coexplore', 'coexplore_node', rospkg.RosPack()))")
  expect_in("${run_out}" "/share/coexplore/lib/coexplore_node" "the installed coexplore_node")
endif()

set(configure_args -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
                   -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
if(CXX)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX})
endif()
if(LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()

# A probe project: find_package(coexplore) must define every target the
# exported link interfaces name (else a dependency is missing from
# coexploreConfig.cmake and the name would reach the linker as -l<name>), and
# every installed header must compile from the installed tree.
set(probe ${WORK}/probe_src)
file(GLOB_RECURSE headers RELATIVE ${prefix}/include ${prefix}/include/coexplore/*.h)
set(includes "")
foreach(h ${headers})
  string(APPEND includes "#include \"${h}\"\n")
endforeach()
file(WRITE ${probe}/all_headers.cc "${includes}")
file(WRITE ${probe}/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.25)
project(coexplore_probe LANGUAGES CXX)
find_package(coexplore REQUIRED)
set(layers base sensor map io objective planning engine sim experiments)
set(todo coexplore::coexplore)
set(seen "")
while(todo)
  list(POP_FRONT todo t)
  if(t IN_LIST seen)
    continue()
  endif()
  list(APPEND seen ${t})
  if(NOT TARGET ${t})
    message(FATAL_ERROR "the installed package links '${t}', which is no target after find_package(coexplore)")
  endif()
  if(NOT t MATCHES "^coexplore::")
    continue()  # another package's target: its links are that package's business
  endif()
  get_target_property(deps ${t} INTERFACE_LINK_LIBRARIES)
  if(NOT deps)
    continue()
  endif()
  foreach(d ${deps})
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" d "${d}")
    if(d MATCHES "^\\$<" OR d MATCHES "^-")
      continue()  # other generator expressions, linker flags
    endif()
    list(APPEND todo ${d})
  endforeach()
endwhile()
foreach(l ${layers})
  if(NOT "coexplore::${l}" IN_LIST seen)
    message(FATAL_ERROR "coexplore::coexplore does not link coexplore::${l}")
  endif()
endforeach()
message(STATUS "link interface targets: ${seen}")
add_library(all_headers OBJECT all_headers.cc)
target_link_libraries(all_headers PRIVATE coexplore::coexplore)
]=])
run("probe configure" ${CMAKE_COMMAND} -S ${probe} -B ${WORK}/probe_build ${configure_args})
string(REGEX MATCH "link interface targets: [^\n]*" seen "${run_out}")
message(STATUS "${seen}")
run("probe build (every installed header)" ${CMAKE_COMMAND} --build ${WORK}/probe_build)

# The example, copied out of the source tree.
file(COPY ${SRC}/examples/consumer/CMakeLists.txt ${SRC}/examples/consumer/consumer.cc
     DESTINATION ${WORK}/consumer_src)
run("consumer configure" ${CMAKE_COMMAND} -S ${WORK}/consumer_src -B ${WORK}/consumer_build ${configure_args})
file(STRINGS ${WORK}/consumer_build/CMakeCache.txt dir_line REGEX "^coexplore_DIR:")
expect_in("${dir_line}" "${prefix}/" "coexplore_DIR (the package found)")
file(READ ${WORK}/consumer_build/compile_commands.json commands)
expect_not_in("${commands}" "${SRC}/src" "the consumer's compile commands")
expect_in("${commands}" "${prefix}/include" "the consumer's compile commands")
run("consumer build" ${CMAKE_COMMAND} --build ${WORK}/consumer_build)
run("consumer" ${WORK}/consumer_build/consumer)
message(STATUS "consumer output:\n${run_out}")
expect_in("${run_out}" "plan 9 at" "consumer output")
expect_in("${run_out}" "map entropy" "consumer output")
string(TIMESTAMP t1 "%s")
math(EXPR seconds "${t1} - ${t0}")
message(STATUS "install, probe and consumer: ${seconds} s")
