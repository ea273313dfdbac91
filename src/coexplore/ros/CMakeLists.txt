# The ROS 1 layer (COEXPLORE_ROS): a thin client of the engine. Debian 12's
# ROS 1 packages (scripts/setup.sh installs them when COEXPLORE_ROS=ON).
#   coexplore_ros_core: the live driver and the lockstep simulator, no ROS in them;
#   coexplore_ros:      the message conversions, the bag reader and `replay --bag`'s input;
#   coexplore_node, coexplore_sim_node: the nodes (the wiring only).
# Not exported with the layers: a consumer of the installed package needs no ROS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(COEXPLORE_ROS1 REQUIRED IMPORTED_TARGET roscpp tf2_ros message_filters roslz4)
# rosbag_storage has no complete pkg-config file in Debian 12 (its pluginlib is
# ROS 2's, each package's headers in a folder of its own).
find_library(COEXPLORE_ROSBAG_STORAGE rosbag_storage REQUIRED)
find_library(COEXPLORE_CONSOLE_BRIDGE console_bridge REQUIRED)
set(COEXPLORE_ROSBAG_INCLUDES)
foreach(pkg pluginlib class_loader ament_index_cpp rcpputils rcutils)
  find_path(COEXPLORE_${pkg}_INCLUDE ${pkg} PATH_SUFFIXES ${pkg} NO_CACHE REQUIRED)
  list(APPEND COEXPLORE_ROSBAG_INCLUDES ${COEXPLORE_${pkg}_INCLUDE})
endforeach()

add_library(coexplore_ros_core STATIC live_explorer.cc lockstep_sim.cc)
target_include_directories(coexplore_ros_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(coexplore_ros_core PRIVATE -Wall -Wextra -ffp-contract=off)
target_link_libraries(coexplore_ros_core PUBLIC coexplore_experiments coexplore_engine)

include(cxx20_headers.cmake)
find_path(COEXPLORE_ROS_INCLUDE_ROOT ros/serialization.h REQUIRED)
set(COEXPLORE_ROS_CXX20_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/cxx20_include)
coexplore_ros_cxx20_headers(${COEXPLORE_ROS_CXX20_INCLUDE} ${COEXPLORE_ROS_INCLUDE_ROOT})

find_package(BZip2 REQUIRED)  # bag_check decompresses bz2 chunks as rosbag does (libbz2-dev: a rosbag dependency)
add_library(coexplore_ros STATIC image_conversions.cc plan_conversions.cc bag_frames.cc bag_replay.cc bag_check.cc)
target_include_directories(coexplore_ros BEFORE PUBLIC ${COEXPLORE_ROS_CXX20_INCLUDE})
target_compile_options(coexplore_ros PRIVATE -Wall -Wextra -ffp-contract=off)
target_include_directories(coexplore_ros SYSTEM PUBLIC ${COEXPLORE_ROSBAG_INCLUDES})
target_link_libraries(coexplore_ros PUBLIC coexplore_ros_core PkgConfig::COEXPLORE_ROS1
  ${COEXPLORE_ROSBAG_STORAGE} ${COEXPLORE_CONSOLE_BRIDGE} BZip2::BZip2)

# The nodes are built into a ROS package folder in the build tree, so that
# roslaunch finds them with ROS_PACKAGE_PATH=<build>/ros_package.
set(COEXPLORE_ROS_PACKAGE ${PROJECT_BINARY_DIR}/ros_package/coexplore)
foreach(node explorer sim)
  set(target coexplore_node)
  if(node STREQUAL "sim")
    set(target coexplore_sim_node)
  endif()
  add_executable(${target} ${node}_node.cc)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  target_link_libraries(${target} PRIVATE coexplore_ros)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${COEXPLORE_ROS_PACKAGE}/lib)
endforeach()
file(MAKE_DIRECTORY ${COEXPLORE_ROS_PACKAGE})
foreach(item package.xml launch config rviz)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${item} ${COEXPLORE_ROS_PACKAGE}/${item} SYMBOLIC)
endforeach()

# Installed as a ROS package: <prefix>/share/coexplore/{package.xml, launch,
# config, rviz} and the nodes in <prefix>/lib/coexplore (catkin's layout).
install(TARGETS coexplore_node coexplore_sim_node RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/coexplore)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/coexplore)
install(DIRECTORY launch config rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/coexplore)
# roslaunch and rosrun look for a package's nodes below its folder (or in a
# catkin workspace, which this is not): share/coexplore/lib points at them.
file(RELATIVE_PATH COEXPLORE_ROS_LIB_LINK /p/${CMAKE_INSTALL_DATADIR}/coexplore /p/${CMAKE_INSTALL_LIBDIR}/coexplore)
install(CODE "file(CREATE_LINK ${COEXPLORE_ROS_LIB_LINK}
                   \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/coexplore/lib SYMBOLIC)")

if(COEXPLORE_BUILD_TESTS)
  add_executable(coexplore_ros_test test/conversions_test.cc test/live_explorer_test.cc test/lockstep_sim_test.cc
                                    test/bag_frames_test.cc test/bag_replay_test.cc)
  target_compile_options(coexplore_ros_test PRIVATE -Wall -Wextra)
  target_compile_definitions(coexplore_ros_test PRIVATE COEXPLORE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(coexplore_ros_test PRIVATE coexplore_ros GTest::gtest GTest::gtest_main)
  gtest_discover_tests(coexplore_ros_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros)
  # `coexplore replay --bag` through the command line, on bags of a 3 s lockstep run.
  add_executable(coexplore_ros_write_test_bag test/write_lockstep_bag.cc)
  target_compile_options(coexplore_ros_write_test_bag PRIVATE -Wall -Wextra)
  target_link_libraries(coexplore_ros_write_test_bag PRIVATE coexplore_ros)
  add_test(NAME ros_replay_bag_cli
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:coexplore_cli> -DWRITER=$<TARGET_FILE:coexplore_ros_write_test_bag>
                   -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/config/sim.yaml -DSRC=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/replay_bag_cli -P ${CMAKE_CURRENT_SOURCE_DIR}/test/check_replay_bag.cmake)
  set_tests_properties(ros_replay_bag_cli PROPERTIES LABELS "ros;cli")
  # Both nodes under their own master on a free port, against `coexplore trial`.
  add_test(NAME ros_sim_in_the_loop
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/sim_in_the_loop_test.py
                   --package-path ${PROJECT_BINARY_DIR}/ros_package --cli $<TARGET_FILE:coexplore_cli>
                   --work ${CMAKE_CURRENT_BINARY_DIR}/sim_in_the_loop)
  set_tests_properties(ros_sim_in_the_loop PROPERTIES LABELS ros TIMEOUT 900)
  # A recorded sequence played to coexplore_node by a rospy script under
  # roscore on a free port; the saved map against OctoMap fed the same frames.
  add_executable(coexplore_octomap_reference test/octomap_reference.cc)
  target_compile_options(coexplore_octomap_reference PRIVATE -Wall -Wextra)
  target_link_libraries(coexplore_octomap_reference PRIVATE coexplore_experiments coexplore_octomap)
  set(recording ${PROJECT_SOURCE_DIR}/examples/recorded_trial/recording)
  add_test(NAME ros_recorded_sequence
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/recorded_sequence_test.py
                   --node $<TARGET_FILE:coexplore_node> --reference $<TARGET_FILE:coexplore_octomap_reference>
                   --package-path ${PROJECT_BINARY_DIR}/ros_package --recording ${recording}
                   --config ${recording}/config.yaml --work ${CMAKE_CURRENT_BINARY_DIR}/recorded_sequence)
  set_tests_properties(ros_recorded_sequence PROPERTIES LABELS ros TIMEOUT 600)
endif()
